// Johnson-Cook flow stress, damage and adiabatic heating (modules/solid: strength/johnson_cook,
// damage/johnson_cook, damage/max_plastic_strain), checked on a single material point against the
// closed forms of eqs. 12-15.
//
// The modules are built from a deck's [Materials] block and loaded from the built library, as a run
// loads them, then driven through their stages on one particle with a prescribed isochoric,
// spin-free velocity gradient: 2D pure shear L = diag(r, -r) (plane strain, equivalent strain rate
// 2 r / sqrt(3)) or 3D tension L = diag(r, -r/2, -r/2) (equivalent rate r). The loading is
// proportional, so the deviator keeps its direction, the radial return is exact, and the plastic
// strain is the equivalent strain minus the elastic part sigma / 3G: the stress on the yield
// surface solves sigma = sigma_y(e - sigma / 3G, rate, T) (eq. 12), whose root is found here by
// bisection. Each test prints its largest measured deviation ("[measured] ...").
#include "../support/registry.hpp"

#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/scheduler.hpp>
#include <adaptsph/setup.hpp>
#include <adaptsph/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

Registry& registry() {
  return adaptsph::testing::loaded_registry({{"strength", "johnson_cook"},
                                   {"strength", "von_mises"},
                                   {"damage", "johnson_cook"},
                                   {"damage", "max_plastic_strain"}});
}

// ---- the closed forms ----

struct Flow {
  double A, B, n, C, m, rate0, room, melt;
  double homologous(double T) const { return melt > 0 ? std::clamp((T - room) / (melt - room), 0.0, 1.0) : 0.0; }
  /// eq. 12, with no rate effect below rate0.
  double operator()(double ep, double rate, double T) const {
    return (A + B * std::pow(ep, n)) * (1 + C * std::log(std::max(rate / rate0, 1.0))) *
           (1 - std::pow(homologous(T), m));
  }
  double hardening_slope(double ep, double rate, double T) const {
    return B * n * std::pow(ep, n - 1) * (*this)(ep, rate, T) / (A + B * std::pow(ep, n));
  }
};

// C45E (AISI 1045) after Jaspers & Dautzenberg (2002), E and nu of Table 2.
const Flow kSteel{553.1e6, 600.8e6, 0.234, 0.0134, 1.0, 1.0, 293.15, 1733.0};
// Ti-6Al-4V-like constants: a hardening exponent near 1 and m != 1.
const Flow kTitanium{1098e6, 1092e6, 0.93, 0.014, 1.1, 1.0, 293.15, 1878.0};
const double kE = 210e9, kNu = 0.3, kG = kE / (2 * (1 + kNu)), kRho = 7700;

std::string strength_block(const Flow& f, const std::string& extra = "") {
  std::ostringstream s;
  s.precision(17);
  s << "[Strength]\n type = johnson_cook\n A = " << f.A << "\n B = " << f.B << "\n n = " << f.n << "\n C = " << f.C
    << "\n m = " << f.m << "\n reference_strain_rate = " << f.rate0 << "\n room_temperature = " << f.room
    << "\n melting_temperature = " << f.melt << "\n" << extra << "[]\n";
  return s.str();
}

/// The stress on the yield surface at equivalent strain e (proportional loading from rest):
/// sigma = sigma_y(e - sigma / 3G, rate_p, T), with the plastic rate of steady flow at total rate
/// `rate`, rate_p = rate / (1 + h / 3G) (h: the hardening slope).
double yield_surface_stress(const Flow& f, double e, double rate, double T) {
  double sigma = 0;
  double rate_p = rate;
  for (int pass = 0; pass < 3; ++pass) {
    double lo = 0, hi = 3 * kG * e;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (mid - f(e - mid / (3 * kG), rate_p, T) < 0 ? lo : hi) = mid;
    }
    sigma = 0.5 * (lo + hi);
    rate_p = rate / (1 + f.hardening_slope(e - sigma / (3 * kG), rate_p, T) / (3 * kG));
  }
  return sigma;
}

// ---- one material point driven through the modules' stages ----

