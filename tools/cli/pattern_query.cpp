#include "pattern_query.hpp"

#include <algorithm>

namespace adaptsph::cli {

namespace {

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

}  // namespace

void add_pattern_options(po::options_description& opts) {
  opts.add_options()("kernel", po::value<std::string>(), "kernel module (e.g. gaussian)")(
      "pattern", po::value<std::string>(), "refinement pattern name")(
      "centre", po::bool_switch(), "the pattern has a child at the parent's position")(
      "dimension", po::value<int>(), "2 or 3 (default 2)")("masses", po::value<std::string>(), "equal or optimised");
}

PatternQuery pattern_query(const Invocation& call) {
  const std::string command = "'adaptsph " + call.command + "'";
  if (!call.args.empty()) throw usage_error(command + " takes no positional arguments; got '" + call.args[0] + "'");
  const auto kernel = call.get<std::string>("kernel"), pattern = call.get<std::string>("pattern");
  if (!kernel) throw usage_error(command + " needs --kernel NAME (e.g. gaussian)");
  if (!pattern) throw usage_error(command + " needs --pattern NAME");
  PatternQuery q;
  q.dimension = call.get<int>("dimension").value_or(2);
  if (q.dimension != 2 && q.dimension != 3) throw usage_error("--dimension must be 2 or 3");
  const auto names = pattern_names(q.dimension);
  if (std::find(names.begin(), names.end(), *pattern) == names.end())
    throw InputError(SourceLocation{}, "there is no " + std::to_string(q.dimension) + "D pattern '" + *pattern + "'",
                     {suggestion_note(*pattern, names, "patterns in " + std::to_string(q.dimension) + "D")});
  q.pattern = *pattern;
  q.centre = call.get<bool>("centre").value_or(false);
  q.kernel_name = *kernel;
  q.module = load_kernel(q.kernel_name, q.dimension, call.registry, call.loader, *q.params);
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

}  // namespace adaptsph::cli
