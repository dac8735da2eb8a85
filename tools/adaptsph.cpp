// The adaptsph command line: run, check, list, describe, docs.
#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/reference.hpp>
#include <adaptsph/setup.hpp>

#include <boost/program_options.hpp>

#include <fstream>
#include <iostream>

namespace po = boost::program_options;
using namespace adaptsph;

namespace {

// Exit codes: 0 success, 1 bad input (deck, override, plugin), 2 the run failed, 3 internal error.
enum Exit { ok = 0, input_error = 1, run_error = 2, internal_error = 3 };

const char* kUsage = R"(usage: adaptsph COMMAND [ARGS] [--module-path DIR]...

commands:
  run DECK [Block/sub/key=value ...]    validate the deck, then run it
  check DECK [Block/sub/key=value ...]  validate only; exit 0 when the deck is good, 1 otherwise
  list [CATEGORY]                       every available module, with its category
  describe NAME                         a module's parameters (NAME or CATEGORY/NAME)
  docs [-o FILE]                        the Markdown module reference (docs/modules.md)

Overrides change one value of the deck without editing it: Outputs/vtk/interval=1ms, or
L=60mm for a top-level variable. Modules are searched beside the framework library, in
ADAPTSPH_MODULE_PATH (colon-separated), in --module-path, and in the deck's [Plugins] paths.
)";

struct Command {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> module_paths;
  std::string output;
};

Command parse_command_line(int argc, char** argv) {
  po::options_description opts("options");
  opts.add_options()("help,h", "show help")("version", "show the version")(
      "module-path,M", po::value<std::vector<std::string>>()->composing(), "extra module directory or library")(
      "output,o", po::value<std::string>(), "output file (docs)")("command", po::value<std::string>(), "command")(
      "args", po::value<std::vector<std::string>>(), "arguments");
  po::positional_options_description pos;
  pos.add("command", 1).add("args", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(opts).positional(pos).run(), vm);
  po::notify(vm);
  Command c;
  if (vm.count("help")) c.name = "help";
  else if (vm.count("version")) c.name = "version";
  else if (vm.count("command")) c.name = vm["command"].as<std::string>();
  if (vm.count("args")) c.args = vm["args"].as<std::vector<std::string>>();
  if (vm.count("module-path")) c.module_paths = vm["module-path"].as<std::vector<std::string>>();
  if (vm.count("output")) c.output = vm["output"].as<std::string>();
  return c;
}

void add_paths(ModuleLoader& loader, const Command& c) {
  for (auto it = c.module_paths.rbegin(); it != c.module_paths.rend(); ++it) loader.add_path(*it);
}

std::unique_ptr<Plan> plan_from(const Command& c, Registry& registry, ModuleLoader& loader) {
  if (c.args.empty()) throw InputError(SourceLocation{}, "'adaptsph " + c.name + "' needs a deck file");
  Deck deck = parse_deck_file(c.args[0]);
  apply_overrides(deck, {c.args.begin() + 1, c.args.end()});
  return Plan::build(deck, registry, loader);
}

int describe(const Command& c, Registry& registry, ModuleLoader& loader) {
  if (c.args.size() != 1) throw InputError(SourceLocation{}, "'adaptsph describe' takes one module name");
  loader.load_all();
  std::string want = c.args[0];
  std::vector<const ModuleEntry*> hits;
  std::vector<std::string> all;
  for (const auto* e : registry.list()) {
    all.push_back(e->schema.full_name());
    if (e->schema.full_name() == want || e->schema.name == want) hits.push_back(e);
  }
  if (hits.empty()) {
    std::vector<std::string> names;
    for (const auto* e : registry.list()) names.push_back(want.find('/') == std::string::npos ? e->schema.name : e->schema.full_name());
    std::string near = nearest(want, names);
    throw InputError(SourceLocation{}, "no module is called '" + want + "'",
                     {(near.empty() ? std::string() : "did you mean '" + near + "'? ") + "modules: " + join(all)});
  }
  if (hits.size() > 1) {
    std::vector<std::string> names;
    for (const auto* e : hits) names.push_back(e->schema.full_name());
    throw InputError(SourceLocation{}, "'" + want + "' is the name of several modules; say which: " + join(names));
  }
  print_module_description(std::cout, *hits[0]);
  return ok;
}

int dispatch(const Command& c) {
  if (c.name.empty() || c.name == "help") {
    std::cout << kUsage;
    return c.name.empty() ? input_error : ok;
  }
  if (c.name == "version") {
    std::cout << "adaptsph " << ADAPTSPH_VERSION << '\n';
    return ok;
  }
  // The registry outlives everything its libraries made.
  Registry registry;
  ModuleLoader loader(registry);
  add_paths(loader, c);
  if (c.name == "run") {
    auto plan = plan_from(c, registry, loader);
    run(*plan, std::cout);
    return ok;
  }
  if (c.name == "check") {
    auto plan = plan_from(c, registry, loader);
    std::cout << c.args[0] << ": ok (" << plan->modules.size() << " modules, " << plan->settings.dimension << "D)\n";
    return ok;
  }
  if (c.name == "list") {
    if (c.args.size() > 1) throw InputError(SourceLocation{}, "'adaptsph list' takes at most one category");
    std::string cat = c.args.empty() ? "" : c.args[0];
    const auto& cats = module_categories();
    if (!cat.empty() && std::find(cats.begin(), cats.end(), cat) == cats.end())
      throw InputError(SourceLocation{}, "there is no module category '" + cat + "'",
                       {suggestion_note(cat, cats, "categories")});
    loader.load_all();
    print_module_list(std::cout, registry, cat);
    return ok;
  }
  if (c.name == "describe") return describe(c, registry, loader);
  if (c.name == "docs") {
    loader.load_all();
    if (c.output.empty()) {
      write_markdown_reference(std::cout, registry);
    } else {
      std::ofstream out(c.output);
      if (!out) throw InputError(SourceLocation{}, "cannot write '" + c.output + "'");
      write_markdown_reference(out, registry);
    }
    return ok;
  }
  std::vector<std::string> commands = {"run", "check", "list", "describe", "docs", "help", "version"};
  throw InputError(SourceLocation{}, "unknown command '" + c.name + "'", {suggestion_note(c.name, commands, "commands")});
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return dispatch(parse_command_line(argc, argv));
  } catch (const InputError& e) {
    std::cerr << e.diagnostics().format("nothing was run");
    return input_error;
  } catch (const po::error& e) {
    std::cerr << "error: " << e.what() << "\n\n" << kUsage;
    return input_error;
  } catch (const RunError& e) {
    std::cerr << "error: the run stopped: " << e.what() << '\n';
    return run_error;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return internal_error;
  }
}
