// The adaptsph command line: finds the command (commands.cpp), parses its options, runs it, and
// turns what went wrong into the exit codes the README states.
#include "cli.hpp"

#include <adaptsph/simulation.hpp>

#include <iostream>

using namespace adaptsph;
using namespace adaptsph::cli;

namespace {

int dispatch(const ParsedCommandLine& parsed) {
  const bool help = parsed.options.count("help") > 0, version = parsed.options.count("version") > 0;
  if (help || (!version && !parsed.command)) {
    std::cout << (parsed.command ? command_help(*parsed.command) : usage());
    return help ? ok : input_error;
  }
  if (version) {
    std::cout << version_line() << '\n';
    return ok;
  }
  Registry registry;
  ModuleLoader loader(registry);
  // Given first, searched first.
  for (auto it = parsed.module_paths.rbegin(); it != parsed.module_paths.rend(); ++it) loader.add_path(*it);
  const Invocation call{parsed.command->name, parsed.args, parsed.options, registry, loader};
  return parsed.command->run(call);
}

}  // namespace

int main(int argc, char** argv) {
  ParsedCommandLine parsed;
  try {
    parse_command_line({argv + 1, argv + argc}, parsed);
    return dispatch(parsed);
  } catch (const InputError& e) {
    std::cerr << e.diagnostics().format("nothing was run");
    return input_error;
  } catch (const po::error& e) {
    std::cerr << "error: " << e.what() << "\n\n" << (parsed.command ? command_help(*parsed.command) : usage());
    return input_error;
  } catch (const RunError& e) {
    std::cerr << "error: the run stopped: " << e.what() << '\n';
    return run_error;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return internal_error;
  }
}
