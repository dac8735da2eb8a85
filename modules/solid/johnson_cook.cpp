// Johnson-Cook strength (eqs. 12-13): a flow stress that hardens with plastic strain and strain rate
// and softens with temperature, reached by a radial return (eqs. 10-11) that is consistent with the
// rate term; optional adiabatic heating from plastic work. 2D is plane strain (deviatoric.hpp).
#include "deviatoric.hpp"
#include "solid.hpp"

#include <adaptsph/dimension.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace adaptsph::solid {
namespace {

// sigma_y = (A + B ep^n) (1 + C ln(rate / rate0)) (1 - T*^m), with no rate effect below rate0 (the
// logarithm would soften there and diverge at rest) and none from temperature below room temperature.
struct FlowStress {
  double A, B, n, C, reference_rate;

  double hardening(double ep) const { return A + B * std::pow(ep, n); }
  double rate_factor(double rate) const { return rate > reference_rate ? 1.0 + C * std::log(rate / reference_rate) : 1.0; }

  // The plastic increment dep of one step of length dt from a trial von Mises stress q: the root of
  //   q - 3 G dep = sigma_y(ep + dep, dep / dt) * thermal,
  // so that the returned stress lies on the yield surface at the strain rate the step produces
  // (backward Euler). The left side falls and the right side rises with dep, so the root is unique;
  // it lies between 0 and the perfectly plastic increment (q - sigma_y(ep, 0)) / 3G. Newton steps,
  // with bisection whenever a step leaves the bracket (ep^n is infinitely steep at ep = 0), starting
  // from the increment at the last step's plastic rate: in steady flow one or two steps suffice.
  double plastic_increment(double q, double ep, double thermal, double G, double dt, double last_rate) const {
    const double static_yield = hardening(ep) * thermal;
    if (q <= static_yield) return 0.0;
    if (thermal <= 0.0) return q / (3.0 * G);  // molten: no deviatoric stress left
    double lo = 0.0, hi = (q - static_yield) / (3.0 * G);
    if (dt <= 0.0) return hi;  // no step, no rate: the rate-independent return
    double x = last_rate * dt;
    if (!(x > lo && x < hi)) x = hi;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double e = ep + x, rate = x / dt;
      const double K = hardening(e), R = rate_factor(rate);
      const double g = q - 3.0 * G * x - K * R * thermal;
      if (std::fabs(g) <= 1e-12 * q) break;
      if (g > 0)
        lo = x;
      else
        hi = x;
      const double dK = n > 0.0 ? B * n * std::pow(e, n - 1.0) : 0.0;
      const double dR = rate > reference_rate ? C / x : 0.0;
      const double slope = -3.0 * G - thermal * (dK * R + K * dR);
      double next = x - g / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::fabs(next - x) <= 1e-15 * x) break;
      x = next;
    }
    return x;
  }
};

std::string kelvin(double T) {
  std::ostringstream s;
  s << T << " K";
  return s.str();
}

class JohnsonCook : public Module {
 public:
  explicit JohnsonCook(const ModuleArgs& a)
      : material_(MaterialConstants::from(a)),
        groups_(material_.groups),
        flow_{a.params.real("A"), a.params.real("B"), a.params.real("n"), a.params.real("C"),
              a.params.real("reference_strain_rate")},
        m_(a.params.real("m")),
        room_(a.params.real("room_temperature")) {
    material_.require_elastic("strength/johnson_cook");
    shear_ = material_.shear_modulus();
    const std::string where = "[" + a.block_path + "] strength/johnson_cook: ";
    if (a.params.has("melting_temperature")) {
      melt_ = a.params.real("melting_temperature");
      if (melt_ <= room_)
        throw InputError(a.params.where("melting_temperature"),
                         where + "'melting_temperature' (" + kelvin(melt_) + ") must be above 'room_temperature' (" +
                             kelvin(room_) + ")",
                         {"temperatures are absolute: give them in K (or degC, which adds 273.15 K)"});
    }
    initial_ = a.params.has("initial_temperature") ? a.params.real("initial_temperature") : room_;
    if (melt_ > 0 && initial_ >= melt_)
      throw InputError(a.params.where("initial_temperature"),
                       where + "'initial_temperature' is at or above 'melting_temperature': the material has no "
                               "strength");
    heating_ = a.params.has("specific_heat");
    if (heating_) {
      specific_heat_ = a.params.real("specific_heat");
      taylor_quinney_ = a.params.real("taylor_quinney");
    } else if (a.params.where("taylor_quinney").known()) {
      throw InputError(a.params.where("taylor_quinney"),
                       where + "'taylor_quinney' has no effect without 'specific_heat'",
                       {"set 'specific_heat' to heat the material by its plastic work, or remove 'taylor_quinney'"});
    }
    tracks_temperature_ = heating_ || a.params.has("initial_temperature");
  }

