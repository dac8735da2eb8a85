#pragma once
// Material models for solids and fluids: equations of state, deviatoric strength, damage.
#include <adaptsph/groups.hpp>
#include <adaptsph/registry.hpp>

#include <optional>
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

/// Which strength model each material has, for its damage model to check: damage grows with
/// plastic strain, so it needs a plastic one. A strength model holds one record while it exists;
/// the key is the material's parameter block, which lives as long as the plan holding both.
class StrengthRecord {
 public:
  struct Entry {
    std::string model;  ///< "strength/von_mises"
    bool plastic;
  };
  StrengthRecord(const Params* material, std::string model, bool plastic);
  ~StrengthRecord();
  StrengthRecord(const StrengthRecord&) = delete;
  StrengthRecord& operator=(const StrengthRecord&) = delete;
  static std::optional<Entry> of(const Params* material);

 private:
  const Params* material_;
};

}  // namespace adaptsph::solid