class MaterialPoint {
 public:
  /// `models`: the [Strength] and optional [Damage] blocks of a material with E, nu, rho above.
  MaterialPoint(int dimension, const std::string& models)
      : dimension_(dimension), sim_(settings(dimension), DeckVariables{}) {
    std::ostringstream text;
    text.precision(17);
    text << "[Materials]\n [steel]\n density = " << kRho << "\n youngs_modulus = " << kE
         << "\n poisson_ratio = " << kNu << "\n" << models << " []\n[]\n";
    deck_ = parse_deck_text(text.str(), "point.deck");
    Diagnostics diag;
    const DeckBlock* block = deck_.root.child("Materials")->child("steel");
    const ValidationContext ctx{&variables_, dimension};
    material_ = validate(*block, framework_schema("Material"), ctx, diag);
    for (const auto& [name, category] : {std::pair<const char*, const char*>{"Strength", "strength"}, {"Damage", "damage"}}) {
      const DeckBlock* b = block->child(name);
      if (!b) continue;
      const ModuleEntry* e = registry().find(category, b->find("type")->value);
      if (!e) throw std::runtime_error(std::string("no ") + category + " module " + b->find("type")->value);
      params_.push_back(std::make_unique<Params>(validate(*b, e->schema, ctx, diag, {"type"})));
      if (diag.has_errors()) throw InputError(diag);
      ModulePtr m = registry().create(*e, ModuleArgs{*params_.back(), b->path, b->name, dimension, &material_});
      (std::string(name) == "Strength" ? strength_ : damage_) = std::move(m);
    }
    if (diag.has_errors()) throw InputError(diag);
    Scheduler scheduler;
    for (Module* m : {strength_.get(), damage_.get()}) {
      if (!m) continue;
      ModuleDeclaration d;
      m->declare(d);
      scheduler.add(*m, d, "module");
    }
    for (const auto& spec : scheduler.fields()) sim_.particles.add_field(spec);
    sim_.particles.append(1);
    sim_.particles.field("density").data[0] = kRho;
    for (Module* m : {strength_.get(), damage_.get()})
      if (m) m->setup(sim_);
  }

  /// One step of length dt at equivalent strain rate `rate` (negative: reversed). The pressure is
  /// -triaxiality * sigma_vM of the undamaged stress, or `pressure` when triaxiality is not given.
  void step(double rate, double dt, double triaxiality = 0.0) {
    double* L = sim_.particles.field("velocity_gradient").data.data();
    std::fill(L, L + dimension_ * dimension_, 0.0);
    if (dimension_ == 2) {
      L[0] = std::sqrt(3.0) / 2 * rate;
      L[3] = -L[0];
    } else {
      L[0] = rate;
      L[4] = L[8] = -rate / 2;
    }
    sim_.dt = dt;
    sim_.particles.field("sound_speed").data[0] = 0.0;
    if (damage_) damage_->run(Stage::equation_of_state, sim_);
    strength_->run(Stage::strength, sim_);
    if (sim_.particles.has_field("pressure"))
      sim_.particles.field("pressure").data[0] = -triaxiality * value("von_mises");
    if (damage_) damage_->run(Stage::damage, sim_);
    strain_ += rate * dt;
  }

  double value(const std::string& field) const { return sim_.particles.field(field).data[0]; }
  bool has(const std::string& field) const { return sim_.particles.has_field(field); }
  const double* tensor(const std::string& field) const { return sim_.particles.field(field).data.data(); }
  double strain() const { return strain_; }  ///< equivalent strain applied so far

 private:
  static ProblemSettings settings(int dimension) {
    ProblemSettings s;
    s.dimension = dimension;
    return s;
  }
  int dimension_;
  Deck deck_;
  DeckVariables variables_;
  Params material_;
  std::vector<std::unique_ptr<Params>> params_;
  ModulePtr strength_, damage_;
  Simulation sim_;
  double strain_ = 0.0;
};

// ---- flow stress ----

struct Curve {
  const char* name;
  const Flow* flow;
  int dimension;
  double rate, T;
};

