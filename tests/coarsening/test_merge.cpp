// merge_particles and the coarsening strategies (framework/src/adaptivity/coarsening.cpp,
// modules/adaptivity/coarsening_strategies.cpp), against what the paper's eqs. 30-33 make exact: mass and
// linear momentum to round-off, the angular-momentum error of accepted merges under the
// tolerance, eq. 32's h against its closed form, and whole families of fresh children giving back
// their parent exactly (position, mass, h, id). Strategies: sets are disjoint, of eligible
// particles only, and of the size asked for.
#include "../support/registry.hpp"

#include <adaptsph/coarsening.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/refinement.hpp>
#include <adaptsph/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

using namespace adaptsph;

namespace {

Registry& registry() { return adaptsph::testing::loaded_registry({{"kernel", "wendland_c4"}, {"coarsening_strategy", "family"}}); }

const KernelModule& kernel_module(int dimension) {
  static const Params none;
  static ModulePtr k2 = registry().create(*registry().find("kernel", "wendland_c4"), ModuleArgs{none, "Kernel", "Kernel", 2});
  static ModulePtr k3 = registry().create(*registry().find("kernel", "wendland_c4"), ModuleArgs{none, "Kernel", "Kernel", 3});
  return dynamic_cast<const KernelModule&>(dimension == 2 ? *k2 : *k3);
}

ModulePtr strategy(const std::string& name, int dimension, Params params = {}) {
  ModulePtr m = registry().create(*registry().find("coarsening_strategy", name),
                                  ModuleArgs{params, "Coarsening/Strategy", "Strategy", dimension});
  ModuleDeclaration d;
  m->declare(d);  // as Plan::build does: the module gets its field handles here
  return m;
}

SplitPattern cubical(int dim) {
  SplitPattern s;
  const int n = dim == 2 ? 4 : 8;
  for (int k = 0; k < n; ++k) {
    Offset o{0.0, 0.0, 0.0};
    for (int d = 0; d < dim; ++d) o[d] = ((k >> d) & 1 ? 0.5 : -0.5) / 3.0;
    s.offsets.push_back(o);
    s.lambda.push_back(1.0 / n);
  }
  s.alpha = 0.85;
  return s;
}

// A lattice (spacing 1 mm, h = 1.5 mm) moving with v = V + omega x (x - c), with a specific
// internal energy that varies over the body.
std::unique_ptr<Simulation> body(int dim, int n) {
  ProblemSettings settings;
  settings.dimension = dim;
  auto made = std::make_unique<Simulation>(settings, DeckVariables{});
  Simulation& sim = *made;
  Particles& p = sim.particles;
  p = Particles(dim);
  p.add_field({"density", FieldKind::scalar, ""});
  p.add_field({"internal_energy", FieldKind::scalar, ""});
  p.add_field({"refined_at_step", FieldKind::scalar, ""});
  const int nz = dim == 2 ? 1 : n;
  p.append(static_cast<std::size_t>(n) * n * nz);
  const double dx = 1e-3, c = 0.5 * n * dx;
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int e = 0; e < nz; ++e, ++i) {
        double x[3] = {(a + 0.5) * dx, (b + 0.5) * dx, dim == 3 ? (e + 0.5) * dx : 0.0};
        double r[3] = {x[0] - c, x[1] - c, dim == 3 ? x[2] - c : 0.0};
        double w[3] = {dim == 3 ? 30.0 : 0.0, dim == 3 ? -20.0 : 0.0, 50.0};
        double v[3] = {2.0 + w[1] * r[2] - w[2] * r[1], -1.0 + w[2] * r[0] - w[0] * r[2], 0.5 + w[0] * r[1] - w[1] * r[0]};
        for (int d = 0; d < dim; ++d) {
          p.field("position").at(i)[d] = x[d];
          p.field("velocity").at(i)[d] = v[d];
        }
        p.field("mass").data[i] = 7800.0 * std::pow(dx, dim);
        p.field("h").data[i] = 1.5 * dx;
        p.field("density").data[i] = 7800.0 * (1.0 + 1e-3 * std::sin(static_cast<double>(i)));
        p.field("internal_energy").data[i] = 100.0 + static_cast<double>(i % 7);
      }
  sim.set_kernel(std::make_shared<Kernel>(kernel_module(dim), dim));
  sim.neighbours = NeighbourList({2.0, 0.1});
  sim.neighbours.build(p);
  return made;
}

