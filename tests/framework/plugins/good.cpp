// A well-formed test plugin: one condition that does nothing but count its calls.
#include <adaptsph/plugin.hpp>

namespace {
class Noop : public adaptsph::Module {
 public:
  explicit Noop(const adaptsph::ModuleArgs&) {}
};
void register_good(adaptsph::Registrar& r) {
  adaptsph::Schema s("condition", "test_noop", "does nothing (loader tests)");
  s.real("strength", adaptsph::dim::none, "unused").optional("1");
  r.add<Noop>(std::move(s));
}
}  // namespace
ADAPTSPH_PLUGIN(register_good)
