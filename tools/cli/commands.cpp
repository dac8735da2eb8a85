// The table of commands. A new command is a file defining its Command and one line here.
#include "cli.hpp"

namespace adaptsph::cli {

Command run_command();
Command check_command();
Command study_command();
Command list_command();
Command describe_command();
Command docs_command();
Command pattern_command();
Command pattern_map_command();
Command help_command();
Command version_command();

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      run_command(),     check_command(),       study_command(), list_command(), describe_command(), docs_command(),
      pattern_command(), pattern_map_command(), help_command(),  version_command(),
  };
  return table;
}

}  // namespace adaptsph::cli