// Flow-stress curves at rates below, at and far above the reference rate, and at three temperatures,
// against eq. 12 at equivalent strains from 2 % to 40 %. Tolerance 0.5 % (the backward-Euler rate of
// a step equals the steady plastic rate, so the expected deviation is far smaller).
TEST(JohnsonCookFlow, StressOnTheYieldSurfaceFollowsEq12) {
  const std::vector<Curve> curves = {
      {"steel 2D", &kSteel, 2, 1e-3, 293.15}, {"steel 2D", &kSteel, 2, 1.0, 293.15},
      {"steel 2D", &kSteel, 2, 1e2, 293.15},  {"steel 2D", &kSteel, 2, 1e4, 293.15},
      {"steel 2D", &kSteel, 2, 1e2, 700.0},   {"steel 3D", &kSteel, 3, 1e3, 1200.0},
      {"Ti 3D", &kTitanium, 3, 1e-3, 293.15}, {"Ti 3D", &kTitanium, 3, 1e3, 293.15},
      {"Ti 2D", &kTitanium, 2, 1e3, 900.0},   {"Ti 3D", &kTitanium, 3, 1e5, 1500.0},
  };
  double worst = 0;
  for (const auto& c : curves) {
    MaterialPoint p(c.dimension, strength_block(*c.flow, "initial_temperature = " + std::to_string(c.T) + "\n"));
    const double de = 1e-4, dt = de / c.rate;
    std::vector<double> checks = {0.02, 0.05, 0.1, 0.2, 0.4};
    std::size_t next = 0;
    for (int k = 1; next < checks.size(); ++k) {
      p.step(c.rate, dt);
      if (p.strain() < checks[next] - 1e-12) continue;
      const double expected = yield_surface_stress(*c.flow, p.strain(), c.rate, c.T);
      const double dev = p.value("von_mises") / expected - 1;
      worst = std::max(worst, std::fabs(dev));
      EXPECT_NEAR(dev, 0.0, 5e-3) << c.name << " rate " << c.rate << " /s, T " << c.T << " K, strain " << p.strain();
      // The plastic strain is the applied strain less the elastic part.
      EXPECT_NEAR(p.value("plastic_strain"), p.strain() - expected / (3 * kG), 1e-3 * p.strain());
      ++next;
    }
    EXPECT_GT(p.value("plastic_strain_rate"), 0.9 * c.rate);
    EXPECT_LT(p.value("plastic_strain_rate"), c.rate);
  }
  std::printf("[measured] flow stress vs eq. 12: largest deviation %.2e over %zu curves\n", worst, curves.size());
}

// Rate hardening is real: at 1e4 /s the steel is stronger than at the reference rate by
// 1 + C ln(1e4), and the rate term is not applied below the reference rate.
TEST(JohnsonCookFlow, RateAndTemperatureEffectsHaveTheClosedFormSize) {
  auto stress_at = [](double rate, double T) {
    MaterialPoint p(3, strength_block(kSteel, "initial_temperature = " + std::to_string(T) + "\n"));
    for (int k = 0; k < 1000; ++k) p.step(rate, 1e-4 / rate);
    return p.value("von_mises");
  };
  const double quasi_static = stress_at(1e-3, 293.15);
  EXPECT_NEAR(stress_at(1.0, 293.15) / quasi_static, 1.0, 1e-3);
  EXPECT_NEAR(stress_at(1e4, 293.15) / quasi_static, 1 + kSteel.C * std::log(1e4), 2e-3);
  EXPECT_NEAR(stress_at(1e-3, 1013.15) / quasi_static, 1 - (1013.15 - 293.15) / (1733 - 293.15), 2e-3);
}

