// geometry/box lattices and holes, geometry/region_group: whole decks through Plan::build and
// run(), with a probe module that captures the particles after setup.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

Particles* g_capture = nullptr;

class Probe : public Module {
 public:
  explicit Probe(const ModuleArgs&) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::output);
    d.reads<Vector>("position");
    d.reads<Scalar>("mass");
  }
  void setup(Simulation& sim) override { *g_capture = sim.particles; }
};

// A deck around `geometry` (the inside of [Geometry]), one tiny step long.
std::string deck(int dimension, const std::string& geometry, const std::string& variables = "") {
  return variables + "\n[Problem]\n  dimension = " + std::to_string(dimension) +
         "\n  end_time = 1 ms\n[]\n[Geometry]\n" + geometry +
         "[]\n[Conditions]\n  [gravity]\n    type = gravity\n    acceleration = '" +
         std::string(dimension == 2 ? "0 -9.81" : "0 0 -9.81") + " m/s^2'\n  []\n[]\n[Integrator]\n  type = leapfrog\n  dt = 1 ms\n[]\n[Outputs]\n  [probe]\n    type = test_probe\n  []\n[]\n";
}

// A geometry module whose particles join a group of another name ('grips'), as a plugin might.
class GripMaker : public Module {
 public:
  explicit GripMaker(const ModuleArgs&) {}
  void declare(ModuleDeclaration& d) override {
    d.initialises<Vector>("position");
    mass_ = d.initialises<Scalar>("mass");
    h_ = d.initialises<Scalar>("h");
  }
  void setup(Simulation& sim) override {
    std::size_t i = sim.particles.append(1);
    sim.particles.group[i] = sim.particles.group_index("grips");
    mass_.in(sim.particles)[i] = 1;
    h_.in(sim.particles)[i] = 1;
  }
  FieldWriter<Scalar> mass_, h_;
};

struct Fixture {
  Registry registry;
  ModuleLoader loader{registry};
  Fixture() {
    Registrar test_modules;
    test_modules.add<Probe>(Schema("output", "test_probe", "captures the particles after setup"));
    test_modules.add<GripMaker>(Schema("geometry", "test_grip_maker", "one particle in group 'grips'"));
    registry.add("(test)", nullptr, std::move(test_modules));
  }
};

// Builds and runs the deck; returns the particles as set up, and the run log. The fixture (which
// holds the loaded module libraries) must outlive any exception a module throws.
Particles run_deck(Fixture& f, const std::string& text, std::string* log_text = nullptr) {
  Particles p(2);
  g_capture = &p;
  Deck d = parse_deck_text(text, "geometry.deck");
  auto plan = Plan::build(d, f.registry, f.loader);
  plan->settings.output_directory = fs::temp_directory_path() / ("adaptsph-geometry-" + std::to_string(::getpid()));
  std::ostringstream log;
  try {
    run(*plan, log);
  } catch (...) {
    fs::remove_all(plan->settings.output_directory);
    g_capture = nullptr;
    throw;
  }
  fs::remove_all(plan->settings.output_directory);
  g_capture = nullptr;
  if (log_text) *log_text = log.str();
  return p;
}

Particles run_deck(const std::string& text, std::string* log_text = nullptr) {
  Fixture f;
  return run_deck(f, text, log_text);
}

