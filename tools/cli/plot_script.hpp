#pragma once
// The Python scripts that draw a command's pictures (tools/plot/, installed in share/adaptsph):
// found beside the executable or in the source tree, run with /usr/bin/python3 (Debian's, with
// matplotlib) or $ADAPTSPH_PYTHON.
#include <string>
#include <vector>

namespace adaptsph::cli {

/// Runs tools/plot/<script> with `args`. Returns "" when it drew, else why not (for a line
/// "no picture: ..."); the command's CSV output is complete either way.
std::string run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace adaptsph::cli
