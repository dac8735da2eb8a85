// adaptsph help [COMMAND]: every command, or one command's options.
#include "cli.hpp"

#include <iostream>

namespace adaptsph::cli {

namespace {

int help(const Invocation& call) {
  if (call.args.empty()) {
    std::cout << usage();
    return ok;
  }
  if (call.args.size() > 1) throw usage_error("'adaptsph help' takes at most one command");
  const Command* command = find_command(call.args[0]);
  if (!command) throw unknown_command(call.args[0]);
  std::cout << command_help(*command);
  return ok;
}

}  // namespace

Command help_command() {
  return {"help", "  help [COMMAND]                        this text, or one command's options\n", nullptr, help};
}

}  // namespace adaptsph::cli