  void declare(ModuleDeclaration& d) override {
    d.defines({"plastic_strain_rate", FieldKind::scalar, "equivalent plastic strain rate (1/s)"});
    if (tracks_temperature_)
      d.defines({"homologous_temperature", FieldKind::scalar,
                 "homologous temperature T* = (T - T_room) / (T_melt - T_room) of eq. 13 (1)"});
    d.runs_at(Stage::strength);
    velocity_gradient_ = d.reads<Tensor>("velocity_gradient");
    stress_ = d.updates<Tensor>("stress");
    density_ = d.reads<Scalar>("density");
    sound_speed_ = d.updates<Scalar>("sound_speed");
    plastic_strain_ = d.updates<Scalar>("plastic_strain");
    von_mises_ = d.writes<Scalar>("von_mises");
    plastic_strain_rate_ = d.writes<Scalar>("plastic_strain_rate");
    if (tracks_temperature_) {
      temperature_ = d.updates<Scalar>("temperature");
      homologous_temperature_ = d.writes<Scalar>("homologous_temperature");
      // The damage of the last step, when the material has a damage model: the heat is the work
      // of the deviator the particle carries, (1 - D) of the one integrated here.
      damage_ = d.reads_if_present<Scalar>("damage");
    }
  }

  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, {});
    if (!tracks_temperature_) return;
    Particles& p = sim.particles;
    double* T = temperature_.in(p);
    double* Ts = homologous_temperature_.in(p);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (groups_.contains(p.group[i])) {
        T[i] = initial_;
        Ts[i] = homologous(initial_);
      }
  }

  void run(Stage, Simulation& sim) override {
    with_dimension(sim.dimension(), [&]<int D>() { update<D>(sim); });
  }

 private:
  double homologous(double T) const { return melt_ > 0 ? (T - room_) / (melt_ - room_) : 0.0; }
  double thermal_factor(double T) const {
    const double Ts = homologous(T);
    return Ts <= 0.0 ? 1.0 : Ts >= 1.0 ? 0.0 : 1.0 - std::pow(Ts, m_);
  }

  template <int D>
  void update(Simulation& sim) {
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const double* L = velocity_gradient_.in(p);
    double* S = stress_.in(p);
    double* vm = von_mises_.in(p);
    double* ep = plastic_strain_.in(p);
    double* rate = plastic_strain_rate_.in(p);
    const double* rho = density_.in(p);
    double* c = sound_speed_.in(p);
    double* T = tracks_temperature_ ? temperature_.in(p) : nullptr;
    const double* damage = tracks_temperature_ ? damage_.in(p) : nullptr;
    double* Ts = tracks_temperature_ ? homologous_temperature_.in(p) : nullptr;
    const double dt = sim.dt, G = shear_;
    const double room_thermal = thermal_factor(room_);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      double* s = S + i * D * D;
      jaumann_trial<D>(L + i * D * D, s, G, dt);
      double mises = von_mises<D>(s);
      // The temperature of the step's start: heating within one step is small.
      const double thermal = T ? thermal_factor(T[i]) : room_thermal;
      const double dep = flow_.plastic_increment(mises, ep[i], thermal, G, dt, rate[i]);
      if (dep > 0.0) {
        const double yield = std::max(mises - 3.0 * G * dep, 0.0);
        const double f = yield / mises;  // eq. 11: back along the deviator onto the yield surface
        for (int k = 0; k < D * D; ++k) s[k] *= f;
        mises = yield;
        ep[i] += dep;
        if (heating_) {
          // Taylor-Quinney: the fraction beta of the plastic work sigma_y dep per volume becomes heat.
          const double carried = damage ? 1.0 - damage[i] : 1.0;
          T[i] += taylor_quinney_ * carried * yield * dep / (rho[i] * specific_heat_);
          Ts[i] = homologous(T[i]);
        }
      }
      rate[i] = dt > 0.0 ? dep / dt : 0.0;
      vm[i] = mises;
      c[i] = longitudinal_sound_speed(c[i], G, rho[i]);
    }
  }

  MaterialConstants material_;
  GroupSelection groups_;
  FlowStress flow_;
  double m_, room_, melt_ = 0.0, initial_ = 0.0;
  bool heating_ = false, tracks_temperature_ = false;
  double specific_heat_ = 0.0, taylor_quinney_ = 0.0, shear_ = 0.0;
  FieldReader<Tensor> velocity_gradient_;
  FieldWriter<Tensor> stress_;
  FieldReader<Scalar> density_;
  FieldWriter<Scalar> sound_speed_, plastic_strain_, von_mises_, plastic_strain_rate_;
  FieldReader<Scalar> damage_;
  FieldWriter<Scalar> temperature_, homologous_temperature_;  // when it tracks temperature
};

}  // namespace

