#include <adaptsph/registry.hpp>

#include <algorithm>
#include <tuple>

namespace adaptsph {

const std::vector<std::string>& module_categories() {
  static const std::vector<std::string> c = {
      "kernel",  "eos",        "strength", "damage",   "contact",  "refinement_criterion", "refinement_pattern",
      "coarsening_criterion", "coarsening_strategy", "integrator", "output", "geometry", "condition", "body"};
  return c;
}

void Registrar::add(Schema schema, Factory factory) {
  ModuleEntry e;
  e.schema = std::move(schema);
  e.factory = std::move(factory);
  entries_.push_back(std::move(e));
}

void Registry::add(const std::string& file, std::shared_ptr<const void> library, Registrar&& registrar) {
  Diagnostics diag;
  auto& cats = module_categories();
  std::vector<ModuleEntry> fresh;
  for (auto& e : registrar.entries()) {
    const std::string full = e.schema.full_name();
    if (std::find(cats.begin(), cats.end(), e.schema.category) == cats.end()) {
      diag.error({}, file + ": registers '" + full + "' in unknown category '" + e.schema.category + "'")
          .notes.push_back(suggestion_note(e.schema.category, cats, "categories"));
      continue;
    }
    auto twin = [&](const ModuleEntry& o) { return o.schema.full_name() == full; };
    auto it = std::find_if(entries_.begin(), entries_.end(), twin);
    auto it2 = std::find_if(fresh.begin(), fresh.end(), twin);
    if (it != entries_.end() || it2 != fresh.end()) {
      const std::string& first = it != entries_.end() ? it->library_file : file;
      diag.error({}, file + ": registers '" + full + "', which " + first + " already registered")
          .notes.push_back("each (category, name) may be registered once; rename one of them");
      continue;
    }
    e.library = library;
    e.library_file = file;
    fresh.push_back(std::move(e));
  }
  if (diag.has_errors()) throw InputError(diag);
  for (auto& e : fresh) entries_.push_back(std::move(e));
}

const ModuleEntry* Registry::find(const std::string& category, const std::string& name) const {
  for (const auto& e : entries_)
    if (e.schema.category == category && e.schema.name == name) return &e;
  return nullptr;
}

std::vector<const ModuleEntry*> Registry::list(const std::string& category) const {
  std::vector<const ModuleEntry*> out;
  for (const auto& e : entries_)
    if (category.empty() || e.schema.category == category) out.push_back(&e);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) {
    return std::tie(a->schema.category, a->schema.name) < std::tie(b->schema.category, b->schema.name);
  });
  return out;
}

std::vector<std::string> Registry::names(const std::string& category) const {
  std::vector<std::string> out;
  for (const auto* e : list(category)) out.push_back(e->schema.name);
  return out;
}

ModulePtr Registry::create(const ModuleEntry& entry, const ModuleArgs& args) const {
  std::unique_ptr<Module> m = entry.factory(args);
  return ModulePtr(m.release(), ModuleDeleter{entry.library});
}

}  // namespace adaptsph