// Reversing the deformation from the yield surface is elastic: the deviator shrinks by 3G per unit
// equivalent strain, the plastic strain stays put, until the deviator has reversed and reaches the
// static yield stress sigma_y(ep) on the other side (isotropic hardening). Loaded below the
// reference rate, the particle sits on the static surface and the very first reversed step is
// elastic. Loaded at 1e3 /s it sits on the rate-hardened surface, above the static one: eq. 12 with
// the plastic strain rate is then an overstress, which first relaxes by continued plastic flow at a
// falling rate; that flow adds at most (sigma - sigma_y(ep)) / 3G of plastic strain, after which
// the unloading is exactly elastic.
TEST(JohnsonCookFlow, UnloadingFromTheYieldSurfaceIsElastic) {
  for (int dimension : {2, 3}) {
    for (double rate : {0.5, 1e3}) {
      MaterialPoint p(dimension, strength_block(kSteel));
      const double de = 1e-4, dt = de / rate;
      for (int k = 0; k < 500; ++k) p.step(rate, dt);
      const double ep0 = p.value("plastic_strain"), top = p.value("von_mises");
      const double overstress = top - kSteel(ep0, 0.0, kSteel.room);
      auto signed_mises = [&] { return (p.tensor("stress")[0] > 0 ? 1 : -1) * p.value("von_mises"); };
      double previous = signed_mises(), worst = 0;
      int elastic_steps = 0, first_elastic = -1, k = 1;
      double ep = ep0;
      for (;; ++k) {
        ep = p.value("plastic_strain");
        const bool reverses = previous - 3 * kG * de < -kSteel(ep, 0.0, kSteel.room);
        p.step(-rate, dt);
        const double now = signed_mises();
        if (reverses) break;
        if (p.value("plastic_strain") == ep) {
          if (first_elastic < 0) first_elastic = k;
          ++elastic_steps;
          worst = std::max(worst, std::fabs(previous - 3 * kG * de - now) / top);
          ASSERT_EQ(p.value("plastic_strain_rate"), 0.0);
        } else {
          ASSERT_LT(first_elastic, 0) << "plastic again at unloading step " << k << " after elastic steps";
        }
        previous = now;
      }
      const double relaxation = ep - ep0;  // before the reversed yield
      std::printf("[measured] %dD, loaded at %g /s: %d elastic unloading steps from step %d, deviation from the "
                  "elastic line %.1e of sigma; relaxation %.2e (bound (sigma - sigma_y(ep)) / 3G = %.2e)\n",
                  dimension, rate, elastic_steps, first_elastic, worst, relaxation, overstress / (3 * kG));
      EXPECT_LT(worst, 1e-9);
      EXPECT_GT(elastic_steps, 30);
      if (rate < kSteel.rate0) {
        EXPECT_EQ(first_elastic, 1);
        EXPECT_EQ(relaxation, 0.0);
      } else {
        EXPECT_GT(overstress, 0.05 * top);
        EXPECT_LE(relaxation, overstress / (3 * kG));
      }
      // The step that crosses the reversed static yield surface is plastic and lands on the surface.
      EXPECT_GT(p.value("plastic_strain"), ep);
      EXPECT_LT(p.tensor("stress")[0], 0.0);
      EXPECT_NEAR(p.value("von_mises") /
                      kSteel(p.value("plastic_strain"), p.value("plastic_strain_rate"), kSteel.room),
                  1.0, 1e-9);
    }
  }
}


// ---- adiabatic heating ----

