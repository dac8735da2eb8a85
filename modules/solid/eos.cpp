// Equations of state: pressure and sound speed from density.
#include "solid.hpp"

#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <cmath>

namespace adaptsph::solid {
namespace {

// Shared by the equations of state: which particles, and the loop over them.
class EquationOfState : public Module {
 public:
  explicit EquationOfState(const ModuleArgs& a) : material_(MaterialConstants::from(a)), groups_(material_.groups) {}

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::equation_of_state);
    density_ = d.reads<Scalar>("density");
    pressure_ = d.writes<Scalar>("pressure");
    sound_speed_ = d.writes<Scalar>("sound_speed");
  }
  void setup(Simulation& sim) override { groups_.resolve(sim.particles, {}); }
  void run(Stage, Simulation& sim) override {
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const double* rho = density_.in(p);
    double* pr = pressure_.in(p);
    double* c = sound_speed_.in(p);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      pr[i] = pressure(rho[i]);
      c[i] = sound_speed(rho[i]);
    }
  }

 protected:
  virtual double pressure(double rho) const = 0;
  virtual double sound_speed(double rho) const = 0;
  MaterialConstants material_;

 private:
  GroupSelection groups_;
  FieldReader<Scalar> density_;
  FieldWriter<Scalar> pressure_, sound_speed_;
};

// p = c^2 (rho - rho0), eq. 6.
class MieGruneisen : public EquationOfState {
 public:
  explicit MieGruneisen(const ModuleArgs& a) : EquationOfState(a) {
    if (a.params.has("sound_speed")) {
      c_ = a.params.real("sound_speed");
    } else {
      material_.require_elastic("eos/mie_gruneisen without 'sound_speed'");
      c_ = std::sqrt(material_.bulk_modulus() / material_.density);  // bulk sound speed
    }
  }

 private:
  double pressure(double rho) const override { return c_ * c_ * (rho - material_.density); }
  double sound_speed(double) const override { return c_; }
  double c_;
};

// p = B ((rho / rho0)^gamma - 1), B = rho0 c^2 / gamma (weakly compressible fluids).
class Tait : public EquationOfState {
 public:
  explicit Tait(const ModuleArgs& a)
      : EquationOfState(a), c_(a.params.real("sound_speed")), gamma_(a.params.real("gamma")) {}

 private:
  double pressure(double rho) const override {
    return material_.density * c_ * c_ / gamma_ * (std::pow(rho / material_.density, gamma_) - 1.0);
  }
  double sound_speed(double rho) const override {
    return c_ * std::pow(rho / material_.density, 0.5 * (gamma_ - 1.0));
  }
  double c_, gamma_;
};

}  // namespace

void register_eos(Registrar& r) {
  {
    Schema s("eos", "mie_gruneisen",
             "Linear Mie-Grueneisen equation of state p = c^2 (rho - rho0) (eq. 6); c is the bulk sound speed "
             "sqrt(K / rho0) from the material's E and nu unless given.");
    s.real("sound_speed", dim::velocity, "speed of sound c (default: sqrt(E / (3 (1 - 2 nu)) / rho0))")
        .optional()
        .above(0);
    r.add<MieGruneisen>(std::move(s));
  }
  {
    Schema s("eos", "tait", "Tait equation of state for weakly compressible fluids, p = B ((rho/rho0)^gamma - 1).");
    s.real("sound_speed", dim::velocity, "reference speed of sound c0; B = rho0 c0^2 / gamma").above(0);
    s.real("gamma", dim::none, "Tait exponent").optional("7").above(0);
    r.add<Tait>(std::move(s));
  }
}

}  // namespace adaptsph::solid
