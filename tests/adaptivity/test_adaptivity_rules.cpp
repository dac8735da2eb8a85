// The rules refinement and coarsening must keep so that they never corrupt the state, each
// checked on a small deck built and set up as `adaptsph run` does it (tests/adaptivity/session.hpp):
// selections follow particle identity, damage never heals and never collapses the stress of a
// merge, the family strategy merges nearest particles, eq. 33 is the same in every frame, the
// velocity spread's energy is kept, children of merged particles wait and merge as a family,
// merged particles keep their neighbour count, nothing merges or interpolates across groups, and
// families that can no longer be restored are forgotten.
#include "session.hpp"

#include <adaptsph/coarsening.hpp>
#include <adaptsph/refinement.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

using namespace adaptsph;
using adaptsph::testing::Hook;
using adaptsph::testing::Session;

namespace {

constexpr double kDx = 1e-3;  // lattice spacing of every deck here

// A 2D deck: boxes of steel (von Mises, Johnson-Cook damage) on a 1 mm lattice, h = 1.5 dx,
// Wendland C4; `blocks` adds conditions, [Refinement], [Coarsening], outputs.
std::string deck(const std::string& geometry, const std::string& blocks, const std::string& materials = "") {
  const std::string steel = materials.empty() ? R"(
  [steel]
    density = 7800 kg/m^3
    youngs_modulus = 200 GPa
    poisson_ratio = 0.3
    [EOS]
      type = mie_gruneisen
    []
    [Strength]
      type = von_mises
      yield_stress = 500 MPa
    []
    [Damage]
      type = johnson_cook
      D1 = 1
    []
  []
)" : materials;
  return "[Problem]\n  dimension = 2\n  end_time = 1 us\n[]\n[Kernel]\n  type = wendland_c4\n[]\n[Geometry]\n" +
         geometry + "[]\n[Materials]\n" + steel + "[]\n" + blocks + "[Integrator]\n  type = leapfrog\n[]\n";
}

std::string box(const std::string& name, const std::string& origin, const std::string& size,
                const std::string& density = "7800 kg/m^3") {
  return "  [" + name + "]\n    type = box\n    origin = '" + origin + "'\n    size = '" + size +
         "'\n    spacing = 1 mm\n    density = " + density + "\n    smoothing_length_factor = 1.5\n  []\n";
}

// [Coarsening] marking every particle, with a strategy and extra settings.
std::string coarsening(const std::string& strategy, const std::string& settings = "") {
  return "[Coarsening]\n" + settings + "  [Criteria]\n    [all]\n      type = region\n      region = 1\n    []\n  []\n"
         "  [Strategy]\n    type = " + strategy + "\n  []\n[]\n";
}

SplitPattern cubical() {
  SplitPattern s;
  for (int k = 0; k < 4; ++k) {
    s.offsets.push_back({((k & 1) ? 0.5 : -0.5) / 3.0, ((k & 2) ? 0.5 : -0.5) / 3.0, 0.0});
    s.lambda.push_back(0.25);
  }
  s.alpha = 0.85;
  return s;
}

std::size_t index_of(const Particles& p, std::int64_t id) {
  auto it = std::find(p.id.begin(), p.id.end(), id);
  if (it == p.id.end()) throw std::logic_error("no particle with id " + std::to_string(id));
  return static_cast<std::size_t>(it - p.id.begin());
}

std::size_t nearest(const Particles& p, double x, double y) {
  std::size_t best = 0;
  double d_best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = std::hypot(p.point(i)[0] - x, p.point(i)[1] - y);
    if (d < d_best) d_best = d, best = i;
  }
  return best;
}

double distance(const Particles& p, std::size_t i, std::size_t j) {
  return std::hypot(p.point(i)[0] - p.point(j)[0], p.point(i)[1] - p.point(j)[1]);
}

const CoarseningStrategy& strategy(Session& s) {
  return dynamic_cast<const CoarseningStrategy&>(s.module("coarsening_strategy"));
}

