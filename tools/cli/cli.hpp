#pragma once
// What the commands of the adaptsph command line share: the exit codes, the parsed command line
// each command gets, the table of commands, and the deck loading of run and check.
#include <adaptsph/diagnostics.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>

#include <boost/program_options.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace adaptsph::cli {

namespace po = boost::program_options;

// Exit codes (README, "Using adaptsph"): 0 success, 1 bad input (deck, override, plugin), 2 the
// run failed, 3 internal error.
enum Exit { ok = 0, input_error = 1, run_error = 2, internal_error = 3 };

/// One command's command line, parsed against its own options.
struct Invocation {
  std::string command;
  std::vector<std::string> args;  ///< the positional arguments after the command
  po::variables_map options;      ///< the command's own options and the global ones
  // The registry outlives everything its libraries made; the loader has --module-path.
  Registry& registry;
  ModuleLoader& loader;

  bool has(const char* option) const { return options.count(option) > 0; }
  template <class T>
  std::optional<T> get(const char* option) const {
    return has(option) ? std::optional<T>(options[option].as<T>()) : std::nullopt;
  }
};

/// A command of adaptsph: one entry in commands(), defined in its own file.
struct Command {
  const char* name;
  /// Its lines in 'adaptsph help', indented and aligned with the others; empty: not listed.
  const char* usage;
  /// Adds its own options to `opts` (null: it has none besides the global ones).
  void (*options)(po::options_description& opts);
  int (*run)(const Invocation& call);
};

/// Every command, in the order 'adaptsph help' lists them (commands.cpp).
const std::vector<Command>& commands();
const Command* find_command(const std::string& name);

/// The options every command takes: --help, --version, --module-path.
void add_global_options(po::options_description& opts);
/// "adaptsph 0.1.0"
std::string version_line();
/// All of 'adaptsph help': the commands' usage lines and how overrides and module paths work.
std::string usage();
/// 'adaptsph help COMMAND', 'adaptsph COMMAND --help': its usage lines and its options.
std::string command_help(const Command& command);

/// The command line split into the command and its parsed options. Throws InputError for an
/// unknown command or option (naming the nearest known one), po::error for a malformed value.
struct ParsedCommandLine {
  const Command* command = nullptr;  ///< null: no command given
  std::vector<std::string> args;
  po::variables_map options;
  std::vector<std::string> module_paths;
};
/// Fills `parsed` as it goes, so a caller catching po::error knows the command it was for.
void parse_command_line(const std::vector<std::string>& argv, ParsedCommandLine& parsed);

/// "unknown command 'chek'", with the nearest command.
InputError unknown_command(const std::string& name);

/// A usage mistake on the command line, pointing at the help.
InputError usage_error(const std::string& message);

/// The plan of the deck `call.args[0]` with the overrides `call.args[1..]` applied; run and check.
std::unique_ptr<Plan> plan_from(const Invocation& call);

}  // namespace adaptsph::cli
