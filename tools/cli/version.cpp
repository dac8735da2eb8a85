// adaptsph version (also --version): the version this executable was built from.
#include "cli.hpp"

#include <iostream>

namespace adaptsph::cli {

std::string version_line() { return std::string("adaptsph ") + ADAPTSPH_VERSION; }

namespace {

int version(const Invocation& call) {
  if (!call.args.empty()) throw usage_error("'adaptsph version' takes no arguments");
  std::cout << version_line() << '\n';
  return ok;
}

}  // namespace

Command version_command() { return {"version", "", nullptr, version}; }

}  // namespace adaptsph::cli