// Neighbours of i inside its support (|x_i - x_j| < support h_i), by brute force.
int coordination(const Simulation& sim, std::size_t i) {
  const Particles& p = sim.particles;
  const double reach = sim.kernel()->support() * p.field("h").data[i];
  int n = 0;
  for (std::size_t j = 0; j < p.size(); ++j)
    if (j != i && distance(p, i, j) < reach * (1 - 1e-9)) ++n;  // lattice pairs exactly at the support: out
  return n;
}

}  // namespace

// Defect: a step that made as many children as it merged away (+3 -3) left every selection with
// the old indices, so the grips held the wrong particles.
TEST(AdaptivityRules, SelectionsFollowParticlesWhenAsManyAreMadeAsMerged) {
  Session s(deck(box("strip", "0 0", "12 mm, 4 mm"),
                 "[Conditions]\n  [hold]\n    type = fixed\n    region = 'x < 0.002'\n  []\n"
                 "  [pull]\n    type = prescribed_velocity\n    region = 'x > 0.010'\n    velocity = '1 m/s, 0'\n  []\n[]\n"
                 "[Outputs]\n  [hook]\n    type = test_hook\n    stage = refinement\n  []\n[]\n"));
  s.plan().settings.max_steps = 6;
  std::set<std::int64_t> held, pulled;
  std::size_t made = 0, merged = 0;
  Hook::hook = [&](Stage, Simulation& sim) {
    Particles& p = sim.particles;
    if (sim.step != 2) return;
    // Split one body particle (+3) and merge a 2x2 block of others (-3), both left of the pull grip.
    const std::size_t parent = nearest(p, 4.5e-3, 0.5e-3);
    made = split_particles(p, {parent}, cubical(), *sim.kernel(), sim.neighbours, {ChildVelocity::copy, sim.step, ChildStress::linear});
    std::vector<std::size_t> block = {nearest(p, 6.5e-3, 0.5e-3), nearest(p, 7.5e-3, 0.5e-3), nearest(p, 6.5e-3, 1.5e-3),
                                      nearest(p, 7.5e-3, 1.5e-3)};
    MergeOptions o;
    o.angular_momentum_tolerance = 1e9;
    merged = merge_particles(p, {block}, *sim.kernel(), o).merged;
  };
  std::size_t checked = 0;
  s.run([&](Stage stage, const Simulation& sim) {
    const Particles& p = sim.particles;
    const double* v = p.field("velocity").data.data();
    if (sim.step == 0 && stage == Stage::integration)
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.point(i)[0] < 2e-3) held.insert(p.id[i]);
        if (p.point(i)[0] > 10e-3) pulled.insert(p.id[i]);
      }
    if (stage != Stage::integration) return;
    // Every held particle at rest, every pulled one at 1 m/s (and no other particle so: the rest of
    // the body near the grip is being stretched, so it is not).
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool pulling = v[2 * i] == 1.0 && v[2 * i + 1] == 0.0;
      if (held.count(p.id[i])) {
        EXPECT_TRUE(v[2 * i] == 0.0 && v[2 * i + 1] == 0.0) << "step " << sim.step << ", held particle id " << p.id[i];
      }
      EXPECT_EQ(pulling, pulled.count(p.id[i]) > 0) << "step " << sim.step << ", particle id " << p.id[i];
    }
    ++checked;
  });
  EXPECT_EQ(made, 4u);
  EXPECT_EQ(merged, 4u);
  EXPECT_EQ(checked, 6u);
  EXPECT_FALSE(held.empty());
  EXPECT_FALSE(pulled.empty());
}

