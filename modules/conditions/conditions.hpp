#pragma once
#include <adaptsph/registry.hpp>

namespace adaptsph::conditions {
void register_damping(Registrar&);
void register_gravity(Registrar&);
void register_initial_velocity(Registrar&);
void register_motion(Registrar&);
}  // namespace adaptsph::conditions
