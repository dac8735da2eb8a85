// Whole runs through Plan::build and run(), with a probe module that captures the final state.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

struct Captured {
  Particles particles{2};
  double time = 0;
  long long steps = 0;
  int setups = 0;
  std::map<std::string, double> monitors;
};
Captured* g_capture = nullptr;

class Probe : public Module {
 public:
  explicit Probe(const ModuleArgs&) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::output);
    d.reads<Vector>("position");
    d.reads<Vector>("velocity");
  }
  void setup(Simulation&) override { ++g_capture->setups; }
  void finish(Simulation& sim) override {
    g_capture->particles = sim.particles;
    g_capture->time = sim.time;
    g_capture->steps = sim.step;
    g_capture->monitors = sim.monitors;
  }
};

Captured run_deck(const std::string& text) {
  Captured c;
  g_capture = &c;
  Registry registry;
  Registrar test_modules;
  test_modules.add<Probe>(Schema("output", "test_probe", "captures the final state"));
  registry.add("(test)", nullptr, std::move(test_modules));
  ModuleLoader loader(registry);
  Deck deck = parse_deck_text(text, "run.deck");
  auto plan = Plan::build(deck, registry, loader);
  plan->settings.output_directory = fs::temp_directory_path() / ("adaptsph-run-" + std::to_string(::getpid()));
  std::ostringstream log;
  run(*plan, log);
  fs::remove_all(plan->settings.output_directory);
  g_capture = nullptr;
  return c;
}

const char* kThrow = R"(
v0 = 3 m/s
W = 4 mm
[Problem]
  dimension = 2
  end_time = 0.25 s
[]
[Geometry]
  [block]
    type = box
    origin = '0 0'
    size = '4 mm 2 mm'
    spacing = 1 mm
    density = 1000 kg/m^3
  []
[]
[Conditions]
  [throw]
    type = initial_velocity
    velocity = 'v0 * x / W, v0'
  []
  [gravity]
    type = gravity
    acceleration = '0 -9.81 m/s^2'
  []
[]
[Integrator]
  type = leapfrog
  dt = ${DT}
[]
[Outputs]
  [probe]
    type = test_probe
  []
[]
)";

std::string with_dt(const std::string& dt) {
  std::string t = kThrow;
  return "DT = " + dt + "\n" + t;
}

}  // namespace

// Leapfrog integrates a constant acceleration exactly: x = x0 + v0 t - g t^2 / 2 to round-off.
TEST(Run, LeapfrogIsExactUnderUniformGravity) {
  Captured c = run_deck(with_dt("1 ms"));
  EXPECT_EQ(c.steps, 250);
  EXPECT_NEAR(c.time, 0.25, 1e-15);
  const double t = 0.25, g = 9.81, v0 = 3.0;
  ASSERT_EQ(c.particles.size(), 8u);
  const FieldArray& x = c.particles.field("position");
  const FieldArray& v = c.particles.field("velocity");
  for (std::size_t i = 0; i < c.particles.size(); ++i) {
    // Initial lattice: cell centres of a 4 x 2 grid with 1 mm spacing, made in id order (the run
    // stores the particles in cell order, so index i need not be id i).
    const auto k = static_cast<std::size_t>(c.particles.id[i]);
    double x0 = 0.0005 + 0.001 * (k % 4), y0 = 0.0005 + 0.001 * (k / 4);
    double vx = v0 * x0 / 0.004;
    EXPECT_NEAR(x.at(i)[0], x0 + vx * t, 1e-12) << i;
    EXPECT_NEAR(x.at(i)[1], y0 + v0 * t - 0.5 * g * t * t, 1e-12) << i;
    EXPECT_NEAR(v.at(i)[0], vx, 1e-12) << i;
    EXPECT_NEAR(v.at(i)[1], v0 - g * t, 1e-12) << i;
  }
}

// condition/damping alone: every particle's velocity decays as v0 exp(-c t), and the work it
// publishes is the kinetic energy lost. The leapfrog's kick uses the velocity at the start of the
// step, so the decay is first order in c dt: the error is measured at two steps and must shrink
// with the step (halving dt halves it).
TEST(Run, DampingDecaysTheVelocityAndAccountsForTheEnergy) {
  auto damped = [](const std::string& dt) {
    std::string t = with_dt(dt);
    const std::string gravity = "  [gravity]\n    type = gravity\n    acceleration = '0 -9.81 m/s^2'\n  []\n";
    t.replace(t.find(gravity), gravity.size(), "  [drag]\n    type = damping\n    coefficient = 10 1/s\n  []\n");
    return run_deck(t);
  };
  const double c = 10, t = 0.25, v0 = 3.0, m = 1000 * 1e-6;  // 1 mm^2 cells of 1000 kg/m^3, per unit thickness
  double error[2];
  int k = 0;
  for (const char* dt : {"1 ms", "0.5 ms"}) {
    Captured run = damped(dt);
    ASSERT_EQ(run.particles.size(), 8u);
    const FieldArray& v = run.particles.field("velocity");
    double kinetic0 = 0, kinetic = 0, worst = 0;
    for (std::size_t i = 0; i < run.particles.size(); ++i) {
      const auto id = static_cast<std::size_t>(run.particles.id[i]);
      const double vx0 = v0 * (0.0005 + 0.001 * (id % 4)) / 0.004;
      for (double u0 : {vx0, v0}) kinetic0 += 0.5 * m * u0 * u0;
      kinetic += 0.5 * m * (v.at(i)[0] * v.at(i)[0] + v.at(i)[1] * v.at(i)[1]);
      worst = std::max(worst, std::abs(v.at(i)[1] / (v0 * std::exp(-c * t)) - 1));
    }
    const double dissipated = run.monitors.at("Conditions/drag/dissipated_energy");
    std::printf("[ measured ] dt = %s: velocity against v0 exp(-c t) %.2e, (kinetic + dissipated) / initial - 1 = %.2e\n", dt,
                worst, (kinetic + dissipated) / kinetic0 - 1);
    EXPECT_LT(worst, 0.02);  // first order: c dt = 0.01 per step over 250 steps, about (c dt / 2) c t
    EXPECT_NEAR((kinetic + dissipated) / kinetic0, 1.0, 0.02);
    error[k++] = worst;
  }
  EXPECT_NEAR(error[0] / error[1], 2.0, 0.2);
}

