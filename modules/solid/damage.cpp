// Damage: a scalar D in [0, 1] per particle that grows with plastic strain (eqs. 14-15) and scales
// the stress the particle carries (eq. 16).
//
// The strength model keeps integrating the undamaged deviator; the damaged one is what the momentum
// equation and the outputs see. So at the damage stage the undamaged deviator is kept in
// 'intact_stress' and 'stress' is scaled; before the next strength stage 'stress' is put back.
// 'intact_stress' is kept for every particle of the material, D = 0 included, so that a merge of
// damaged and intact particles averages undamaged deviators only; particles with D = 0 skip the
// restore. Compressive pressure is never scaled: a fully damaged
// particle (D = 1) keeps only its compressive pressure, and no tension and no deviatoric stress.
// Its signal speed then loses the shear part the strength model added, (1 - D) of 4G / (3 rho):
// failed material carrying no tension expands freely, and with the full shear term a particle at
// a quarter of its density would set a step half as long for a stiffness it no longer has.
#include "solid.hpp"

#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <algorithm>
#include <cmath>

namespace adaptsph::solid {
namespace {

class Damage : public Module {
 public:
  explicit Damage(const ModuleArgs& a)
      : material_(MaterialConstants::from(a)), groups_(material_.groups) {}

  void declare(ModuleDeclaration& d) override {
    d.defines({"intact_stress", FieldKind::tensor, "deviatoric stress of the undamaged material, before eq. 16 (Pa)"});
    d.runs_at(Stage::equation_of_state);
    restore_intact_ = d.reads<Tensor>("intact_stress");
    restore_damage_ = d.reads<Scalar>("damage");
    stress_ = d.writes<Tensor>("stress");
    d.runs_at(Stage::damage);
    stress_ = d.updates<Tensor>("stress");
    pressure_ = d.updates<Scalar>("pressure");
    von_mises_ = d.updates<Scalar>("von_mises");
    sound_speed_ = d.updates<Scalar>("sound_speed");
    density_ = d.reads<Scalar>("density");
    plastic_strain_ = d.reads<Scalar>("plastic_strain");
    d.needs_from_material("plastic_strain", "damage grows with plastic strain",
                          "use a plastic strength model: [Strength] type = von_mises (or johnson_cook) ... []");
    damage_ = d.updates<Scalar>("damage");
    intact_ = d.writes<Tensor>("intact_stress");
    declare_growth(d);
  }

  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, {});
    shear_ = material_.shear_modulus();
  }

  void run(Stage stage, Simulation& sim) override {
    if (stage == Stage::equation_of_state) {
      restore(sim.particles);
      return;
    }
    grow(sim);
    apply(sim.particles);
  }

 protected:
  /// Fields the damage law reads or writes at the damage stage beyond the common ones.
  virtual void declare_growth(ModuleDeclaration&) {}
  /// Advances the 'damage' field of the selected particles over the step just taken.
  virtual void grow(Simulation& sim) = 0;

  MaterialConstants material_;
  GroupSelection groups_;
  FieldWriter<Scalar> pressure_, von_mises_, damage_;
  FieldReader<Scalar> plastic_strain_;

 private:
  void restore(Particles& p) {
    const std::size_t n = p.size(), k = static_cast<std::size_t>(stress_.components(p));
    const double* D = restore_damage_.in(p);
    const double* intact = restore_intact_.in(p);
    double* S = stress_.in(p);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i)
      if (D[i] > 0.0 && groups_.contains(p.group[i])) std::copy(intact + i * k, intact + (i + 1) * k, S + i * k);
  }

  // eq. 16 on the deviator and on tension; compression is left whole.
  void apply(Particles& p) {
    const std::size_t n = p.size(), k = static_cast<std::size_t>(stress_.components(p));
    const double* D = damage_.in(p);
    double* intact = intact_.in(p);
    double* S = stress_.in(p);
    double* pr = pressure_.in(p);
    double* vm = von_mises_.in(p);
    double* c = sound_speed_.in(p);
    const double* rho = density_.in(p);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      // Kept for intact particles too: a merge averages it over its constituents, damaged or not.
      std::copy(S + i * k, S + (i + 1) * k, intact + i * k);
      if (!(D[i] > 0.0)) continue;
      const double keep = 1.0 - D[i];
      for (std::size_t q = 0; q < k; ++q) S[i * k + q] *= keep;
      if (pr[i] < 0.0) pr[i] *= keep;
      vm[i] *= keep;
      // The strength stage set c^2 = c_bulk^2 + 4G / (3 rho); the carried deviator is (1 - D) of it.
      c[i] = std::sqrt(std::max(c[i] * c[i] - D[i] * 4.0 * shear_ / (3.0 * rho[i]), 0.0));
    }
  }

  FieldWriter<Tensor> stress_, intact_;
  FieldWriter<Scalar> sound_speed_;
  FieldReader<Scalar> density_;
  double shear_ = 0.0;
  // What restore() reads, at the equation-of-state stage.
  FieldReader<Tensor> restore_intact_;
  FieldReader<Scalar> restore_damage_;
};

