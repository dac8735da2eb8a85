#pragma once
// A 64-bit FNV-1a hash of texts and files: what tells a study's finished case, or a checkpoint,
// that it was made by the same deck and the same build. A fingerprint, not a defence against anyone.
#include <adaptsph/export.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace adaptsph {

class ADAPTSPH_API Fingerprint {
 public:
  void add(const char* data, std::size_t n);
  void add(const std::string& s);  ///< with a terminator, so "ab" + "c" differs from "a" + "bc"
  void add_file(const std::filesystem::path& p);
  std::string hex() const;

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

/// The running program's build: the executable and every library it has loaded from outside the
/// system directories (libadaptsph, the module libraries, plugins), by content.
ADAPTSPH_API std::string build_fingerprint();

}  // namespace adaptsph
