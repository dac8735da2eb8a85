// A library as module ABI 1 built them: its modules declared fields by name, so it links against
// the ModuleDeclaration member functions of that ABI (named here by their mangled names). The
// loader must get far enough to refuse it by its version, not fail on a missing symbol.
#include <cstddef>

using Declare = void* (*)(void*, void*);
extern "C" void* abi1_reads(void*, void*) __asm__(
    "_ZN8adaptsph17ModuleDeclaration5readsESt6vectorINSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEESaIS7_EE");
extern "C" void* abi1_writes(void*, void*) __asm__(
    "_ZN8adaptsph17ModuleDeclaration6writesESt6vectorINSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEESaIS7_EE");
extern "C" void* abi1_initialises(void*, void*) __asm__(
    "_ZN8adaptsph17ModuleDeclaration11initialisesESt6vectorINSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEESaIS7_"
    "EE");

// Taking their addresses makes the library need them when it is loaded.
extern "C" {
__attribute__((visibility("default"))) Declare abi1_declarations[] = {abi1_reads, abi1_writes, abi1_initialises};
}

extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_abi() { return 1; }
extern "C" __attribute__((visibility("default"))) const char* adaptsph_plugin_fingerprint() { return "x"; }
extern "C" __attribute__((visibility("default"))) int adaptsph_plugin_register(void*, char*, std::size_t) { return 0; }
