#include "conditions.hpp"

#include <adaptsph/plugin.hpp>

namespace {
void register_conditions(adaptsph::Registrar& r) {
  adaptsph::conditions::register_damping(r);
  adaptsph::conditions::register_gravity(r);
  adaptsph::conditions::register_initial_velocity(r);
  adaptsph::conditions::register_motion(r);
}
}  // namespace

ADAPTSPH_PLUGIN(register_conditions)
