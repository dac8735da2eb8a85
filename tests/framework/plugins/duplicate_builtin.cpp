// Registers a name the built-in geometry library already has.
#include <adaptsph/plugin.hpp>
namespace {
class Noop : public adaptsph::Module {
 public:
  explicit Noop(const adaptsph::ModuleArgs&) {}
};
void register_box(adaptsph::Registrar& r) { r.add<Noop>(adaptsph::Schema("geometry", "box", "a second box")); }
}  // namespace
ADAPTSPH_PLUGIN(register_box)
