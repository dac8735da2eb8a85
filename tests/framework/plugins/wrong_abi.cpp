// Claims a module ABI this framework does not have.
#include <cstddef>
extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_abi() { return 999; }
extern "C" __attribute__((visibility("default"))) const char* adaptsph_plugin_fingerprint() { return "x"; }
extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_register(void*, char*, std::size_t) { return 0; }
