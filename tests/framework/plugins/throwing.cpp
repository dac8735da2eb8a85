// Its register function throws; the exception must not cross the C entry point.
#include <adaptsph/plugin.hpp>
#include <stdexcept>
namespace {
void register_throwing(adaptsph::Registrar&) { throw std::runtime_error("license server unreachable"); }
}  // namespace
ADAPTSPH_PLUGIN(register_throwing)
