#pragma once
// What a module library exports. Every library, built in or third party, ends with one line:
//
//   ADAPTSPH_PLUGIN(register_my_modules)
//
// where `void register_my_modules(adaptsph::Registrar&)` adds its modules.
#include <adaptsph/registry.hpp>

#include <cstddef>
#include <cstdio>
#include <exception>

/// Bumped whenever the module interface changes incompatibly.
#define ADAPTSPH_ABI_VERSION 3

#define ADAPTSPH_STR_(x) #x
#define ADAPTSPH_STR(x) ADAPTSPH_STR_(x)
/// Compiler, standard library, language standard and scalar/index types: a plugin built with a
/// different combination cannot safely share C++ objects with the framework.
#define ADAPTSPH_BUILD_FINGERPRINT                                                        \
  "compiler=" __VERSION__ " libstdc++=" ADAPTSPH_STR(_GLIBCXX_RELEASE) " cxx=" ADAPTSPH_STR( \
      __cplusplus) " scalar=double index=int64"

namespace adaptsph {
/// The fingerprint the framework library itself was built with.
ADAPTSPH_API const char* framework_build_fingerprint();
}  // namespace adaptsph

#define ADAPTSPH_PLUGIN(register_function)                                                              \
  extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_abi() { return ADAPTSPH_ABI_VERSION; } \
  extern "C" __attribute__((visibility("default"))) const char* adaptsph_plugin_fingerprint() {         \
    return ADAPTSPH_BUILD_FINGERPRINT;                                                                  \
  }                                                                                                     \
  extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_register(                      \
      adaptsph::Registrar* registrar, char* error, std::size_t error_size) noexcept {                  \
    try {                                                                                               \
      register_function(*registrar);                                                                    \
      return 0;                                                                                         \
    } catch (const std::exception& e) {                                                                 \
      std::snprintf(error, error_size, "%s", e.what());                                                 \
    } catch (...) {                                                                                     \
      std::snprintf(error, error_size, "unknown exception");                                            \
    }                                                                                                   \
    return 1;                                                                                           \
  }
