// Needs a symbol nobody provides, so loading it with RTLD_NOW fails.
#include <adaptsph/plugin.hpp>
extern "C" int adaptsph_test_symbol_that_does_not_exist();
namespace {
void register_unresolved(adaptsph::Registrar&) { adaptsph_test_symbol_that_does_not_exist(); }
}  // namespace
ADAPTSPH_PLUGIN(register_unresolved)
