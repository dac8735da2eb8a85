#pragma once
// Finds module libraries on the search path and loads those that provide the names a deck uses.
#include <adaptsph/registry.hpp>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace adaptsph {

using ModuleName = std::pair<std::string, std::string>;  ///< (category, name)

class ADAPTSPH_API ModuleLoader {
 public:
  /// The default search path: the module directory beside the framework library (build tree
  /// or install prefix), then each directory of ADAPTSPH_MODULE_PATH (colon-separated).
  explicit ModuleLoader(Registry& registry, bool default_paths = true);

  /// Adds a directory (every *.so in it) or a library file, searched before the defaults.
  void add_path(const std::filesystem::path& path);
  const std::vector<std::filesystem::path>& search_path() const { return paths_; }

  /// Loads the libraries that provide `names`; names no library provides are returned.
  std::set<ModuleName> load_providers(const std::set<ModuleName>& names);
  /// Loads every library on the search path (for list, describe and docs).
  void load_all();

  /// Every (category, name) some library on the path provides, with its library file, from the
  /// index: no library is loaded for this.
  std::map<ModuleName, std::string> available();

  /// Loads one library, checking ABI and build fingerprint first; throws InputError naming the file.
  void load(const std::filesystem::path& library);

  /// The libraries this process opened only to index them (canonical paths), never loaded for
  /// use: the dynamic loader may keep them mapped after they are let go, and only when the index
  /// was stale, so they are no part of the build a run is made with (build_fingerprint()).
  static std::set<std::filesystem::path> index_only_libraries();

 private:
  std::vector<std::filesystem::path> libraries();
  void build_index();

  Registry& registry_;
  std::vector<std::filesystem::path> paths_;
  std::set<std::string> loaded_;
  std::map<std::string, std::vector<ModuleName>> index_;  // library file -> names
  bool indexed_ = false;
};

}  // namespace adaptsph
