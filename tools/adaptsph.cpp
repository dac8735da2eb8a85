// The adaptsph command line: run, check, list, describe, docs, and the split-pattern tools
// pattern and pattern-map.
#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/module_reference.hpp>
#include <adaptsph/refinement.hpp>
#include <adaptsph/setup.hpp>

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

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
  pattern --kernel K --pattern P --eps E --alpha A [--centre] [--dimension 2|3]
          [--masses equal|optimised]    a split pattern's child offsets, mass fractions lambda
                                        and density disturbance E (also E for equal masses)
  pattern-map --kernel K --pattern P [--centre] [--dimension 2|3] [--eps-range A:B:N]
          [--alpha-range A:B:N] -o MAP.csv
                                        where the optimised masses are positive over (eps, alpha):
                                        MAP.csv, the critical alpha per eps (MAP-critical.csv)
                                        and a picture MAP.png (paper Fig. 9)

Overrides change one value of the deck without editing it: Outputs/vtk/interval=1ms, or
L=60mm for a top-level variable. Modules are searched beside the framework library, in
ADAPTSPH_MODULE_PATH (colon-separated), in --module-path, and in the deck's [Plugins] paths.
)";

/// The options of `pattern` and `pattern-map`, as given.
struct PatternOptions {
  std::optional<std::string> kernel, pattern, masses, eps_range, alpha_range;
  std::optional<double> eps, alpha;
  std::optional<int> dimension;
  bool centre = false;
  bool any() const {
    return kernel || pattern || masses || eps_range || alpha_range || eps || alpha || dimension || centre;
  }
};

struct Command {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> module_paths;
  std::string output;
  PatternOptions pattern;
};

template <class T>
void take(const po::variables_map& vm, const char* name, std::optional<T>& into) {
  if (vm.count(name)) into = vm[name].as<T>();
}

