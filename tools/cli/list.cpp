// adaptsph list [CATEGORY]: every available module, by category.
#include "cli.hpp"

#include <adaptsph/module_reference.hpp>

#include <algorithm>
#include <iostream>

namespace adaptsph::cli {

namespace {

int list(const Invocation& call) {
  if (call.args.size() > 1) throw InputError(SourceLocation{}, "'adaptsph list' takes at most one category");
  const std::string category = call.args.empty() ? "" : call.args[0];
  const auto& categories = module_categories();
  if (!category.empty() && std::find(categories.begin(), categories.end(), category) == categories.end())
    throw InputError(SourceLocation{}, "there is no module category '" + category + "'",
                     {suggestion_note(category, categories, "categories")});
  call.loader.load_all();
  print_module_list(std::cout, call.registry, category);
  return ok;
}

}  // namespace

Command list_command() {
  return {"list", "  list [CATEGORY]                       every available module, with its category\n", nullptr, list};
}

}  // namespace adaptsph::cli