// The message of the InputError the deck raises (at build or at setup), or "" if none.
std::string input_error(const std::string& text) {
  Fixture f;
  try {
    run_deck(f, text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string box(const std::string& name, const std::string& origin, const std::string& size, const std::string& extra = "",
                const std::string& spacing = "1 mm") {
  return "  [" + name + "]\n    type = box\n    origin = '" + origin + "'\n    size = '" + size + "'\n    spacing = " +
         spacing + "\n    density = 1000 kg/m^3\n" + extra + "  []\n";
}

double total_mass(const Particles& p) {
  double m = 0;
  for (double v : p.field("mass").data) m += v;
  return m;
}

std::array<double, 3> pos(const Particles& p, std::size_t i) {
  std::array<double, 3> q{0, 0, 0};
  for (int d = 0; d < p.dimension(); ++d) q[d] = p.field("position").at(i)[d];
  return q;
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// For each particle: the nearest-neighbour distance and how many neighbours are that close (1e-9 relative).
struct Neighbours {
  std::vector<double> nearest;
  std::vector<int> count;
};
Neighbours neighbours(const Particles& p) {
  Neighbours n;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double best = 1e300;
    std::vector<double> ds;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) ds.push_back(dist(pos(p, i), pos(p, j)));
    for (double d : ds) best = std::min(best, d);
    n.nearest.push_back(best);
    n.count.push_back(static_cast<int>(std::count_if(ds.begin(), ds.end(), [&](double d) { return d < best * (1 + 1e-9); })));
  }
  return n;
}

const double kRho = 1000.0, kS = 1e-3;

}  // namespace

// The default square lattice is unchanged: cell centres, mass = rho s^2, total = rho * area exactly.
TEST(Box, SquareLatticeIsTheDefaultAndUnchanged) {
  Particles p = run_deck(deck(2, box("b", "0 0", "4 mm 2 mm")));
  ASSERT_EQ(p.size(), 8u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(pos(p, i)[0], 0.0005 + 0.001 * (i % 4), 1e-15);
    EXPECT_NEAR(pos(p, i)[1], 0.0005 + 0.001 * (i / 4), 1e-15);
    EXPECT_DOUBLE_EQ(p.field("mass").data[i], kRho * kS * kS);
  }
  EXPECT_NEAR(total_mass(p), kRho * 4e-3 * 2e-3, 1e-15);
  EXPECT_EQ(p.group_names(), std::vector<std::string>{"b"});
}

// 2D hexagonal: rows s apart, offset by s/2, row distance s*sqrt(3)/2; six neighbours at distance s
// in the interior; mass per particle rho s^2 sqrt(3)/2. Count and total mass match the analytic
// area to within one lattice step per direction: |n*step - L| <= step/2.
TEST(Box, HexagonalLattice2D) {
  const double L = 20e-3, H = 10e-3, dy = kS * std::sqrt(3.0) / 2.0;
  Particles p = run_deck(deck(2, box("b", "0 0", "20 mm 10 mm", "    packing = hexagonal\n")));
  const long long nx = 20, ny = std::lround(H / dy);  // 12 rows
  ASSERT_EQ(static_cast<long long>(p.size()), nx * ny);
  for (double m : p.field("mass").data) EXPECT_DOUBLE_EQ(m, kRho * kS * kS * std::sqrt(3.0) / 2.0);
  EXPECT_NEAR(total_mass(p), kRho * L * ny * dy, 1e-12);
  // Against the analytic area: the rounded row count moves the top edge by at most dy/2.
  EXPECT_NEAR(total_mass(p), kRho * L * H, kRho * L * dy / 2);
  EXPECT_NEAR(static_cast<double>(p.size()), L * H / (kS * dy), L / kS / 2);
  // All particles inside the box; rows alternate between x offsets s/4 and 3s/4.
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto q = pos(p, i);
    EXPECT_GT(q[0], 0.0);
    EXPECT_LT(q[0], L);
    EXPECT_GT(q[1], 0.0);
    EXPECT_LT(q[1], H);
    long long row = static_cast<long long>(i) / nx;
    EXPECT_NEAR(q[0], (static_cast<double>(i % nx) + (row % 2 ? 0.75 : 0.25)) * kS, 1e-15);
    EXPECT_NEAR(q[1], (static_cast<double>(row) + 0.5) * dy, 1e-15);
  }
  Neighbours n = neighbours(p);
  int interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(n.nearest[i], kS, 1e-12) << i;
    auto q = pos(p, i);
    if (q[0] > 2 * kS && q[0] < L - 2 * kS && q[1] > 2 * kS && q[1] < H - 2 * kS) {
      EXPECT_EQ(n.count[i], 6) << i;
      ++interior;
    }
  }
  EXPECT_GT(interior, 50);
}

