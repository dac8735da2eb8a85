#include <adaptsph/fingerprint.hpp>
#include <adaptsph/module_loader.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

namespace adaptsph {

namespace fs = std::filesystem;

void Fingerprint::add(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= static_cast<unsigned char>(data[i]);
    h_ *= 1099511628211ull;
  }
}

void Fingerprint::add(const std::string& s) {
  add(s.data(), s.size());
  add("\0", 1);
}

void Fingerprint::add_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    add(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
}

std::string Fingerprint::hex() const {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h_));
  return out;
}

std::string build_fingerprint() {
  Fingerprint f;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) f.add_file(exe);
  // Not the libraries a stale module index opened and let go, which may still be mapped: a run
  // right after a build would otherwise fingerprint differently from the next one.
  const auto index_only = ModuleLoader::index_only_libraries();
  std::ifstream maps("/proc/self/maps");
  std::vector<std::string> libraries;
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.rfind("/usr/", 0) == 0 || path.rfind("/lib", 0) == 0) continue;  // the system's
    if (path.find(".so") == std::string::npos || index_only.count(path)) continue;
    libraries.push_back(path);
  }
  std::sort(libraries.begin(), libraries.end());
  libraries.erase(std::unique(libraries.begin(), libraries.end()), libraries.end());
  for (const auto& lib : libraries) f.add_file(lib);
  return f.hex();
}

}  // namespace adaptsph