// Defect: intact_stress was written only where D > 0, so a merge averaged it with zeros and the
// restore put a quarter of the stress back.
TEST(AdaptivityRules, MergingDamagedWithIntactParticlesKeepsTheUndamagedStress) {
  Session s(deck(box("block", "0 0", "2 mm, 2 mm"), ""));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  ASSERT_EQ(p.size(), 4u);
  double* S = p.field("stress").data.data();
  double* D = p.field("damage").data.data();
  for (std::size_t i = 0; i < 4; ++i) {
    S[4 * i + 0] = 100e6;
    S[4 * i + 3] = -100e6;
    D[i] = i == 3 ? 0.01 : 0.0;
  }
  Module& damage = s.module("damage");
  damage.run(Stage::damage, sim);  // eq. 16: the carried stress is (1 - D) times the undamaged one
  MergeReport r = merge_particles(p, {{0, 1, 2, 3}}, *sim.kernel(), {});
  ASSERT_EQ(r.merges, 1u);
  damage.run(Stage::equation_of_state, sim);  // the undamaged deviator back for the strength model
  S = p.field("stress").data.data();
  std::printf("[measured] undamaged stress of the merged particle: %.6g MPa (constituents: 100 MPa)\n", S[0] / 1e6);
  EXPECT_NEAR(S[0], 100e6, 1e-9 * 100e6);
  EXPECT_DOUBLE_EQ(p.field("damage").data[0], 0.01) << "the merged particle is as damaged as its most damaged part";
}

// Defect: a failed particle (von Mises 0) was always marked by von_mises_below and a merge averaged
// its damage away.
TEST(AdaptivityRules, FailedMaterialIsNeverMergedAndMergedDamageNeverDecreases) {
  for (const char* max_damage : {"0", "0.5"}) {
    Session s(deck(box("block", "0 0", "4 mm, 4 mm"),
                   "[Coarsening]\n  min_steps_since_refinement = 0\n  max_damage = " + std::string(max_damage) +
                       "\n  [Criteria]\n    [calm]\n      type = von_mises_below\n      threshold = 1 MPa\n    []\n  []\n"
                       "  [Strategy]\n    type = neighbour\n  []\n[]\n"));
    Simulation& sim = s.setup();
    Particles& p = sim.particles;
    double* D = p.field("damage").data.data();
    const std::size_t failed = nearest(p, 1.5e-3, 1.5e-3), cracked = nearest(p, 2.5e-3, 1.5e-3);
    D[failed] = 1.0;
    D[cracked] = 0.3;
    const std::int64_t failed_id = p.id[failed], cracked_id = p.id[cracked];
    const std::size_t n0 = p.size();
    s.stage(Stage::coarsening);
    ASSERT_LT(p.size(), n0) << "the intact particles merge";
    const std::size_t f = index_of(p, failed_id);
    EXPECT_EQ(p.field("damage").data[f], 1.0) << "the failed particle is left as it is";
    const bool cracked_left = std::count(p.id.begin(), p.id.end(), cracked_id) > 0;
    if (std::string(max_damage) == "0") {
      EXPECT_TRUE(cracked_left) << "with max_damage = 0 no damaged particle merges";
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] != failed_id && p.id[i] != cracked_id) {
          EXPECT_EQ(p.field("damage").data[i], 0.0);
        }
    } else {
      ASSERT_FALSE(cracked_left) << "D = 0.3 is below max_damage = 0.5";
      double worst = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] != failed_id) worst = std::max(worst, p.field("damage").data[i]);
      EXPECT_EQ(worst, 0.3) << "the merge that took the cracked particle is as damaged as it was";
    }
  }
}

// Defect: the family strategy's fall-back added 1e300 to r^2 for foreign particles, wiping out the
// distance, so a lattice of originals was merged in rows of four instead of 2x2 blocks.
TEST(AdaptivityRules, FamilyFallbackMergesNearestParticles) {
  for (const char* type : {"family", "neighbour"}) {
    Session s(deck(box("block", "0 0", "8 mm, 8 mm"), coarsening(type)));
    Simulation& sim = s.setup();
    const std::vector<char> eligible(sim.particles.size(), 1);
    const auto sets = strategy(s).group(sim, eligible);
    ASSERT_EQ(sets.size(), 16u) << type;
    double widest = 0;
    for (const auto& set : sets) {
      EXPECT_EQ(set.size(), 4u);
      for (std::size_t a : set)
        for (std::size_t b : set) widest = std::max(widest, distance(sim.particles, a, b));
    }
    std::printf("[measured] %s: widest merge set %.3f spacings (a 2x2 block: 1.414)\n", type, widest / kDx);
    EXPECT_LT(widest, std::sqrt(2.0) * kDx * (1 + 1e-9)) << type << ": every set is a 2x2 block";
  }
}