void register_johnson_cook(Registrar& r) {
  Schema s("strength", "johnson_cook",
           "Johnson-Cook plasticity (eqs. 12-13): sigma_y = (A + B ep^n) (1 + C ln(rate / rate0)) (1 - T*^m), "
           "T* = (T - T_room) / (T_melt - T_room), reached by a radial return (eqs. 10-11) solved together with "
           "the rate term. No rate hardening below rate0, no thermal softening below room temperature. Tracks "
           "plastic_strain and plastic_strain_rate; with 'specific_heat', adiabatic heating by the plastic work "
           "(temperature, homologous_temperature). 2D is plane strain.");
  s.real("A", dim::pressure, "initial yield stress A").above(0);
  s.real("B", dim::pressure, "hardening modulus B").at_least(0);
  s.real("n", dim::none, "hardening exponent n").at_least(0);
  s.real("C", dim::none, "strain rate coefficient C").optional("0").at_least(0);
  s.real("reference_strain_rate", dim::frequency, "reference plastic strain rate rate0 of eq. 13")
      .optional("1")
      .above(0);
  s.real("m", dim::none, "thermal softening exponent m").optional("1").above(0);
  s.real("melting_temperature", dim::temperature, "melting temperature T_melt (absolute); without it, no thermal "
                                                  "softening")
      .optional()
      .above(0);
  s.real("room_temperature", dim::temperature, "room (ambient) temperature T_room of eq. 13 (absolute)")
      .optional("293.15")
      .above(0);
  s.real("initial_temperature", dim::temperature,
         "uniform initial temperature (default: room_temperature); giving it adds the temperature field")
      .optional()
      .above(0);
  s.real("specific_heat", dim::specific_heat,
         "specific heat c_p; turns on adiabatic heating dT = beta sigma_y dep / (rho c_p)")
      .optional()
      .above(0);
  s.real("taylor_quinney", dim::none, "Taylor-Quinney coefficient beta: fraction of plastic work turned into heat")
      .optional("0.9")
      .at_least(0)
      .at_most(1);
  r.add<JohnsonCook>(std::move(s));
}

}  // namespace adaptsph::solid
