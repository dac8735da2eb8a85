#include "solid.hpp"

#include <adaptsph/plugin.hpp>


namespace adaptsph::solid {

MaterialConstants MaterialConstants::from(const ModuleArgs& a) {
  if (!a.material)
    throw a.params.block_error("a material model belongs inside [Materials/<name>]");
  MaterialConstants m;
  m.block = a.block_path.substr(0, a.block_path.rfind('/'));
  m.density = a.material->real("density");
  if (a.material->has("youngs_modulus")) m.youngs_modulus = a.material->real("youngs_modulus");
  if (a.material->has("poisson_ratio")) m.poisson_ratio = a.material->real("poisson_ratio");
  m.groups = a.material->names("groups");
  m.errors = BlockErrors(*a.material);
  return m;
}

void MaterialConstants::require_elastic(const std::string& model) const {
  std::vector<std::string> missing;
  if (youngs_modulus <= 0) missing.push_back("youngs_modulus");
  if (poisson_ratio < -1) missing.push_back("poisson_ratio");
  if (!missing.empty())
    throw errors.block_error(model + " needs " + join(missing, " and ") + " in the material block");
}

namespace {
void register_solid(Registrar& r) {
  register_eos(r);
  register_strength(r);
  register_johnson_cook(r);
  register_damage(r);
}
}  // namespace

}  // namespace adaptsph::solid

ADAPTSPH_PLUGIN(adaptsph::solid::register_solid)
