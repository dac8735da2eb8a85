// Whole runs through Plan::build and run(), with a probe module that captures the final state.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

struct Captured {
  Particles particles{2};
  double time = 0;
  long long steps = 0;
  int setups = 0;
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