// With C = 0 and m = 1, dT/dep = beta sigma_y / (rho c) integrates in closed form: for
// theta = T* = (T - T_room) / (T_melt - T_room), d theta / dep = k (A + B ep^n) (1 - theta),
// k = beta / (rho c (T_melt - T_room)), so theta = 1 - exp(-k (A ep + B ep^(n+1) / (n+1))).
// Without a melting temperature there is no softening: T - T_room = beta (A ep + B ep^(n+1)/(n+1)) / (rho c).
TEST(JohnsonCookHeating, TemperatureRiseIsTheTaylorQuinneyFractionOfPlasticWork) {
  const double beta = 0.9, c = 480.0;
  Flow f = kSteel;
  f.C = 0;
  for (bool softening : {true, false}) {
    std::ostringstream s;
    s.precision(17);
    s << "[Strength]\n type = johnson_cook\n A = " << f.A << "\n B = " << f.B << "\n n = " << f.n
      << "\n m = 1\n" << (softening ? "melting_temperature = 1733 K\n" : "") << "specific_heat = " << c
      << " J/(kg*K)\n taylor_quinney = " << beta << "\n[]\n";
    MaterialPoint p(2, s.str());
    ASSERT_TRUE(p.has("temperature"));
    const double rate = 1e3, de = 2e-5;
    double worst = 0;
    for (double check : {0.1, 0.3, 0.6, 1.0}) {
      while (p.value("plastic_strain") < check) p.step(rate, de / rate);
      const double ep = p.value("plastic_strain");
      const double work = f.A * ep + f.B * std::pow(ep, f.n + 1) / (f.n + 1);
      const double rise = softening ? (1 - std::exp(-beta * work / (kRho * c * (f.melt - f.room)))) * (f.melt - f.room)
                                    : beta * work / (kRho * c);
      const double dev = (p.value("temperature") - f.room) / rise - 1;
      worst = std::max(worst, std::fabs(dev));
      EXPECT_NEAR(dev, 0.0, 5e-3) << (softening ? "with" : "without") << " softening, ep " << ep;
      if (softening) {
        EXPECT_NEAR(p.value("homologous_temperature"), (p.value("temperature") - f.room) / (f.melt - f.room), 1e-12);
        // and the yield stress has softened with it (eq. 12 with T*)
        EXPECT_NEAR(p.value("von_mises") / f(ep, 0, f.room + rise), 1.0, 5e-3);
      }
    }
    std::printf("[measured] temperature rise %s softening, ep up to 1: largest deviation %.2e\n",
                softening ? "with" : "without", worst);
  }
}

// A failed particle (D = 1) carries no deviator, so its plastic flow does no work and heats nothing:
// perfectly plastic JC (A = 711 MPa) with max_plastic_strain at 0.133, heated by the plastic work,
// rises by beta A ep / (rho c) up to the fracture strain and then stays at that temperature.
TEST(JohnsonCookHeating, FailedMaterialIsNotHeated) {
  const double beta = 0.9, c = 486.0, A = 711e6, fracture = 0.133;
  std::ostringstream s;
  s.precision(17);
  s << "[Strength]\n type = johnson_cook\n A = " << A << "\n B = 0\n n = 0\n specific_heat = " << c
    << " J/(kg*K)\n taylor_quinney = " << beta << "\n[]\n[Damage]\n type = max_plastic_strain\n fracture_strain = "
    << fracture << "\n[]\n";
  MaterialPoint p(2, s.str());
  const double rate = 1e3, de = 1e-4;
  while (p.value("damage") < 1.0 && p.strain() < 1.0) p.step(rate, de / rate, 1.0 / 3);
  ASSERT_EQ(p.value("damage"), 1.0);
  const double at_failure = p.value("temperature"), ep_failure = p.value("plastic_strain");
  // the step that failed it was still heated with the intact stress (D is the last step's)
  EXPECT_NEAR(at_failure - 293.15, beta * A * ep_failure / (kRho * c), 1e-9 * at_failure);
  for (int k = 0; k < 2000; ++k) p.step(rate, de / rate, 1.0 / 3);
  std::printf("[measured] failed at ep = %.4f, %.2f K; after %.2f more plastic strain %.2f K\n", ep_failure, at_failure,
              p.value("plastic_strain") - ep_failure, p.value("temperature"));
  EXPECT_GT(p.value("plastic_strain"), ep_failure + 0.1);  // the undamaged deviator goes on flowing
  EXPECT_EQ(p.value("temperature"), at_failure);
}

TEST(JohnsonCookHeating, NoTemperatureFieldUnlessAsked) {
  MaterialPoint p(2, strength_block(kSteel));
  EXPECT_FALSE(p.has("temperature"));
  EXPECT_FALSE(p.has("homologous_temperature"));
  EXPECT_FALSE(p.has("damage"));
  EXPECT_FALSE(p.has("intact_stress"));
  EXPECT_TRUE(p.has("plastic_strain_rate"));
}

// ---- damage ----

struct DamageCase {
  double triaxiality, rate, T;
};