// 3D hexagonal = fcc: ABC-stacked close-packed layers spacing*sqrt(2/3) apart; twelve neighbours
// at distance s in the interior; volume per particle s^3/sqrt(2).
TEST(Box, HexagonalLattice3DIsFaceCentredCubic) {
  const double L = 8e-3, W = 7e-3, D = 6e-3;
  const double dy = kS * std::sqrt(3.0) / 2.0, dz = kS * std::sqrt(2.0 / 3.0);
  Particles p = run_deck(deck(3, box("b", "0 0 0", "8 mm 7 mm 6 mm", "    packing = hexagonal\n")));
  const long long nx = 8, ny = std::lround(W / dy), nz = std::lround(D / dz);
  ASSERT_EQ(static_cast<long long>(p.size()), nx * ny * nz);
  const double cell = kS * kS * kS / std::sqrt(2.0);
  for (double m : p.field("mass").data) EXPECT_NEAR(m, kRho * cell, 1e-18);
  EXPECT_NEAR(total_mass(p), kRho * L * ny * dy * nz * dz, 1e-12);
  // Against the analytic volume, within half a step on each rounded axis.
  EXPECT_NEAR(total_mass(p), kRho * L * W * D, kRho * L * (dy / 2 * D + dz / 2 * W + dy * dz / 4));
  Neighbours n = neighbours(p);
  int interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(n.nearest[i], kS, 1e-12) << i;
    auto q = pos(p, i);
    EXPECT_GT(q[1], 0.0);
    EXPECT_LT(q[1], W);
    if (q[0] > 1.6 * kS && q[0] < L - 1.6 * kS && q[1] > 1.6 * kS && q[1] < W - 1.6 * kS && q[2] > 1.6 * kS &&
        q[2] < D - 1.6 * kS) {
      EXPECT_EQ(n.count[i], 12) << i;
      ++interior;
    }
  }
  EXPECT_GT(interior, 10);
  // ABC: three distinct layer positions, the fourth layer over the first.
  auto site = [&](long long ix, long long iy, long long iz) { return pos(p, static_cast<std::size_t>(ix + nx * (iy + ny * iz))); };
  EXPECT_NEAR(site(0, 0, 3)[0], site(0, 0, 0)[0], 1e-15);
  EXPECT_NEAR(site(0, 0, 3)[1], site(0, 0, 0)[1], 1e-15);
  EXPECT_GT(std::fabs(site(0, 0, 1)[1] - site(0, 0, 0)[1]), 0.1 * kS);
  EXPECT_GT(std::fabs(site(0, 0, 2)[1] - site(0, 0, 1)[1]), 0.1 * kS);
}

// A size the step does not divide is rounded to whole cells, and the log says so.
TEST(Box, RoundedSizeIsReported) {
  std::string log;
  Particles p = run_deck(deck(2, box("b", "0 0", "4.4 mm 2 mm")), &log);
  EXPECT_EQ(p.size(), 8u);
  EXPECT_NE(log.find("'size' component 1 is 0.0044 m; the lattice fills 0.004 m"), std::string::npos) << log;
  EXPECT_EQ(log.find("'size' component 2"), std::string::npos) << log;
}

// A circular hole: the removed particles are exactly those inside, and the remaining mass is
// rho * (area - pi r^2) to within the lattice resolution (about perimeter * s / 2).
TEST(Box, CircularHoleIsRemoved) {
  const std::string vars = "xc = 10 mm\nyc = 5 mm\nr = 3 mm\n";
  Particles full = run_deck(deck(2, box("b", "0 0", "20 mm 10 mm"), vars));
  Particles p =
      run_deck(deck(2, box("b", "0 0", "20 mm 10 mm", "    remove = '(x - xc)^2 + (y - yc)^2 < r^2'\n"), vars));
  const double xc = 10e-3, yc = 5e-3, r = 3e-3;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    auto q = pos(full, i);
    if ((q[0] - xc) * (q[0] - xc) + (q[1] - yc) * (q[1] - yc) < r * r) ++inside;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(p.size(), full.size() - inside);
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto q = pos(p, i);
    EXPECT_GE((q[0] - xc) * (q[0] - xc) + (q[1] - yc) * (q[1] - yc), r * r) << i;
  }
  const double area = 20e-3 * 10e-3 - std::numbers::pi * r * r;
  EXPECT_NEAR(total_mass(p), kRho * area, kRho * 2 * std::numbers::pi * r * kS / 2);
  // Ids stay consecutive: the removed particles are never created.
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.id[i], static_cast<std::int64_t>(i));
}

