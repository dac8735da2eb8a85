// Deviatoric strength: hypoelastic stress with the Jaumann rate (eqs. 7-9, deviatoric.hpp) and von
// Mises perfect plasticity by radial return (eqs. 10-11). 2D is plane strain.
#include "deviatoric.hpp"
#include "solid.hpp"

#include <adaptsph/dimension.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <cmath>

namespace adaptsph::solid {
namespace {

class Strength : public Module {
 public:
  Strength(const ModuleArgs& a, std::string name, bool plastic)
      : material_(MaterialConstants::from(a)),
        groups_(material_.groups),
        plastic_(plastic) {
    material_.require_elastic("strength/" + name);
    shear_ = material_.shear_modulus();
    if (plastic) yield_ = a.params.real("yield_stress");
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::strength);
    velocity_gradient_ = d.reads<Tensor>("velocity_gradient");
    stress_ = d.updates<Tensor>("stress");
    density_ = d.reads<Scalar>("density");
    sound_speed_ = d.updates<Scalar>("sound_speed");
    von_mises_ = d.writes<Scalar>("von_mises");
    if (plastic_) plastic_strain_ = d.writes<Scalar>("plastic_strain");
  }
  void setup(Simulation& sim) override { groups_.resolve(sim.particles, {}); }

  void run(Stage, Simulation& sim) override {
    with_dimension(sim.dimension(), [&]<int D>() { update<D>(sim); });
  }

 private:
  template <int D>
  void update(Simulation& sim) {
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const double* L = velocity_gradient_.in(p);
    double* S = stress_.in(p);
    double* vm = von_mises_.in(p);
    double* ep = plastic_ ? plastic_strain_.in(p) : nullptr;
    const double* rho = density_.in(p);
    double* c = sound_speed_.in(p);
    const double dt = sim.dt, G = shear_;
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      double* s = S + i * D * D;
      jaumann_trial<D>(L + i * D * D, s, G, dt);
      double mises = von_mises<D>(s);
      if (plastic_ && mises > yield_) {
        const double f = yield_ / mises;  // eqs. 10-11: radial return onto the yield surface
        for (int k = 0; k < D * D; ++k) s[k] *= f;
        ep[i] += (mises - yield_) / (3.0 * G);
        mises = yield_;
      }
      vm[i] = mises;
      c[i] = longitudinal_sound_speed(c[i], G, rho[i]);
    }
  }

  MaterialConstants material_;
  GroupSelection groups_;
  bool plastic_;
  double shear_ = 0.0, yield_ = 0.0;
  FieldReader<Tensor> velocity_gradient_;
  FieldWriter<Tensor> stress_;
  FieldReader<Scalar> density_;
  FieldWriter<Scalar> sound_speed_, von_mises_, plastic_strain_;
};

class Elastic : public Strength {
 public:
  explicit Elastic(const ModuleArgs& a) : Strength(a, "elastic", false) {}
};
class VonMises : public Strength {
 public:
  explicit VonMises(const ModuleArgs& a) : Strength(a, "von_mises", true) {}
};

}  // namespace

void register_strength(Registrar& r) {
  r.add<Elastic>(Schema("strength", "elastic",
                        "Hypoelastic deviatoric stress with the Jaumann rate (eqs. 7-9); G from the material's E, nu. "
                        "2D is plane strain."));
  Schema s("strength", "von_mises",
           "Elastic-perfectly plastic: von Mises yield with radial return (eqs. 10-11), tracking the equivalent "
           "plastic strain. 2D is plane strain.");
  s.real("yield_stress", dim::pressure, "yield strength sigma_y").above(0);
  r.add<VonMises>(std::move(s));
}

}  // namespace adaptsph::solid