// eq. 14 with the fracture strain of eq. 15:
//   eps_f = (D1 + D2 exp(D3 sigma*)) (1 + D4 ln rate*) (1 + D5 T*),  sigma* = -p / sigma_vM,
// from the undamaged stress. rate* = rate / rate0 counts from 1 (no rate effect below rate0, as in
// strength/johnson_cook); T* is the homologous temperature of strength/johnson_cook when it tracks
// temperature, else 0. Where eq. 15 gives eps_f <= 0, any plastic strain fails the particle.
class JohnsonCookDamage : public Damage {
 public:
  explicit JohnsonCookDamage(const ModuleArgs& a)
      : Damage(a),
        d1_(a.params.real("D1")),
        d2_(a.params.real("D2")),
        d3_(a.params.real("D3")),
        d4_(a.params.real("D4")),
        d5_(a.params.real("D5")),
        reference_rate_(a.params.real("reference_strain_rate")) {
    if (!(d1_ + d2_ > 0.0))
      throw a.params.param_error("D1", "D1 + D2 = " + std::to_string(d1_ + d2_) +
                                           " is the fracture strain at zero triaxiality (eq. 15) and must be positive");
  }

 private:
  void declare_growth(ModuleDeclaration& d) override {
    d.defines({"damage_plastic_strain", FieldKind::scalar, "equivalent plastic strain already counted in the damage (1)"});
    seen_ = d.updates<Scalar>("damage_plastic_strain");
    // There only when the strength model tracks temperature.
    homologous_temperature_ = d.reads_if_present<Scalar>("homologous_temperature");
  }
  void setup(Simulation& sim) override {
    Damage::setup(sim);
    Particles& p = sim.particles;
    const double* ep = plastic_strain_.in(p);
    double* seen = seen_.in(p);
    for (std::size_t i = 0; i < p.size(); ++i) seen[i] = ep[i];
  }

  void grow(Simulation& sim) override {
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const double* ep = plastic_strain_.in(p);
    const double* pr = pressure_.in(p);
    const double* vm = von_mises_.in(p);
    const double* Ts = homologous_temperature_.in(p);
    double* seen = seen_.in(p);
    double* D = damage_.in(p);
    const double dt = sim.dt;
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      const double dep = ep[i] - seen[i];
      seen[i] = ep[i];
      if (!(dep > 0.0) || D[i] >= 1.0) continue;
      const double triaxiality = vm[i] > 0.0 ? -pr[i] / vm[i] : 0.0;
      const double rate = dt > 0.0 ? dep / dt / reference_rate_ : 1.0;
      const double homologous = Ts ? std::clamp(Ts[i], 0.0, 1.0) : 0.0;
      const double fracture = (d1_ + d2_ * std::exp(d3_ * triaxiality)) * (1.0 + d4_ * std::log(std::max(rate, 1.0))) *
                              (1.0 + d5_ * homologous);
      D[i] = fracture > 0.0 ? std::min(1.0, D[i] + dep / fracture) : 1.0;
    }
  }

  double d1_, d2_, d3_, d4_, d5_, reference_rate_;
  FieldWriter<Scalar> seen_;
  FieldReader<Scalar> homologous_temperature_;
};

// A failure criterion: D jumps from 0 to 1 where the equivalent plastic strain reaches eps_F.
class MaxPlasticStrain : public Damage {
 public:
  explicit MaxPlasticStrain(const ModuleArgs& a) : Damage(a), fracture_strain_(a.params.real("fracture_strain")) {}

 private:
  void grow(Simulation& sim) override {
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const double* ep = plastic_strain_.in(p);
    double* D = damage_.in(p);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i)
      if (ep[i] >= fracture_strain_ && groups_.contains(p.group[i])) D[i] = 1.0;
  }

  double fracture_strain_;
};

}  // namespace

void register_damage(Registrar& r) {
  {
    Schema s("damage", "johnson_cook",
             "Johnson-Cook cumulative damage (eqs. 14-16): D = sum dep / eps_f, eps_f = (D1 + D2 exp(D3 sigma*)) "
             "(1 + D4 ln rate*) (1 + D5 T*), sigma* = -p / sigma_vM. The deviatoric stress and tension are scaled by "
             "1 - D; compressive pressure is kept, so at D = 1 a particle carries compression only. No rate effect "
             "below the reference rate; T* comes from strength/johnson_cook when it tracks temperature, else 0. "
             "Needs a plastic strength model in the same material.");
    s.real("D1", dim::none, "D1 of eq. 15");
    s.real("D2", dim::none, "D2 of eq. 15").optional("0");
    s.real("D3", dim::none, "D3 of eq. 15 (triaxiality exponent, usually negative)").optional("0");
    s.real("D4", dim::none, "D4 of eq. 15 (strain rate)").optional("0");
    s.real("D5", dim::none, "D5 of eq. 15 (temperature)").optional("0");
    s.real("reference_strain_rate", dim::frequency, "reference plastic strain rate rate0 of rate* = rate / rate0")
        .optional("1")
        .above(0);
    r.add<JohnsonCookDamage>(std::move(s));
  }
  {
    Schema s("damage", "max_plastic_strain",
             "Failure at a fracture strain: D = 1 once the equivalent plastic strain reaches eps_F (Table 2), 0 "
             "before; a failed particle keeps its compressive pressure only. Needs a plastic strength model in the "
             "same material.");
    s.real("fracture_strain", dim::none, "fracture strain eps_F").above(0);
    r.add<MaxPlasticStrain>(std::move(s));
  }
}

}  // namespace adaptsph::solid