// Defect: eq. 33 divided by m h max|v_i|, so the same merge was refused in a body at rest and
// accepted once it drifted at 100 m/s.
TEST(AdaptivityRules, AngularMomentumCheckIsTheSameInEveryFrame) {
  for (double spin : {1.0, 100.0}) {  // rad/s: under and over the default 1e-3 m/s at one h
    std::vector<MergeReport> reports;
    for (double drift : {0.0, 100.0, -3000.0}) {
      Session s(deck(box("block", "0 0", "2 mm, 2 mm"), ""));
      Simulation& sim = s.setup();
      Particles& p = sim.particles;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double rx = p.point(i)[0] - 1e-3, ry = p.point(i)[1] - 1e-3;
        p.field("velocity").at(i)[0] = drift - spin * ry;
        p.field("velocity").at(i)[1] = spin * rx;
      }
      reports.push_back(merge_particles(p, {{0, 1, 2, 3}}, *sim.kernel(), {}));
    }
    std::printf("[measured] spin %g rad/s: %s, |dL|/(m h) = %.3e m/s of the accepted merge\n", spin,
                reports[0].merges ? "accepted" : "refused", reports[0].max_angular_momentum_error);
    for (const MergeReport& r : reports) {
      EXPECT_EQ(r.merges, spin < 10 ? 1u : 0u) << "spin " << spin;
      EXPECT_EQ(r.refused_angular_momentum, reports[0].refused_angular_momentum);
      EXPECT_NEAR(r.max_angular_momentum_error, reports[0].max_angular_momentum_error, 1e-9 * spin * kDx);
    }
  }
}

// Defect: the kinetic energy of the velocity spread inside a merge set was reported but lost.
TEST(AdaptivityRules, MergeKeepsTheTotalEnergy) {
  Session s(deck(box("block", "0 0", "2 mm, 2 mm"), ""));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  auto energy = [&] {
    long double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = p.field("mass").data[i], *v = p.field("velocity").at(i);
      e += m * (p.field("internal_energy").data[i] + 0.5 * (v[0] * v[0] + v[1] * v[1]));
    }
    return e;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.field("velocity").at(i)[0] = 3.0 * static_cast<double>(i);
    p.field("velocity").at(i)[1] = -2.0 + static_cast<double>(i * i);
    p.field("internal_energy").data[i] = 1e3 * static_cast<double>(i + 1);
  }
  const long double before = energy();
  MergeOptions o;
  o.angular_momentum_tolerance = 1e9;
  MergeReport r = merge_particles(p, {{0, 1, 2, 3}}, *sim.kernel(), o);
  ASSERT_EQ(r.merges, 1u);
  const double change = static_cast<double>((energy() - before) / before);
  std::printf("[measured] total energy across the merge: %.2e relative (spread %.3e J)\n", change,
              r.velocity_spread_energy);
  EXPECT_GT(r.velocity_spread_energy, 1e-3 * static_cast<double>(before));
  EXPECT_LT(std::abs(change), 1e-15);
}