struct Totals {
  long double mass = 0, energy = 0, volume = 0;  ///< energy: kinetic plus internal
  long double momentum[3] = {0, 0, 0}, angular[3] = {0, 0, 0};
};
Totals totals(const Particles& p) {
  Totals t;
  const int dim = p.dimension();
  for (std::size_t i = 0; i < p.size(); ++i) {
    long double m = p.field("mass").data[i], x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      x[d] = p.field("position").at(i)[d];
      v[d] = p.field("velocity").at(i)[d];
    }
    t.mass += m;
    t.energy += m * p.field("internal_energy").data[i] + 0.5L * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    t.volume += m / p.field("density").data[i];
    for (int d = 0; d < 3; ++d) t.momentum[d] += m * v[d];
    t.angular[0] += m * (x[1] * v[2] - x[2] * v[1]);
    t.angular[1] += m * (x[2] * v[0] - x[0] * v[2]);
    t.angular[2] += m * (x[0] * v[1] - x[1] * v[0]);
  }
  return t;
}
double rel(long double a, long double b) { return static_cast<double>(std::abs(a - b) / std::abs(b)); }
double rel3(const long double* a, const long double* b) {
  long double d = 0, n = 0;
  for (int k = 0; k < 3; ++k) {
    d += (a[k] - b[k]) * (a[k] - b[k]);
    n += b[k] * b[k];
  }
  return static_cast<double>(std::sqrt(d / n));
}

void check_family_restore(int dim) {
  auto made = body(dim, dim == 2 ? 16 : 8);
  Simulation& sim = *made;
  Particles& p = sim.particles;
  struct Before {
    std::array<double, 3> x;
    double m, h;
    std::int64_t origin;
    std::int32_t level;
  };
  std::map<std::int64_t, Before> parents;
  std::vector<std::size_t> split;
  for (std::size_t i = 0; i < p.size(); i += 3) {
    split.push_back(i);
    parents[p.id[i]] = {p.point(i), p.field("mass").data[i], p.field("h").data[i], p.origin[i], p.level[i]};
  }
  const std::set<std::int64_t> ids_before(p.id.begin(), p.id.end());
  split_particles(p, split, cubical(dim), *sim.kernel(), sim.neighbours, {ChildVelocity::copy, 1, ChildStress::linear});
  sim.neighbours.update(p);
  std::vector<char> eligible(p.size(), 1);
  auto sets = dynamic_cast<const CoarseningStrategy&>(*strategy("family", dim)).group(sim, eligible);
  // Only the families: neighbour fall-back would also pair the untouched originals.
  std::erase_if(sets, [&](const std::vector<std::size_t>& s) { return p.level[s.front()] == 0; });
  ASSERT_EQ(sets.size(), split.size());
  MergeReport r = merge_particles(p, sets, *sim.kernel(), {});
  EXPECT_EQ(r.families_restored, split.size());
  EXPECT_EQ(r.refused_angular_momentum + r.refused_smoothing_length, 0u);
  const std::set<std::int64_t> ids_after(p.id.begin(), p.id.end());
  EXPECT_EQ(ids_after.size(), p.size()) << "no id duplicated";
  EXPECT_EQ(ids_after, ids_before) << "every parent's id is back, no child's is left";
  EXPECT_TRUE(p.retired.empty());
  double worst_x = 0, worst_m = 0, worst_h = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto it = parents.find(p.id[i]);
    if (it == parents.end()) continue;
    for (int d = 0; d < dim; ++d) worst_x = std::max(worst_x, std::abs(p.point(i)[d] - it->second.x[d]) / it->second.h);
    worst_m = std::max(worst_m, std::abs(p.field("mass").data[i] - it->second.m) / it->second.m);
    worst_h = std::max(worst_h, std::abs(p.field("h").data[i] - it->second.h) / it->second.h);
    EXPECT_EQ(p.origin[i], it->second.origin);
    EXPECT_EQ(p.level[i], it->second.level);
  }
  std::printf("[measured] %dD family restore of %zu parents: position %.1e h, mass %.1e, h %.1e (relative)\n", dim,
              split.size(), worst_x, worst_m, worst_h);
  EXPECT_LT(worst_x, 1e-14);
  EXPECT_LT(worst_m, 1e-15);
  EXPECT_EQ(worst_h, 0.0);
}

