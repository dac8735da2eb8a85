// Writing a whole file so that a run killed at any moment (kill -9, a crash) leaves under its name
// either the previous complete version or the new complete one, never part of one: the content goes
// to a hidden temporary beside it, .NAME.tmp, which is then renamed onto NAME (atomic on POSIX
// within one directory). A temporary left by a kill is hidden, named by no collection, and
// overwritten by the next write of that file. Nothing is fsynced: this guards against the process
// dying, not against the machine losing power. Internal to the output modules (output/body_vtk too).
#pragma once

#include <adaptsph/simulation.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace adaptsph::output {

/// .NAME.tmp beside NAME.
inline std::filesystem::path temporary_for(const std::filesystem::path& file) {
  return file.parent_path() / ("." + file.filename().string() + ".tmp");
}

/// `write(tmp)` writes the whole file to the path it is given, throwing when it cannot; then the
/// file replaces `file`. `what` names the module in the error.
template <class Write>
void write_atomically(const std::filesystem::path& file, const std::string& what, Write&& write) {
  const std::filesystem::path tmp = temporary_for(file);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw RunError(what + ": cannot write " + file.string() + ": " + ec.message());
}

/// A text file, written whole as above.
inline void write_text_atomically(const std::filesystem::path& file, const std::string& what, std::string_view text) {
  write_atomically(file, what, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw RunError(what + ": cannot write " + tmp.string());
  });
}

}  // namespace adaptsph::output
