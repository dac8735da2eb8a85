// adaptsph describe NAME: a module's parameters, types, units and defaults.
#include "cli.hpp"

#include <adaptsph/module_reference.hpp>

#include <iostream>

namespace adaptsph::cli {

namespace {

int describe(const Invocation& call) {
  if (call.args.size() != 1) throw InputError(SourceLocation{}, "'adaptsph describe' takes one module name");
  call.loader.load_all();
  const std::string& want = call.args[0];
  std::vector<const ModuleEntry*> hits;
  std::vector<std::string> all;
  for (const auto* e : call.registry.list()) {
    all.push_back(e->schema.full_name());
    if (e->schema.full_name() == want || e->schema.name == want) hits.push_back(e);
  }
  if (hits.empty()) {
    std::vector<std::string> names;
    for (const auto* e : call.registry.list())
      names.push_back(want.find('/') == std::string::npos ? e->schema.name : e->schema.full_name());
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

}  // namespace

Command describe_command() {
  return {"describe", "  describe NAME                         a module's parameters (NAME or CATEGORY/NAME)\n", nullptr,
          describe};
}

}  // namespace adaptsph::cli