// At constant triaxiality, strain rate and temperature, eq. 14 reaches D = 1 when the plastic strain
// since first yield equals eps_f of eq. 15. D4 and D5 are taken large so that their terms count.
// Tolerance: 0.5 % of eps_f (the crossing is resolved to one step, 1e-4 of strain). Before failure
// the particle carries (1 - D) times the undamaged stress, which keeps following eq. 12; after it no
// deviatoric stress and no tension, and its compressive pressure whole.
TEST(JohnsonCookDamage, FailsAtTheFractureStrainOfEq15) {
  const double D1 = 0.06, D2 = 3.31, D3 = -1.96, D4 = 0.05, D5 = 0.8;
  const std::vector<DamageCase> cases = {{0.0, 1e-2, 293.15}, {1.0 / 3, 1e3, 293.15},
                                         {0.8, 1e3, 293.15},  {-0.3, 1e4, 293.15},
                                         {1.0 / 3, 1e3, 800.0}, {0.6, 1e5, 1100.0}};
  double worst = 0;
  for (int dimension : {2, 3}) {
    for (const auto& c : cases) {
      std::ostringstream d;
      d << "[Damage]\n type = johnson_cook\n D1 = " << D1 << "\n D2 = " << D2 << "\n D3 = " << D3 << "\n D4 = " << D4
        << "\n D5 = " << D5 << "\n[]\n";
      MaterialPoint p(dimension, strength_block(kSteel, "initial_temperature = " + std::to_string(c.T) + "\n") + d.str());
      const double Ts = kSteel.homologous(c.T);
      // the steady plastic rate is within 0.1 % of the applied rate here; D4 ln(rate*) hardly sees it
      const double fracture =
          (D1 + D2 * std::exp(D3 * c.triaxiality)) * (1 + D4 * std::log(std::max(c.rate / 1.0, 1.0))) * (1 + D5 * Ts);
      const double de = 1e-4;
      double at_failure = -1, ep_prev = 0;
      for (int k = 0; k < 200000 && at_failure < 0; ++k) {
        ep_prev = p.value("plastic_strain");
        p.step(c.rate, de / c.rate, c.triaxiality);
        const double D = p.value("damage");
        if (D >= 1.0) {
          at_failure = p.value("plastic_strain");
        } else if (D > 0.2 && k % 97 == 0) {
          // the carried stress is (1 - D) times the undamaged one, which is on the yield surface
          const double sigma = kSteel(p.value("plastic_strain"), p.value("plastic_strain_rate"), c.T);
          ASSERT_NEAR(p.value("von_mises") / ((1 - D) * sigma), 1.0, 1e-6);
        }
      }
      ASSERT_GT(at_failure, 0) << "never failed";
      // D crossed 1 within the last step: eps_f lies between the plastic strain before and after it
      const double dev = (at_failure - fracture) / fracture;
      EXPECT_LE(ep_prev, fracture * (1 + 1e-3)) << "triaxiality " << c.triaxiality;
      EXPECT_NEAR(dev, 0.0, 5e-3) << dimension << "D, triaxiality " << c.triaxiality << " rate " << c.rate;
      worst = std::max(worst, std::fabs(dev));

      // Failed: further loading leaves no deviatoric stress, and no tension.
      for (int k = 0; k < 10; ++k) p.step(c.rate, de / c.rate, c.triaxiality);
      const double* S = p.tensor("stress");
      for (int k = 0; k < dimension * dimension; ++k) EXPECT_EQ(S[k], 0.0);
      EXPECT_EQ(p.value("von_mises"), 0.0);
      // the pressure set before the damage stage was -triaxiality * the undamaged sigma_vM
      const double undamaged = kSteel(p.value("plastic_strain"), p.value("plastic_strain_rate"), c.T);
      if (c.triaxiality > 0) {
        EXPECT_EQ(p.value("pressure"), 0.0) << "a failed particle carries no tension";
      } else if (c.triaxiality < 0) {
        EXPECT_NEAR(p.value("pressure") / (-c.triaxiality * undamaged), 1.0, 1e-9) << "compression is kept";
      }
      // the undamaged deviator keeps evolving underneath
      EXPECT_GT(p.value("plastic_strain"), at_failure);
    }
  }
  std::printf("[measured] plastic strain at D = 1 vs eps_f of eq. 15: largest deviation %.2e (12 cases)\n", worst);
}