Command parse_command_line(int argc, char** argv) {
  po::options_description opts("options");
  opts.add_options()("help,h", "show help")("version", "show the version")(
      "module-path,M", po::value<std::vector<std::string>>()->composing(), "extra module directory or library")(
      "output,o", po::value<std::string>(), "output file (docs, pattern-map)")(
      "kernel", po::value<std::string>(), "kernel module (pattern, pattern-map)")(
      "pattern", po::value<std::string>(), "refinement pattern name")(
      "centre", po::bool_switch(), "the pattern has a child at the parent's position")(
      "eps", po::value<double>(), "total dispersion, in units of h")(
      "alpha", po::value<double>(), "smoothing length ratio h_child / h_parent")(
      "dimension", po::value<int>(), "2 or 3")("masses", po::value<std::string>(), "equal or optimised")(
      "eps-range", po::value<std::string>(), "A:B:N")("alpha-range", po::value<std::string>(), "A:B:N")(
      "command", po::value<std::string>(), "command")("args", po::value<std::vector<std::string>>(), "arguments");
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
  PatternOptions& p = c.pattern;
  take(vm, "kernel", p.kernel);
  take(vm, "pattern", p.pattern);
  take(vm, "masses", p.masses);
  take(vm, "eps-range", p.eps_range);
  take(vm, "alpha-range", p.alpha_range);
  take(vm, "eps", p.eps);
  take(vm, "alpha", p.alpha);
  take(vm, "dimension", p.dimension);
  p.centre = vm["centre"].as<bool>();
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

// ---- pattern, pattern-map -----------------------------------------------------------------

InputError usage_error(const std::string& message) {
  return InputError(SourceLocation{}, message, {"usage: see 'adaptsph help'"});
}

/// The kernel module `name`, loaded the way a deck's [Kernel] block loads it; `params` must
/// outlive the module.
ModulePtr load_kernel(const std::string& name, int dimension, Registry& registry, ModuleLoader& loader,
                      Params& params) {
  loader.load_providers({{"kernel", name}});
  const ModuleEntry* entry = registry.find("kernel", name);
  if (!entry) {
    std::vector<std::string> kernels;
    for (const auto& [module, file] : loader.available())
      if (module.first == "kernel") kernels.push_back(module.second);
    throw InputError(SourceLocation{}, "there is no kernel '" + name + "'", {suggestion_note(name, kernels, "kernels")});
  }
  DeckBlock block;
  block.name = block.path = "Kernel";
  Diagnostics diag;
  ValidationContext ctx;
  ctx.dimension = dimension;
  params = validate(block, entry->schema, ctx, diag, {"type"});
  if (diag.has_errors()) throw InputError(diag);
  return registry.create(*entry, ModuleArgs{params, "Kernel", "Kernel", dimension});
}

struct PatternQuery {
  std::unique_ptr<Params> params = std::make_unique<Params>();  // declared first: outlives the module
  ModulePtr module;
  const KernelModule* kernel = nullptr;
  std::string kernel_name, pattern;
  int dimension = 2;
  bool centre = false;
};

PatternQuery pattern_query(const Command& c, Registry& registry, ModuleLoader& loader) {
  const PatternOptions& o = c.pattern;
  if (!c.args.empty()) throw usage_error("'adaptsph " + c.name + "' takes no positional arguments; got '" + c.args[0] + "'");
  if (!o.kernel) throw usage_error("'adaptsph " + c.name + "' needs --kernel NAME (e.g. gaussian)");
  if (!o.pattern) throw usage_error("'adaptsph " + c.name + "' needs --pattern NAME");
  PatternQuery q;
  q.dimension = o.dimension.value_or(2);
  if (q.dimension != 2 && q.dimension != 3) throw usage_error("--dimension must be 2 or 3");
  const auto names = pattern_names(q.dimension);
  if (std::find(names.begin(), names.end(), *o.pattern) == names.end())
    throw InputError(SourceLocation{}, "there is no " + std::to_string(q.dimension) + "D pattern '" + *o.pattern + "'",
                     {suggestion_note(*o.pattern, names, "patterns in " + std::to_string(q.dimension) + "D")});
  q.pattern = *o.pattern;
  q.centre = o.centre;
  q.kernel_name = *o.kernel;
  q.module = load_kernel(q.kernel_name, q.dimension, registry, loader, *q.params);
  q.kernel = dynamic_cast<const KernelModule*>(q.module.get());
  if (!q.kernel) throw InputError(SourceLocation{}, "kernel '" + q.kernel_name + "' is not a KernelModule");
  return q;
}

std::string label(const PatternQuery& q) {
  return q.pattern + (q.centre ? " pattern with centre" : " pattern") + ", " + std::to_string(q.dimension) +
         "D, kernel " + q.kernel_name;
}

void check_eps(const PatternQuery& q, double eps) {
  if (!(eps > 0.0) || eps >= q.kernel->support())
    throw usage_error("eps = " + std::to_string(eps) + " must be in (0, " + std::to_string(q.kernel->support()) +
                      "), below the support of kernel " + q.kernel_name);
}

int pattern_command(const Command& c, Registry& registry, ModuleLoader& loader) {
  const PatternOptions& o = c.pattern;
  if (o.eps_range || o.alpha_range) throw usage_error("--eps-range and --alpha-range belong to 'adaptsph pattern-map'");
  if (!o.eps || !o.alpha) throw usage_error("'adaptsph pattern' needs --eps E and --alpha A");
  const std::string masses = o.masses.value_or("optimised");
  if (masses != "optimised" && masses != "equal") throw usage_error("--masses is 'equal' or 'optimised', not '" + masses + "'");
  PatternQuery q = pattern_query(c, registry, loader);
  const double eps = *o.eps, alpha = *o.alpha;
  check_eps(q, eps);
  if (!(alpha > 0.0)) throw usage_error("--alpha must be positive");

  const auto offsets = pattern_offsets(q.pattern, q.dimension, eps, q.centre);
  const std::size_t n = offsets.size();
  const std::vector<double> equal(n, 1.0 / static_cast<double>(n));
  const std::vector<double> optimised = optimal_mass_fractions(*q.kernel, q.dimension, offsets, alpha);
  const std::vector<double>& lambda = masses == "equal" ? equal : optimised;
  const double e_optimised = density_disturbance(*q.kernel, q.dimension, offsets, alpha, optimised);
  const double e_equal = density_disturbance(*q.kernel, q.dimension, offsets, alpha, equal);

  std::cout << label(q) << ", eps = " << eps << ", alpha = " << alpha << ", " << masses << " masses\n";
  std::cout << n << " children; offsets in units of the parent h, h_child = " << alpha << " h\n";
  std::cout << "child" << std::setw(14) << "x" << std::setw(14) << "y";
  if (q.dimension == 3) std::cout << std::setw(14) << "z";
  std::cout << std::setw(16) << "lambda" << '\n';
  std::cout << std::fixed;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    std::cout << std::setw(5) << i;
    for (int d = 0; d < q.dimension; ++d) std::cout << std::setw(14) << std::setprecision(8) << offsets[i][d];
    std::cout << std::setw(16) << std::setprecision(10) << lambda[i] << '\n';
    sum += lambda[i];
  }
  std::cout << std::defaultfloat << std::setprecision(10);
  std::cout << "sum lambda = " << sum << '\n';
  std::cout << "E optimised masses = " << std::scientific << std::setprecision(6) << e_optimised << '\n';
  std::cout << "E equal masses     = " << e_equal << std::defaultfloat << "   (E in units of m_parent^2 / h^"
            << q.dimension << ", eq. 24)\n";
  const double low = *std::min_element(optimised.begin(), optimised.end());
  if (low <= 0.0) {
    double boundary = 0.0;
    const double near = nearest_positive_alpha(*q.kernel, q.dimension, offsets, alpha, 1e-3, 1.5, &boundary);
    std::cout << "the optimised masses include lambda = " << low
              << " <= 0: a deck refuses this pattern with masses = optimised";
    if (!std::isnan(near))
      std::cout << "; nearest alpha with positive masses: " << std::fixed << std::setprecision(3) << near
                << " (boundary " << std::setprecision(4) << boundary << ")" << std::defaultfloat;
    std::cout << '\n';
  }
  return ok;
}