// 3D: a cylinder along z and a sphere, combined with ||, and a box-shaped notch with &&.
TEST(Box, CylinderSphereAndNotchIn3D) {
  const std::string vars = "R = 1.5 mm\nS = 2 mm\nN = 1 mm\n";
  const std::string remove =
      "    remove = '(x - 3 * S)^2 + (y - S)^2 < R^2 || (x - S)^2 + (y - S)^2 + (z - S)^2 < R^2 || "
      "(x > 5 * S && y < N)'\n";
  Particles p = run_deck(deck(3, box("b", "0 0 0", "12 mm 4 mm 4 mm", remove), vars));
  const double R = 1.5e-3, S = 2e-3, N = 1e-3;
  std::size_t expected = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        double x = (i + 0.5) * kS, y = (j + 0.5) * kS, z = (k + 0.5) * kS;
        bool cyl = (x - 3 * S) * (x - 3 * S) + (y - S) * (y - S) < R * R;
        bool sph = (x - S) * (x - S) + (y - S) * (y - S) + (z - S) * (z - S) < R * R;
        bool notch = x > 5 * S && y < N;
        if (!(cyl || sph || notch)) ++expected;
      }
  EXPECT_EQ(p.size(), expected);
  EXPECT_LT(p.size(), 12u * 4 * 4);
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto q = pos(p, i);
    EXPECT_FALSE(q[0] > 5 * S && q[1] < N) << i;
    EXPECT_GE((q[0] - 3 * S) * (q[0] - 3 * S) + (q[1] - S) * (q[1] - S), R * R) << i;
  }
  EXPECT_NEAR(total_mass(p), kRho * kS * kS * kS * static_cast<double>(expected), 1e-15);
}

// Holes work on the hexagonal lattice too.
TEST(Box, HoleInHexagonalLattice) {
  Particles p = run_deck(deck(2, box("b", "0 0", "20 mm 10 mm", "    packing = hexagonal\n    remove = 'x < xn && y > yn'\n"),
                              "xn = 5 mm\nyn = 5 mm\n"));
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto q = pos(p, i);
    EXPECT_FALSE(q[0] < 5e-3 && q[1] > 5e-3);
  }
  EXPECT_NEAR(total_mass(p), kRho * (200e-6 - 25e-6), kRho * (5e-3 + 5e-3) * kS);
}

TEST(BoxErrors, RegionRemovingEverythingNamesBlockAndParameter) {
  std::string e = input_error(deck(2, box("plate", "0 0", "4 mm 2 mm", "    remove = 'x < big'\n"), "big = 1 m\n"));
  EXPECT_NE(e.find("geometry.deck:"), std::string::npos) << e;
  EXPECT_NE(e.find("[Geometry/plate] 'remove' removes every one of the 8 particles"), std::string::npos) << e;
}

TEST(BoxErrors, RemoveMustBeDimensionlessAndTimeFree) {
  std::string e = input_error(deck(2, box("plate", "0 0", "4 mm 2 mm", "    remove = 'x - 1 mm'\n")));
  EXPECT_NE(e.find("[Geometry/plate] 'remove'"), std::string::npos) << e;
  e = input_error(deck(2, box("plate", "0 0", "4 mm 2 mm", "    remove = 'x < t * u'\n"), "u = 1 m/s\n"));
  EXPECT_NE(e.find("[Geometry/plate] 'remove' is evaluated once"), std::string::npos) << e;
}