void check_neighbour_merge(int dim) {
  auto made = body(dim, dim == 2 ? 16 : 8);
  Simulation& sim = *made;
  Particles& p = sim.particles;
  const Totals before = totals(p);
  const std::size_t n0 = p.size();
  std::vector<char> eligible(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) eligible[i] = p.point(i)[0] > 4e-3;
  auto sets = dynamic_cast<const CoarseningStrategy&>(*strategy("neighbour", dim)).group(sim, eligible);
  const std::size_t N = dim == 2 ? 4 : 8;
  std::set<std::size_t> seen;
  for (const auto& s : sets) {
    EXPECT_GE(s.size(), 2u);
    EXPECT_LE(s.size(), N);
    for (std::size_t i : s) {
      EXPECT_TRUE(eligible[i]);
      EXPECT_TRUE(seen.insert(i).second) << "particle " << i << " in two sets";
    }
  }
  MergeOptions o;
  o.angular_momentum_tolerance = 0.05;  // m/s: the lattice spins at 50 rad/s
  MergeReport r = merge_particles(p, sets, *sim.kernel(), o);
  const Totals after = totals(p);
  std::printf("[measured] %dD neighbour merge: %zu sets, %zu accepted, %zu refused (angular momentum), max error %.2e; "
              "mass %.1e, momentum %.1e, total energy %.1e, volume %.1e, angular momentum %.1e (relative change)\n",
              dim, sets.size(), r.merges, r.refused_angular_momentum, r.max_angular_momentum_error, rel(after.mass, before.mass),
              rel3(after.momentum, before.momentum), rel(after.energy, before.energy), rel(after.volume, before.volume),
              rel3(after.angular, before.angular));
  EXPECT_GT(r.merges, 0u);
  EXPECT_EQ(p.size(), n0 - r.merged + r.merges);
  EXPECT_LT(rel(after.mass, before.mass), 1e-15);
  EXPECT_LT(rel3(after.momentum, before.momentum), 1e-15);
  EXPECT_LT(rel(after.energy, before.energy), 1e-15)
      << "the velocity spread's kinetic energy goes into the internal energy: the total is kept";
  EXPECT_LT(rel(after.volume, before.volume), 1e-15) << "the merged density keeps the constituents' volume";
  EXPECT_LE(r.max_angular_momentum_error, o.angular_momentum_tolerance);
  const std::set<std::int64_t> ids(p.id.begin(), p.id.end());
  EXPECT_EQ(ids.size(), p.size());
}

}  // namespace

TEST(Merge, FamilyOfFreshChildrenGivesBackTheParent2D) { check_family_restore(2); }
TEST(Merge, FamilyOfFreshChildrenGivesBackTheParent3D) { check_family_restore(3); }
TEST(Merge, NeighbourMergesConserveMassMomentumEnergyAndVolume2D) { check_neighbour_merge(2); }
TEST(Merge, NeighbourMergesConserveMassMomentumEnergyAndVolume3D) { check_neighbour_merge(3); }

