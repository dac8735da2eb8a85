// Registers into a category that does not exist.
#include <adaptsph/plugin.hpp>
namespace {
class Noop : public adaptsph::Module {
 public:
  explicit Noop(const adaptsph::ModuleArgs&) {}
};
void register_kernal(adaptsph::Registrar& r) { r.add<Noop>(adaptsph::Schema("kernal", "test_gauss", "misspelt")); }
}  // namespace
ADAPTSPH_PLUGIN(register_kernal)