// damage/max_plastic_strain with von Mises plasticity: D jumps to 1 at the step where the plastic
// strain e - sigma_y / 3G reaches eps_F = 0.133 (Table 2), and the stress goes with it.
TEST(MaxPlasticStrainDamage, FailsAtTheFractureStrain) {
  const double sigma_y = 711e6, fracture = 0.133, de = 1e-4;
  MaterialPoint p(2, "[Strength]\n type = von_mises\n yield_stress = 711 MPa\n[]\n"
                     "[Damage]\n type = max_plastic_strain\n fracture_strain = 0.133\n[]\n");
  int failed_at = -1;
  for (int k = 1; k <= 2000 && failed_at < 0; ++k) {
    p.step(100.0, de / 100.0, 1.0 / 3);
    const double ep = p.strain() - sigma_y / (3 * kG);
    if (p.value("damage") == 1.0) {
      failed_at = k;
      EXPECT_GE(ep, fracture - 1e-12);
      EXPECT_LT(ep - de, fracture);
    } else {
      ASSERT_EQ(p.value("damage"), 0.0);
      ASSERT_NEAR(p.value("sound_speed"), std::sqrt(4 * kG / (3 * kRho)), 1e-9 * std::sqrt(4 * kG / (3 * kRho)));
      if (ep > 0.01) {
        ASSERT_NEAR(p.value("von_mises") / sigma_y, 1.0, 1e-12);
      }
    }
  }
  ASSERT_GT(failed_at, 0);
  EXPECT_EQ(p.value("von_mises"), 0.0);
  EXPECT_EQ(p.value("pressure"), 0.0);
  // The signal speed: the harness gives a bulk speed of 0, the strength model adds the shear part
  // 4G / (3 rho), and a failed particle, carrying no deviator, loses it again.
  EXPECT_NEAR(p.value("sound_speed"), 0.0, 1e-6 * std::sqrt(4 * kG / (3 * kRho)));
  std::printf("[measured] max_plastic_strain failed at applied strain %.4f (eps_F + sigma_y / 3G = %.4f)\n",
              p.strain(), fracture + sigma_y / (3 * kG));
}

// ---- bad input: clear errors before the run ----

std::string deck_with(const std::string& material_models) {
  return R"(
[Problem]
  dimension = 2
  end_time = 1 us
[]
[Kernel]
  type = wendland_c4
[]
[Geometry]
  [block]
    type = box
    origin = '0 0'
    size = '4 mm, 4 mm'
    spacing = 0.5 mm
    density = 7700 kg/m^3
    smoothing_length_factor = 1.5
  []
[]
[Materials]
  [steel]
    density = 7700 kg/m^3
    youngs_modulus = 210 GPa
    poisson_ratio = 0.3
    [EOS]
      type = mie_gruneisen
    []
)" + material_models + R"(
  []
[]
[Integrator]
  type = leapfrog
[]
)";
}

/// The error text a deck produces: from validation, or from setup before the first step.
std::string error_of(const std::string& text) {
  Registry reg;
  ModuleLoader loader(reg);
  try {
    auto plan = Plan::build(parse_deck_text(text, "bad.deck"), reg, loader);
    plan->settings.output_directory = fs::temp_directory_path() / ("adaptsph-jc-bad-" + std::to_string(::getpid()));
    std::ostringstream log;
    try {
      run(*plan, log);
    } catch (const InputError& e) {
      fs::remove_all(plan->settings.output_directory);
      EXPECT_EQ(log.str().find("Running"), std::string::npos) << "the error came after the run started";
      return e.diagnostics().format();
    }
    fs::remove_all(plan->settings.output_directory);
  } catch (const InputError& e) {
    return e.diagnostics().format();
  }
  return "";
}

