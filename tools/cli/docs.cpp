// adaptsph docs [-o FILE]: the Markdown module reference, generated from the schemas.
#include "cli.hpp"

#include <adaptsph/module_reference.hpp>

#include <fstream>
#include <iostream>

namespace adaptsph::cli {

namespace {

void options(po::options_description& opts) {
  opts.add_options()("output,o", po::value<std::string>(), "the file to write (default: standard output)");
}

int docs(const Invocation& call) {
  if (!call.args.empty()) throw usage_error("'adaptsph docs' takes no positional arguments; got '" + call.args[0] + "'");
  call.loader.load_all();
  const auto output = call.get<std::string>("output");
  if (!output) {
    write_markdown_reference(std::cout, call.registry);
    return ok;
  }
  std::ofstream out(*output);
  if (!out) throw InputError(SourceLocation{}, "cannot write '" + *output + "'");
  write_markdown_reference(out, call.registry);
  return ok;
}

}  // namespace

Command docs_command() {
  return {"docs", "  docs [-o FILE]                        the Markdown module reference (docs/modules.md)\n", options,
          docs};
}

}  // namespace adaptsph::cli