TEST(BoxErrors, UnknownPackingAndTooSmallSize) {
  std::string e = input_error(deck(2, box("plate", "0 0", "4 mm 2 mm", "    packing = hexagon\n")));
  EXPECT_NE(e.find("[Geometry/plate] 'packing' cannot be 'hexagon'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'hexagonal'"), std::string::npos) << e;
  e = input_error(deck(2, box("plate", "0 0", "4 mm 0.4 mm")));
  EXPECT_NE(e.find("[Geometry/plate] 'size' component 2 gives 0 lattice cells"), std::string::npos) << e;
}

// Region groups: the grips of a tensile specimen.
const std::string kGripVars = "L = 20 mm\ng = 4 mm\n";
const std::string kGrips =
    "  [grips]\n    type = region_group\n    groups = specimen\n    region = 'x < g || x > L - g'\n  []\n";

TEST(RegionGroup, MovesTheParticlesInsideIntoANewGroup) {
  Particles p = run_deck(deck(2, box("specimen", "0 0", "20 mm 4 mm") + box("other", "0 10 mm", "20 mm 2 mm") + kGrips,
                              kGripVars));
  ASSERT_EQ(p.size(), 80u + 40u);
  int spec = p.find_group("specimen"), other = p.find_group("other"), grips = p.find_group("grips");
  ASSERT_GE(grips, 0);
  std::map<int, int> count;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto q = pos(p, i);
    ++count[p.group[i]];
    bool in_region = q[0] < 4e-3 || q[0] > 16e-3;
    if (q[1] > 5e-3)
      EXPECT_EQ(p.group[i], other) << "only the listed groups move";
    else
      EXPECT_EQ(p.group[i], in_region ? grips : spec) << i;
  }
  EXPECT_EQ(count[grips], 2 * 4 * 4);
  EXPECT_EQ(count[spec], 80 - 32);
  EXPECT_EQ(count[other], 40);
}

TEST(RegionGroup, EmptyGroupsMeansEveryParticle) {
  Particles p = run_deck(deck(2, box("a", "0 0", "4 mm 2 mm") + box("b", "0 5 mm", "4 mm 2 mm") +
                                     "  [top]\n    type = region_group\n    region = 'y > y0'\n  []\n",
                              "y0 = 1 mm\n"));
  int top = p.find_group("top");
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += p.group[i] == top;
  EXPECT_EQ(n, 4 + 8);
}

TEST(RegionGroupErrors, BeforeItsBodyInTheDeck) {
  std::string e = input_error(deck(2, kGrips + box("specimen", "0 0", "20 mm 4 mm"), kGripVars));
  EXPECT_NE(e.find("[Geometry/grips] there are no particles yet"), std::string::npos) << e;
  EXPECT_NE(e.find("put [Geometry/grips] after the blocks that create its particles"), std::string::npos) << e;
  e = input_error(deck(2, box("other", "0 0", "20 mm 4 mm") + kGrips + box("specimen", "0 0", "20 mm 4 mm"), kGripVars));
  EXPECT_NE(e.find("[Geometry/grips] 'groups': there is no particle group 'specimen'"), std::string::npos) << e;
  EXPECT_NE(e.find("deck order"), std::string::npos) << e;
}

TEST(RegionGroupErrors, EmptyRegion) {
  std::string e = input_error(deck(2, box("specimen", "0 0", "20 mm 4 mm") +
                                          "  [grips]\n    type = region_group\n    groups = specimen\n    region = 'x < 0'\n  []\n"));
  EXPECT_NE(e.find("[Geometry/grips] 'region' contains no particle of groups specimen"), std::string::npos) << e;
}

TEST(RegionGroupErrors, ExistingGroupName) {
  std::string e = input_error(deck(2, box("specimen", "0 0", "20 mm 4 mm") + "  [maker]\n    type = test_grip_maker\n  []\n" +
                                          kGrips, kGripVars));
  EXPECT_NE(e.find("[Geometry/grips] the particle group 'grips' exists already"), std::string::npos) << e;
}
