#pragma once
// Material models for solids and fluids: equations of state, deviatoric strength, damage.
#include <adaptsph/groups.hpp>
#include <adaptsph/registry.hpp>

#include <string>

namespace adaptsph::solid {

void register_eos(Registrar&);
void register_strength(Registrar&);
void register_johnson_cook(Registrar&);
void register_damage(Registrar&);

/// The material block a model sits in; its constants and groups.
struct MaterialConstants {
  std::string block;           ///< "Materials/steel"
  double density = 0.0;        ///< rho0
  double youngs_modulus = 0.0; ///< 0 when not given
  double poisson_ratio = -2.0; ///< < -1 when not given
  std::vector<std::string> groups;
  BlockErrors errors;  ///< errors about the material block, at its place in the deck

  static MaterialConstants from(const ModuleArgs& a);
  /// Young's modulus and Poisson's ratio, or an InputError naming the model that needs them.
  void require_elastic(const std::string& model) const;
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
};

}  // namespace adaptsph::solid