// The last step is shortened to land on end_time exactly.
TEST(Run, LastStepLandsOnEndTime) {
  Captured c = run_deck(with_dt("0.3 ms"));
  EXPECT_EQ(c.steps, 834);  // ceil(0.25 / 0.0003)
  EXPECT_NEAR(c.time, 0.25, 1e-14);
  const FieldArray& v = c.particles.field("velocity");
  EXPECT_NEAR(v.at(0)[1], 3.0 - 9.81 * 0.25, 1e-11);
}

TEST(Run, SetupRunsOncePerModule) {
  Captured c = run_deck(with_dt("1 ms"));
  EXPECT_EQ(c.setups, 1);
}

namespace {

// The state the first time the output stage runs: after the start's force evaluation, before any step.
Particles* g_first = nullptr;
class FirstStateProbe : public Module {
 public:
  explicit FirstStateProbe(const ModuleArgs&) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::output);
    d.reads<Tensor>("velocity_gradient");
  }
  void run(Stage, Simulation& sim) override {
    if (g_first->size() == 0) *g_first = sim.particles;
  }
};

// A block whose velocity is the linear field v = A x, every entry of A different, so that a
// transposed or misplaced component shows.
Particles first_state(int dimension) {
  Particles first(dimension);
  g_first = &first;
  Registry registry;
  Registrar test_modules;
  test_modules.add<FirstStateProbe>(Schema("output", "first_state_probe", "captures the state after the start"));
  registry.add("(test)", nullptr, std::move(test_modules));
  ModuleLoader loader(registry);
  const std::string velocity =
      dimension == 2 ? "'(300 * x - 170 * y) * r, (230 * x + 110 * y) * r'"
                     : "'(300 * x - 170 * y + 50 * z) * r, (230 * x + 110 * y - 90 * z) * r, (-60 * x + 140 * y + 20 * z) * r'";
  const std::string text = std::string("r = 1 1/s\n[Problem]\n  dimension = ") + std::to_string(dimension) +
                           "\n  end_time = 1 s\n  max_steps = 1\n[]\n[Kernel]\n  type = wendland_c2\n[]\n"
                           "[Geometry]\n  [block]\n    type = box\n    origin = '" +
                           (dimension == 2 ? "0 0" : "0 0 0") + "'\n    size = '" +
                           (dimension == 2 ? "9 mm, 7 mm" : "7 mm, 6 mm, 5 mm") +
                           "'\n    spacing = 1 mm\n    density = 2700 kg/m^3\n  []\n[]\n"
                           "[Materials]\n  [aluminium]\n    density = 2700 kg/m^3\n    youngs_modulus = 70 GPa\n"
                           "    poisson_ratio = 0.33\n    [EOS]\n      type = mie_gruneisen\n    []\n  []\n[]\n"
                           "[Conditions]\n  [motion]\n    type = initial_velocity\n    velocity = " +
                           velocity + "\n  []\n[]\n[Integrator]\n  type = leapfrog\n[]\n"
                           "[Outputs]\n  [probe]\n    type = first_state_probe\n  []\n[]\n";
  auto plan = Plan::build(parse_deck_text(text, "linear.deck"), registry, loader);
  plan->settings.output_directory = fs::temp_directory_path() / ("adaptsph-linear-" + std::to_string(::getpid()));
  std::ostringstream log;
  run(*plan, log);
  fs::remove_all(plan->settings.output_directory);
  g_first = nullptr;
  return first;
}

}  // namespace

// With the gradient correction (the default), the velocity gradient L M^-1 of a linear velocity
// field is the field's gradient at every particle whose M is well conditioned, the surfaces and
// corners of the block included (Bonet and Lok 1999): the pair sums' L and M are checked entry
// by entry. The tolerance allows M^-1's round-off (condition number below about 20).
TEST(Run, CorrectedVelocityGradientOfALinearFieldIsExact) {
  for (int d : {2, 3}) {
    const Particles p = first_state(d);
    ASSERT_GT(p.size(), 30u) << d << "D";
    const double A2[4] = {300, -170, 230, 110};
    const double A3[9] = {300, -170, 50, 230, 110, -90, -60, 140, 20};
    const double* A = d == 2 ? A2 : A3;
    const FieldArray& L = p.field("velocity_gradient");
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = 0; k < d * d; ++k) worst = std::max(worst, std::abs(L.at(i)[k] - A[k]));
    std::printf("%dD, %zu particles: largest error of an entry of L %.3g 1/s (entries up to 300 1/s)\n", d, p.size(), worst);
    EXPECT_LT(worst, 1e-9 * 300) << d << "D: largest error of an entry of L, s^-1";
  }
}