struct Range {
  double from, to;
  int count;
  double at(int i) const { return count == 1 ? from : from + (to - from) * i / (count - 1); }
};

Range parse_range(const std::string& option, const std::string& text) {
  Range r{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%d%c", &r.from, &r.to, &r.count, &tail) != 3 || r.count < 1 ||
      r.count > 2000 || !(r.from <= r.to))
    throw usage_error("--" + option + " '" + text + "' is not FROM:TO:N with FROM <= TO and 1 <= N <= 2000");
  return r;
}

/// The plotting script: installed beside the executable's share directory, or in the source tree.
std::filesystem::path plot_script() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "adaptsph" / "pattern_map.py";
    if (fs::exists(installed)) return installed;
  }
  return fs::path(ADAPTSPH_SOURCE_DIR) / "tools" / "plot" / "pattern_map.py";
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

int pattern_map_command(const Command& c, Registry& registry, ModuleLoader& loader) {
  const PatternOptions& o = c.pattern;
  if (o.eps || o.alpha) throw usage_error("'adaptsph pattern-map' takes --eps-range and --alpha-range, not --eps/--alpha");
  if (o.masses && *o.masses != "optimised")
    throw usage_error("'adaptsph pattern-map' maps optimised masses (equal masses are always positive)");
  if (c.output.empty()) throw usage_error("'adaptsph pattern-map' needs -o MAP.csv");
  PatternQuery q = pattern_query(c, registry, loader);
  const Range eps = parse_range("eps-range", o.eps_range.value_or("0.02:1:50"));
  const Range alpha = parse_range("alpha-range", o.alpha_range.value_or("0.5:1.5:101"));
  check_eps(q, eps.from);
  check_eps(q, eps.to);
  if (!(alpha.from > 0.0)) throw usage_error("--alpha-range must start above 0");

  std::vector<double> low(static_cast<std::size_t>(eps.count) * alpha.count);
  const auto start = std::chrono::steady_clock::now();
  // Rows are independent; kernel shapes are pure functions, safe to call from several threads.
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < eps.count; ++i) {
    const auto offsets = pattern_offsets(q.pattern, q.dimension, eps.at(i), q.centre);
    for (int j = 0; j < alpha.count; ++j) {
      const auto lambda = optimal_mass_fractions(*q.kernel, q.dimension, offsets, alpha.at(j));
      low[static_cast<std::size_t>(i) * alpha.count + j] = *std::min_element(lambda.begin(), lambda.end());
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::filesystem::path csv = c.output;
  std::ofstream out(csv);
  if (!out) throw InputError(SourceLocation{}, "cannot write '" + csv.string() + "'");
  out << "eps,alpha,min_lambda,positive\n" << std::setprecision(12);
  for (int i = 0; i < eps.count; ++i)
    for (int j = 0; j < alpha.count; ++j) {
      const double v = low[static_cast<std::size_t>(i) * alpha.count + j];
      out << eps.at(i) << ',' << alpha.at(j) << ',' << v << ',' << (v > 0.0 ? 1 : 0) << '\n';
    }
  out.close();

  // Per eps, the alpha intervals where every optimised lambda is positive; their ends, refined by
  // bisection between grid points, are the critical alphas (paper Sect. 4.2: about 0.945 for the
  // Gaussian hexagonal and triangular patterns with centre at eps = 2/3).
  std::filesystem::path critical_csv = csv;
  critical_csv.replace_filename(csv.stem().string() + "-critical.csv");
  std::ofstream crit(critical_csv);
  if (!crit) throw InputError(SourceLocation{}, "cannot write '" + critical_csv.string() + "'");
  crit << "eps,alpha_from,alpha_to\n" << std::setprecision(10);
  std::cout << label(q) << ", optimised masses: " << eps.count << " x " << alpha.count << " (eps, alpha) in "
            << std::setprecision(3) << seconds << " s\n";
  std::cout << "alpha where every optimised lambda > 0 (ends refined to 1e-6; '[' or ']' = the end of the range):\n";
  std::cout << std::setw(10) << "eps" << "   alpha\n";
  for (int i = 0; i < eps.count; ++i) {
    const double* row = &low[static_cast<std::size_t>(i) * alpha.count];
    const auto offsets = pattern_offsets(q.pattern, q.dimension, eps.at(i), q.centre);
    auto edge = [&](int j) {  // the sign change between grid points j and j + 1
      return positive_mass_boundary(*q.kernel, q.dimension, offsets, alpha.at(j), alpha.at(j + 1), 1e-6);
    };
    std::ostringstream line;
    line << std::fixed << std::setprecision(5);
    int runs = 0;
    for (int j = 0; j < alpha.count; ++j) {
      if (!(row[j] > 0.0) || (j > 0 && row[j - 1] > 0.0)) continue;
      int last = j;
      while (last + 1 < alpha.count && row[last + 1] > 0.0) ++last;
      const double from = j == 0 ? alpha.from : edge(j - 1), to = last == alpha.count - 1 ? alpha.to : edge(last);
      crit << eps.at(i) << ',';  // an end of the range is no boundary: left empty
      if (j > 0) crit << from;
      crit << ',';
      if (last < alpha.count - 1) crit << to;
      crit << '\n';
      line << (runs++ ? ", " : "") << (j == 0 ? "[" : "(") << from << ", " << to
           << (last == alpha.count - 1 ? "]" : ")");
    }
    std::cout << std::setw(10) << std::setprecision(5) << eps.at(i) << "   " << (runs ? line.str() : "none") << '\n';
  }
  crit.close();
  std::cout << "wrote " << csv.string() << " and " << critical_csv.string() << '\n';

  std::filesystem::path png = csv;
  png.replace_extension(".png");
  const char* python_env = std::getenv("ADAPTSPH_PYTHON");
  const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
  const std::filesystem::path script = plot_script();
  if (!std::filesystem::exists(script) || !std::filesystem::exists(python)) {
    std::cout << "no picture: " << (std::filesystem::exists(script) ? python : script.string())
              << " does not exist; the CSV files are complete\n";
    return ok;
  }
  const std::string title = label(q) + ", optimised masses";
  const std::string cmd = shell_quote(python) + " " + shell_quote(script.string()) + " " + shell_quote(csv.string()) +
                          " " + shell_quote(critical_csv.string()) + " " + shell_quote(png.string()) + " " +
                          shell_quote(title);
  std::cout.flush();
  if (std::system(cmd.c_str()) == 0)
    std::cout << "wrote " << png.string() << '\n';
  else
    std::cout << "no picture: " << python << " could not draw it (needs matplotlib: apt install python3-matplotlib; "
              << "set ADAPTSPH_PYTHON to use another interpreter); the CSV files are complete\n";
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
  const bool pattern_tool = c.name == "pattern" || c.name == "pattern-map";
  if (!pattern_tool && c.pattern.any())
    throw usage_error("--kernel, --pattern, --centre, --eps, --alpha, --dimension, --masses, --eps-range and "
                      "--alpha-range belong to 'adaptsph pattern' and 'adaptsph pattern-map'");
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
  if (c.name == "pattern") return pattern_command(c, registry, loader);
  if (c.name == "pattern-map") return pattern_map_command(c, registry, loader);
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
  std::vector<std::string> commands = {"run", "check", "list", "describe", "docs", "pattern", "pattern-map", "help", "version"};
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