TEST(Merge, SmoothingLengthSolvesEq32) {
  // m W(0, h) = S has the closed form h = (m sigma w(0) / S)^(1/d), against which Newton's
  // answer is checked to its tolerance.
  // A compact set (where the floor wins) and two particles two spacings apart (where eq. 32 does).
  for (int dim : {2, 3})
    for (int spread : {0, 1}) {
    auto made = body(dim, 6);
    Simulation& sim = *made;
    Particles& p = sim.particles;
    const std::size_t along = dim == 2 ? 1 : 6;  // index step of one spacing along y
    std::vector<std::size_t> set = spread ? std::vector<std::size_t>{0, 2 * along}
                                          : std::vector<std::size_t>{0, along, static_cast<std::size_t>(dim == 2 ? 6 : 36)};
    double m = 0, x[3] = {0, 0, 0};
    for (std::size_t i : set) {
      m += p.field("mass").data[i];
      for (int d = 0; d < dim; ++d) x[d] += p.field("mass").data[i] * p.field("position").at(i)[d];
    }
    for (double& c : x) c /= m;
    double S = 0;
    for (std::size_t i : set) {
      double r2 = 0;
      for (int d = 0; d < dim; ++d) r2 += std::pow(x[d] - p.field("position").at(i)[d], 2);
      S += p.field("mass").data[i] * sim.kernel()->value(std::sqrt(r2), p.field("h").data[i]);
    }
    const double closed = std::pow(m * sim.kernel()->value(0.0, 1.0) / S, 1.0 / dim);
    // The floor that keeps the constituents' ratio of h to spacing, volume^(1/d).
    double ratio = 0, volume = 0;
    for (std::size_t i : set) {
      const double vi = p.field("mass").data[i] / p.field("density").data[i];
      ratio += p.field("mass").data[i] * p.field("h").data[i] / std::pow(vi, 1.0 / dim);
      volume += vi;
    }
    const double floor = ratio / m * std::pow(volume, 1.0 / dim);
    MergeOptions o;
    o.angular_momentum_tolerance = 1.0;  // the body spins; only eq. 32 is under test here
    MergeReport r = merge_particles(p, {set}, *sim.kernel(), o);
    ASSERT_EQ(r.merges, 1u);
    const double h = p.field("h").data.back();
    std::printf("[measured] %dD eq. 32: h %.9e, closed form %.9e, neighbour-keeping floor %.9e\n", dim, h, closed,
                floor);
    EXPECT_NEAR(h / std::max(closed, floor), 1.0, 2e-6);
    EXPECT_EQ(r.smoothing_length_raised, closed < floor ? 1u : 0u);
  }
}

TEST(Merge, RefusesWhatEq32AndEq33Refuse) {
  auto made = body(2, 10);
  Simulation& sim = *made;
  Particles& p = sim.particles;
  // Two particles 9 mm apart: beyond each other's support from the centre, eq. 32 has no root.
  MergeReport far = merge_particles(p, {{0, 99}}, *sim.kernel(), {});
  EXPECT_EQ(far.refused_smoothing_length, 1u);
  EXPECT_EQ(far.merges, 0u);
  // Neighbours spinning about their centre lose all their angular momentum in a merge.
  p.field("velocity").at(0)[0] = 0.0;
  p.field("velocity").at(0)[1] = -5.0;
  p.field("velocity").at(10)[0] = 0.0;
  p.field("velocity").at(10)[1] = 5.0;
  MergeReport spin = merge_particles(p, {{0, 10}}, *sim.kernel(), {});
  EXPECT_EQ(spin.refused_angular_momentum, 1u);
  EXPECT_EQ(p.size(), 100u) << "a refused merge changes nothing";
}

TEST(Strategy, AreaDivisionsGiveDisjointSetsOfAboutN) {
  for (const char* division : {"static", "dynamic"})
    for (int dim : {2, 3}) {
      auto made = body(dim, dim == 2 ? 20 : 10);
  Simulation& sim = *made;
      Params params;
      params.set("box_size", 0.5, {});
      params.set("division", std::string(division), {});
      ModulePtr s = strategy("area", dim, params);
      std::vector<char> eligible(sim.particles.size(), 1);
      auto sets = dynamic_cast<const CoarseningStrategy&>(*s).group(sim, eligible);
      std::set<std::size_t> seen;
      double mean = 0;
      for (const auto& set : sets) {
        EXPECT_GE(set.size(), 2u);
        for (std::size_t i : set) EXPECT_TRUE(seen.insert(i).second);
        mean += static_cast<double>(set.size());
      }
      mean /= static_cast<double>(sets.size());
      const double N = dim == 2 ? 4 : 8;
      std::printf("[measured] area %s %dD: %zu sets, mean size %.2f (N = %.0f)\n", division, dim, sets.size(), mean, N);
      // One region (the whole lattice) cut into about n / N pieces.
      EXPECT_NEAR(mean, N, 0.25 * N);
    }
}