// Defect: children of a merged particle are level 0, and level > 0 was what made a particle a child:
// they could be merged in the step they were made, and the family strategy never saw their family.
TEST(AdaptivityRules, ChildrenOfMergedParticlesWaitAndMergeAsAFamily) {
  Session s(deck(box("block", "0 0", "6 mm, 6 mm"), coarsening("family")));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  // Merge a 2x2 block of originals (level -1), then split that particle again (children level 0).
  std::vector<std::size_t> block = {nearest(p, 2.5e-3, 2.5e-3), nearest(p, 3.5e-3, 2.5e-3), nearest(p, 2.5e-3, 3.5e-3),
                                    nearest(p, 3.5e-3, 3.5e-3)};
  ASSERT_EQ(merge_particles(p, {block}, *sim.kernel(), {}).merges, 1u);
  const std::size_t merged = p.size() - 1;
  const std::int64_t merged_id = p.id[merged];
  ASSERT_EQ(p.level[merged], -1);
  sim.neighbours.update(p);
  sim.step = 10;
  split_particles(p, {merged}, cubical(), *sim.kernel(), sim.neighbours, {ChildVelocity::copy, sim.step, ChildStress::linear});
  std::vector<std::size_t> children;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.origin[i] == merged_id) children.push_back(i);
  ASSERT_EQ(children.size(), 4u);
  EXPECT_EQ(p.level[children[0]], 0);
  // The driver, in the step of the split: nothing of the new family may merge.
  s.stage(Stage::coarsening);
  std::size_t left = 0;
  for (std::size_t i = 0; i < p.size(); ++i) left += p.origin[i] == merged_id;
  EXPECT_EQ(left, 4u) << "children merged in the step they were made";
  // Later, with three of the four marked: the family waits for the fourth.
  sim.neighbours.update(p);
  std::vector<char> eligible(p.size(), 0);
  int marked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.origin[i] == merged_id && marked < 3) eligible[i] = 1, ++marked;
  EXPECT_TRUE(strategy(s).group(sim, eligible).empty()) << "a waiting family is not broken up";
  // All four marked: the family merges and gives back the level -1 particle.
  for (std::size_t i = 0; i < p.size(); ++i) eligible[i] = p.origin[i] == merged_id;
  const auto sets = strategy(s).group(sim, eligible);
  ASSERT_EQ(sets.size(), 1u);
  MergeReport r = merge_particles(p, sets, *sim.kernel(), {});
  EXPECT_EQ(r.families_restored, 1u);
  EXPECT_EQ(p.id.back(), merged_id);
  EXPECT_EQ(p.level.back(), -1);
}

// Defect: eq. 32 on a 2x2 merge of originals gives h / new spacing = 0.96 (Wendland C4,
// h = 1.5 dx): about 8 neighbours in the interior, 3 in a corner; numerical fracture.
TEST(AdaptivityRules, MergedParticlesKeepTheirNeighbourCount) {
  Session s(deck(box("block", "0 0", "16 mm, 16 mm"), coarsening("neighbour")));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  int original_min = 1 << 30, original_interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) original_min = std::min(original_min, coordination(sim, i));
  original_interior = coordination(sim, nearest(p, 8.5e-3, 8.5e-3));
  const std::vector<char> eligible(p.size(), 1);
  MergeReport r = merge_particles(p, strategy(s).group(sim, eligible), *sim.kernel(), {});
  ASSERT_EQ(r.merges, 64u);
  int merged_min = 1 << 30;
  for (std::size_t i = 0; i < p.size(); ++i) merged_min = std::min(merged_min, coordination(sim, i));
  const int merged_interior = coordination(sim, nearest(p, 9e-3, 9e-3));
  std::printf("[measured] neighbours inside the support: originals %d (corner) .. %d (interior); merged %d .. %d; "
              "h raised in %zu of %zu merges\n",
              original_min, original_interior, merged_min, merged_interior, r.smoothing_length_raised, r.merges);
  // A uniform merged lattice at twice the spacing with the originals' h / spacing: the same counts.
  EXPECT_EQ(merged_min, original_min);
  EXPECT_EQ(merged_interior, original_interior);
}

