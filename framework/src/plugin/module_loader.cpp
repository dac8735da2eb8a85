// Boost.DLL stays in this file: nothing else includes it.
#include <vector>  // Boost 1.74's library_info.hpp needs it first
#define BOOST_DLL_USE_STD_FS
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <adaptsph/module_loader.hpp>
#include <adaptsph/plugin.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace adaptsph {

const char* framework_build_fingerprint() { return ADAPTSPH_BUILD_FINGERPRINT; }

namespace {

namespace fs = std::filesystem;

fs::path framework_module_dir() {
  std::error_code ec;
  fs::path self = boost::dll::this_line_location(ec);
  if (ec) return {};
  return self.parent_path() / "adaptsph" / "modules";
}

bool is_library(const fs::path& p) { return p.extension() == ".so"; }

// Process-wide, for index_only_libraries(): every loader's opened and loaded libraries.
std::set<fs::path>& opened_for_index() {
  static std::set<fs::path> s;
  return s;
}
std::set<fs::path>& loaded_for_use() {
  static std::set<fs::path> s;
  return s;
}

InputError load_error(const fs::path& file, const std::string& what, std::vector<std::string> notes = {}) {
  return InputError(SourceLocation{}, "cannot load module library " + file.string() + ": " + what, std::move(notes));
}

// The index remembers which names each library provides, keyed by file, size and time stamp, so
// later runs load only the libraries a deck needs.
fs::path index_file() {
  if (const char* d = std::getenv("ADAPTSPH_CACHE_DIR"); d && *d) return fs::path(d) / "module-index.txt";
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "adaptsph" / "module-index.txt";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "adaptsph" / "module-index.txt";
  return {};
}

std::string stamp(const fs::path& lib) {
  std::error_code ec;
  auto size = fs::file_size(lib, ec);
  auto time = fs::last_write_time(lib, ec).time_since_epoch().count();
  return std::to_string(size) + ":" + std::to_string(time) + ":" + std::to_string(ADAPTSPH_ABI_VERSION);
}

using IndexCache = std::map<std::string, std::pair<std::string, std::vector<ModuleName>>>;  // file -> stamp, names

IndexCache read_index() {
  IndexCache cache;
  fs::path f = index_file();
  if (f.empty()) return cache;
  std::ifstream in(f);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string file, st, name;
    if (!std::getline(ls, file, '\t') || !std::getline(ls, st, '\t')) continue;
    std::vector<ModuleName> names;
    while (ls >> name) {
      auto slash = name.find('/');
      if (slash != std::string::npos) names.emplace_back(name.substr(0, slash), name.substr(slash + 1));
    }
    cache[file] = {st, names};
  }
  return cache;
}

void write_index(const IndexCache& cache) {
  fs::path f = index_file();
  if (f.empty()) return;
  std::error_code ec;
  fs::create_directories(f.parent_path(), ec);
  fs::path tmp = f;
  tmp += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    if (!out) return;  // an unwritable cache only costs time
    for (const auto& [file, entry] : cache) {
      out << file << '\t' << entry.first << '\t';
      for (const auto& [c, n] : entry.second) out << c << '/' << n << ' ';
      out << '\n';
    }
  }
  fs::rename(tmp, f, ec);
}

struct Library {
  std::shared_ptr<boost::dll::shared_library> handle;
  Registrar registrar;
};

// Opens a library and runs its register function after checking ABI and build fingerprint.
Library open_library(const fs::path& file) {
  Library lib;
  try {
    lib.handle = std::make_shared<boost::dll::shared_library>(file, boost::dll::load_mode::rtld_now);
  } catch (const std::exception& e) {
    throw load_error(file, e.what());
  }
  auto& h = *lib.handle;
  if (!h.has("adaptsph_plugin_abi") || !h.has("adaptsph_plugin_register") || !h.has("adaptsph_plugin_fingerprint"))
    throw load_error(file, "it is not an AdaptSPH module library (no adaptsph_plugin_abi symbol)",
                     {"a module library ends with ADAPTSPH_PLUGIN(register_function); see docs/writing-a-plugin.md"});
  int abi = h.get<int()>("adaptsph_plugin_abi")();
  if (abi != ADAPTSPH_ABI_VERSION)
    throw load_error(file, "it was built for module ABI version " + std::to_string(abi) + ", this adaptsph has " +
                               std::to_string(ADAPTSPH_ABI_VERSION),
                     {"rebuild the library against this AdaptSPH SDK"});
  std::string theirs = h.get<const char*()>("adaptsph_plugin_fingerprint")();
  std::string ours = framework_build_fingerprint();
  if (theirs != ours)
    throw load_error(file, "it was built with a different toolchain",
                     {"library:   " + theirs, "framework: " + ours, "rebuild the library with the framework's compiler"});
  char error[1024] = {0};
  int rc = h.get<int(Registrar*, char*, std::size_t)>("adaptsph_plugin_register")(&lib.registrar, error, sizeof error);
  if (rc != 0) throw load_error(file, std::string("its register function failed: ") + error);
  return lib;
}

}  // namespace

