// The command line: the command first (after global options), then its own options and arguments,
// parsed with Boost.program_options against that command's options only.
#include "cli.hpp"

#include <algorithm>
#include <sstream>

namespace adaptsph::cli {

namespace {

const char* kUsageHead = "usage: adaptsph COMMAND [ARGS] [--module-path DIR]...\n\ncommands:\n";
const char* kUsageTail = R"(
Overrides change one value of the deck without editing it: Outputs/vtk/interval=1ms, or
L=60mm for a top-level variable. Modules are searched beside the framework library, in
ADAPTSPH_MODULE_PATH (colon-separated), in --module-path, and in the deck's [Plugins] paths.
)";

/// The options `command` accepts: the global ones and its own; the positional arguments are the
/// hidden option "args".
po::options_description options_of(const Command& command, bool with_positional = true) {
  po::options_description opts(std::string("options of '") + command.name + "'");
  add_global_options(opts);
  if (command.options) command.options(opts);
  if (with_positional) opts.add_options()("args", po::value<std::vector<std::string>>(), "arguments");
  return opts;
}

bool accepts(const Command& command, const std::string& option) {
  const po::options_description opts = options_of(command, false);
  return opts.find_nothrow(option, false) != nullptr;
}

std::string bare(const std::string& option) {
  std::size_t start = option.find_first_not_of('-');
  std::string name = start == std::string::npos ? "" : option.substr(start);
  return name.substr(0, name.find('='));
}

/// "unknown option '--center' for 'pattern'; did you mean '--centre'?", or where it belongs.
InputError unknown_option(const Command& command, const std::string& given) {
  const std::string name = bare(given);
  const po::options_description opts = options_of(command, false);
  std::vector<std::string> own;
  for (const auto& o : opts.options()) own.push_back(o->long_name());
  std::string message = "unknown option '" + given + "' for '" + command.name + "'";
  const std::string near = nearest(name, own);
  if (!near.empty()) return InputError(SourceLocation{}, message + "; did you mean '--" + near + "'?");
  std::vector<std::string> owners;
  for (const Command& other : commands())
    if (&other != &command && !name.empty() && accepts(other, name)) owners.push_back(std::string("'") + other.name + "'");
  std::vector<std::string> notes;
  if (!owners.empty()) notes.push_back("'--" + name + "' is an option of " + join(owners, " and "));
  std::vector<std::string> listed;
  for (const auto& o : own) listed.push_back("--" + o);
  notes.push_back("options of '" + std::string(command.name) + "': " + join(listed) + " (adaptsph help " +
                  command.name + ")");
  return InputError(SourceLocation{}, message, notes);
}

}  // namespace

void add_global_options(po::options_description& opts) {
  opts.add_options()("help,h", "show help")("version", "show the version")(
      "module-path,M", po::value<std::vector<std::string>>()->composing(), "extra module directory or library");
}

const Command* find_command(const std::string& name) {
  for (const Command& c : commands())
    if (name == c.name) return &c;
  return nullptr;
}

std::string usage() {
  std::string out = kUsageHead;
  for (const Command& c : commands()) out += c.usage;
  return out + kUsageTail;
}

std::string command_help(const Command& command) {
  std::ostringstream out;
  out << "usage:\n" << (*command.usage ? command.usage : std::string("  ") + command.name + "\n") << '\n'
      << options_of(command, false);
  return out.str();
}

InputError unknown_command(const std::string& name) {
  std::vector<std::string> names;
  for (const Command& c : commands()) names.push_back(c.name);
  return InputError(SourceLocation{}, "unknown command '" + name + "'", {suggestion_note(name, names, "commands")});
}

void parse_command_line(const std::vector<std::string>& argv, ParsedCommandLine& parsed) {
  // Global options may come before the command; everything after it is the command's.
  std::vector<std::string> before, after;
  std::size_t i = 0;
  for (; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "-M" || a == "--module-path") {
      before.push_back(a);
      if (i + 1 < argv.size()) before.push_back(argv[++i]);
      continue;
    }
    if (a.size() > 1 && a[0] == '-') {
      if (a == "-h" || a == "--help" || a == "--version" || a.rfind("--module-path=", 0) == 0 ||
          (a.rfind("-M", 0) == 0 && a.size() > 2)) {
        before.push_back(a);
        continue;
      }
      throw usage_error("the option '" + a + "' comes before the command; write adaptsph COMMAND " + a + " ...");
    }
    break;
  }
  std::string name;
  if (i < argv.size()) {
    name = argv[i];
    after.assign(argv.begin() + static_cast<std::ptrdiff_t>(i) + 1, argv.end());
  }
  if (!name.empty()) {
    parsed.command = find_command(name);
    if (!parsed.command) throw unknown_command(name);
  }

  po::options_description global("options");
  add_global_options(global);
  po::store(po::command_line_parser(before).options(global).run(), parsed.options);
  if (parsed.command) {
    po::positional_options_description positional;
    positional.add("args", -1);
    try {
      // No guessing from prefixes: 'pattern-map --eps' would be taken for --eps-range.
      const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
      po::store(po::command_line_parser(after)
                    .options(options_of(*parsed.command))
                    .positional(positional)
                    .style(style)
                    .run(),
                parsed.options);
    } catch (const po::unknown_option& e) {
      throw unknown_option(*parsed.command, e.get_option_name());
    }
  }
  po::notify(parsed.options);
  if (parsed.options.count("args")) parsed.args = parsed.options["args"].as<std::vector<std::string>>();
  if (parsed.options.count("module-path"))
    parsed.module_paths = parsed.options["module-path"].as<std::vector<std::string>>();
}

InputError usage_error(const std::string& message) {
  return InputError(SourceLocation{}, message, {"usage: see 'adaptsph help'"});
}

}  // namespace adaptsph::cli