// Defect: merge sets ignored groups (so materials), and a child's density was interpolated across
// a material interface.
TEST(AdaptivityRules, NothingMergesOrInterpolatesAcrossGroups) {
  const std::string materials = R"(
  [steel]
    density = 7800 kg/m^3
    youngs_modulus = 200 GPa
    poisson_ratio = 0.3
    groups = left
    [EOS]
      type = mie_gruneisen
    []
  []
  [aluminium]
    density = 2700 kg/m^3
    youngs_modulus = 70 GPa
    poisson_ratio = 0.33
    groups = right
    [EOS]
      type = mie_gruneisen
    []
  []
)";
  // Interface at x = 5 mm: a 2x2 block or a nearest-neighbour set starting at x = 4.5 mm crosses it.
  const std::string geometry = box("left", "0 0", "5 mm, 6 mm") + box("right", "5 mm, 0", "5 mm, 6 mm", "2700 kg/m^3");
  for (const char* type : {"neighbour", "family", "area"}) {
    Session s(deck(geometry, coarsening(type), materials));
    Simulation& sim = s.setup();
    const Particles& p = sim.particles;
    const std::vector<char> eligible(p.size(), 1);
    const auto sets = strategy(s).group(sim, eligible);
    ASSERT_FALSE(sets.empty());
    std::size_t crossing = 0;
    for (const auto& set : sets)
      for (std::size_t i : set) crossing += p.group[i] != p.group[set.front()];
    EXPECT_EQ(crossing, 0u) << type;
  }
  Session s(deck(geometry, "", materials));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  const std::size_t steel = nearest(p, 4.5e-3, 2.5e-3), aluminium = nearest(p, 5.5e-3, 2.5e-3);
  split_particles(p, {steel, aluminium}, cubical(), *sim.kernel(), sim.neighbours, {ChildVelocity::copy, 1, ChildStress::linear});
  double worst = 0;
  for (std::size_t i = p.size() - 8; i < p.size(); ++i) {
    const double rho0 = p.group[i] == p.find_group("left") ? 7800 : 2700;
    worst = std::max(worst, std::abs(p.field("density").data[i] / rho0 - 1));
  }
  std::printf("[measured] children at the interface: density off their material's by %.1e (relative)\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// Defect: Particles::retired kept every split parent for ever, also those whose children had been
// merged elsewhere and could never give them back.
TEST(AdaptivityRules, FamiliesThatCanNoLongerBeRestoredAreForgotten) {
  Session s(deck(box("block", "0 0", "4 mm, 4 mm"), ""));
  Simulation& sim = s.setup();
  Particles& p = sim.particles;
  split_particles(p, {nearest(p, 1.5e-3, 1.5e-3)}, cubical(), *sim.kernel(), sim.neighbours, {ChildVelocity::copy, 1, ChildStress::linear});
  ASSERT_EQ(p.retired.size(), 1u);
  const std::size_t n = p.size();
  // Two children with an original: their family cannot be completed again.
  MergeOptions o;
  o.angular_momentum_tolerance = 1e9;
  ASSERT_EQ(merge_particles(p, {{n - 4, n - 3, nearest(p, 0.5e-3, 0.5e-3)}}, *sim.kernel(), o).merges, 1u);
  EXPECT_TRUE(p.retired.empty());
}

// Defect: area boxes of box_size = 1 link particles up to 2 sqrt(d) max(h) apart, beyond the
// neighbour list (support 2 h for Wendland C4).
TEST(AdaptivityRules, AreaBoxesBeyondTheNeighbourListAreRefused) {
  const std::string geometry = box("block", "0 0", "4 mm, 4 mm");
  auto area = [&](const std::string& size) {
    return "[Coarsening]\n  [Criteria]\n    [all]\n      type = region\n      region = 1\n    []\n  []\n"
           "  [Strategy]\n    type = area\n    box_size = " + size + "\n  []\n[]\n";
  };
  {
    Session s(deck(geometry, area("0.7")));
    EXPECT_NO_THROW(s.setup()) << "0.7 <= 2 / (2 sqrt 2)";
  }
  Session s(deck(geometry, area("1")));
  try {
    s.setup();
    ADD_FAILURE() << "box_size = 1 was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("box_size"), std::string::npos) << what;
    EXPECT_NE(what.find("session.deck"), std::string::npos) << "names where: " << what;
  }
}