ModuleLoader::ModuleLoader(Registry& registry, bool default_paths) : registry_(registry) {
  if (!default_paths) return;
  fs::path own = framework_module_dir();
  std::error_code ec;
  if (!own.empty() && fs::is_directory(own, ec)) paths_.push_back(own);
  if (const char* env = std::getenv("ADAPTSPH_MODULE_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t colon = s.find(':', start);
      std::string part = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!part.empty()) paths_.push_back(part);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
}

void ModuleLoader::add_path(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(SourceLocation{}, "module path '" + path.string() + "' does not exist");
  paths_.insert(paths_.begin(), path);
  indexed_ = false;
}

std::vector<fs::path> ModuleLoader::libraries() {
  std::vector<fs::path> out;
  std::set<fs::path> seen;
  for (const auto& p : paths_) {
    std::error_code ec;
    std::vector<fs::path> here;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && is_library(e.path())) here.push_back(e.path());
      std::sort(here.begin(), here.end());
    } else if (fs::is_regular_file(p, ec)) {
      here.push_back(p);
    }
    for (auto& f : here) {
      fs::path c = fs::weakly_canonical(f, ec);
      if (seen.insert(c).second) out.push_back(c);
    }
  }
  return out;
}

void ModuleLoader::build_index() {
  if (indexed_) return;
  IndexCache cache = read_index();
  bool changed = false;
  index_.clear();
  for (const auto& lib : libraries()) {
    std::string key = lib.string(), st = stamp(lib);
    auto it = cache.find(key);
    if (it == cache.end() || it->second.first != st) {
      // Not indexed yet: open it once to learn its names, then let it go.
      std::vector<ModuleName> names;
      opened_for_index().insert(lib);
      {
        Library l = open_library(lib);
        for (const auto& e : l.registrar.entries()) names.emplace_back(e.schema.category, e.schema.name);
        l.registrar.entries().clear();  // factories go before their library
      }
      cache[key] = {st, names};
      changed = true;
    }
    index_[key] = cache[key].second;
  }
  if (changed) write_index(cache);
  indexed_ = true;
}

std::map<ModuleName, std::string> ModuleLoader::available() {
  build_index();
  std::map<ModuleName, std::string> out;
  for (const auto& [file, names] : index_)
    for (const auto& n : names) out.emplace(n, file);
  return out;
}

void ModuleLoader::load(const fs::path& file) {
  std::string key = fs::weakly_canonical(file).string();
  if (loaded_.count(key)) return;
  Library lib = open_library(file);
  std::shared_ptr<const void> keep = lib.handle;
  registry_.add(key, keep, std::move(lib.registrar));
  loaded_.insert(key);
  loaded_for_use().insert(key);
}

std::set<fs::path> ModuleLoader::index_only_libraries() {
  std::set<fs::path> out;
  for (const auto& lib : opened_for_index())
    if (!loaded_for_use().count(lib)) out.insert(lib);
  return out;
}

std::set<ModuleName> ModuleLoader::load_providers(const std::set<ModuleName>& names) {
  build_index();
  std::set<ModuleName> missing = names;
  for (const auto& [file, provided] : index_) {
    bool needed = std::any_of(provided.begin(), provided.end(), [&](const ModuleName& n) { return names.count(n); });
    if (!needed) continue;
    load(file);
    for (const auto& n : provided) missing.erase(n);
  }
  return missing;
}

void ModuleLoader::load_all() {
  build_index();
  for (const auto& [file, provided] : index_) load(file);
}

}  // namespace adaptsph
