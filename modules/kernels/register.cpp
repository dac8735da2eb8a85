// The kernel family: one library, adaptsph_kernels, registering every kernel/* module.
// Deck: [Kernel] type = gaussian []   (no parameters: the smoothing length is the particles').
#include "kernels.hpp"

#include <adaptsph/plugin.hpp>

namespace {
void register_kernels(adaptsph::Registrar& r) {
  adaptsph::kernels::register_gaussian(r);
  adaptsph::kernels::register_cubic_spline(r);
  adaptsph::kernels::register_wendland(r);
}
}  // namespace

ADAPTSPH_PLUGIN(register_kernels)
