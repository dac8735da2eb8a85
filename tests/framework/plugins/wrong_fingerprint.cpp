// Right ABI, but built (it says) with another compiler.
#include <adaptsph/plugin.hpp>
extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_abi() { return ADAPTSPH_ABI_VERSION; }
extern "C" __attribute__((visibility("default"))) const char* adaptsph_plugin_fingerprint() {
  return "compiler=other-compiler-1.0 libstdc++=0 cxx=0 scalar=float index=int32";
}
extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_register(adaptsph::Registrar*, char*,
                                                                               std::size_t) noexcept {
  return 0;
}
