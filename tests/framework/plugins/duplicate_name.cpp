// Registers the same (category, name) twice.
#include <adaptsph/plugin.hpp>
namespace {
class Noop : public adaptsph::Module {
 public:
  explicit Noop(const adaptsph::ModuleArgs&) {}
};
void register_twice(adaptsph::Registrar& r) {
  r.add<Noop>(adaptsph::Schema("condition", "test_twice", "first"));
  r.add<Noop>(adaptsph::Schema("condition", "test_twice", "second"));
}
}  // namespace
ADAPTSPH_PLUGIN(register_twice)
