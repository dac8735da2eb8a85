#pragma once
// The registry: (category, name) -> factory + parameter schema. Filled by each module library's
// one register function, the same for built-in modules and third-party plugins.
#include <adaptsph/module.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace adaptsph {

/// The categories a module can belong to.
ADAPTSPH_API const std::vector<std::string>& module_categories();

using Factory = std::function<std::unique_ptr<Module>(const ModuleArgs&)>;

struct ADAPTSPH_API ModuleEntry {
  std::shared_ptr<const void> library;  ///< keeps the library loaded; declared first, destroyed last
  Schema schema;
  Factory factory;
  std::string library_file;
};

/// What a library's register function fills in.
class ADAPTSPH_API Registrar {
 public:
  void add(Schema schema, Factory factory);
  template <class M>
  void add(Schema schema) {
    add(std::move(schema), [](const ModuleArgs& a) { return std::unique_ptr<Module>(new M(a)); });
  }
  std::vector<ModuleEntry>& entries() { return entries_; }

 private:
  std::vector<ModuleEntry> entries_;
};

/// Deletes a module, then lets go of its library: no module outlives the code it runs.
struct ADAPTSPH_API ModuleDeleter {
  std::shared_ptr<const void> library;
  void operator()(Module* m) const { delete m; }
};
using ModulePtr = std::unique_ptr<Module, ModuleDeleter>;

class ADAPTSPH_API Registry {
 public:
  /// Adds a library's entries; a name registered twice is an error naming both files.
  void add(const std::string& library_file, std::shared_ptr<const void> library, Registrar&& registrar);

  const ModuleEntry* find(const std::string& category, const std::string& name) const;
  /// Entries of one category (all when empty), sorted by category and name.
  std::vector<const ModuleEntry*> list(const std::string& category = "") const;
  std::vector<std::string> names(const std::string& category) const;
  ModulePtr create(const ModuleEntry& entry, const ModuleArgs& args) const;

 private:
  std::vector<ModuleEntry> entries_;
};

}  // namespace adaptsph