const char* kSteelJC = R"(
    [Strength]
      type = johnson_cook
      A = 553.1 MPa
      B = 600.8 MPa
      n = 0.234
      C = 0.0134
      melting_temperature = 1733 K
      %s
    []
)";

std::string jc(const std::string& extra) {
  std::string s = kSteelJC;
  s.replace(s.find("%s"), 2, extra);
  return s;
}

TEST(JohnsonCookInput, BadValuesAreReportedBeforeTheRun) {
  struct Bad {
    std::string models, expected;
  };
  const std::vector<Bad> bad = {
      {jc("").replace(jc("").find("A = 553.1"), 9, "A = -553.1"), "'A'"},
      {jc("").replace(jc("").find("n = 0.234"), 9, "n = -0.2"), "'n'"},
      {jc("room_temperature = 1800 K"), "'melting_temperature' (1733 K) must be above 'room_temperature' (1800 K)"},
      {jc("").replace(jc("").find("melting_temperature = 1733 K"), 28, "melting_temperature = 250 K"),
       "must be above 'room_temperature'"},
      {jc("initial_temperature = 1800 K"), "at or above 'melting_temperature'"},
      {jc("taylor_quinney = 0.9"), "'taylor_quinney' has no effect without 'specific_heat'"},
      {jc("taylor_quinney = 1.5\n specific_heat = 480 J/(kg*K)"), "'taylor_quinney'"},
      {jc("specific_heat = 480 J/kg"), "'specific_heat'"},
      {jc("") + "[Damage]\n type = johnson_cook\n D1 = -0.5\n D2 = 0.2\n[]\n", "D1 + D2"},
      {jc("") + "[Damage]\n type = max_plastic_strain\n fracture_strain = 0\n[]\n", "'fracture_strain'"},
      {"[Damage]\n type = johnson_cook\n D1 = 0.05\n D2 = 3.44\n[]\n",
       "reads particle field 'plastic_strain', but no module writes it"},
      {"[Strength]\n type = elastic\n[]\n[Damage]\n type = max_plastic_strain\n fracture_strain = 0.133\n[]\n",
       "reads particle field 'plastic_strain', but no module writes it"},
  };
  for (const auto& b : bad) {
    const std::string message = error_of(deck_with(b.models));
    EXPECT_NE(message.find(b.expected), std::string::npos) << "expected '" << b.expected << "' in:\n" << message;
  }
  // Damage in a material without plastic strength, next to one with plasticity: the field exists, but
  // not for these particles. The error lists the material's models.
  for (const auto& [strength, expected] :
       {std::pair<std::string, std::string>{"", "the models of [Materials/steel]: eos/mie_gruneisen [Materials/steel/EOS]\n"},
        {"[Strength]\n type = elastic\n[]\n", "strength/elastic [Materials/steel/Strength]\n"}}) {
    std::string two = deck_with(strength + "[Damage]\n type = johnson_cook\n D1 = 0.05\n D2 = 3.44\n[]\n"
                                "groups = block\n[]\n[plastic]\n density = 7700 kg/m^3\n youngs_modulus = 210 GPa\n"
                                " poisson_ratio = 0.3\n groups = other\n [EOS]\n type = mie_gruneisen\n []\n" +
                                jc(""));
    two.replace(two.find("[]\n[Materials]"), 0,
                "[other]\n type = box\n origin = '5 mm, 0'\n size = '4 mm, 4 mm'\n spacing = 0.5 mm\n"
                " density = 7700 kg/m^3\n smoothing_length_factor = 1.5\n[]\n");
    const std::string message = error_of(two);
    EXPECT_NE(message.find("[Materials/steel/Damage] damage/johnson_cook: damage grows with plastic strain, but no "
                           "model of [Materials/steel] writes 'plastic_strain'"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  // and a good deck runs
  EXPECT_EQ(error_of(deck_with(jc("specific_heat = 480 J/(kg*K)") +
                               "[Damage]\n type = johnson_cook\n D1 = 0.05\n D2 = 3.44\n D3 = -2.12\n[]\n")),
            "");
}

}  // namespace
