// Whole runs with [Refinement], through the adaptsph executable: the spinning plate (2D) and block
// (3D) of decks/, half of which is split at the first step, a stretched block split under load
// and brought to rest, and the errors a deck with a wrong refinement set-up gets before anything
// runs.
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

using namespace adaptsph::testing;

namespace {

const std::string kDecks = std::string(ADAPTSPH_SOURCE_DIR) + "/tests/refinement/decks/";

double max_relative_drift(const std::vector<double>& v) {
  double worst = 0.0;
  for (double x : v) worst = std::max(worst, std::abs(x - v.front()) / std::abs(v.front()));
  return worst;
}

void check_spinning_run(const std::string& deck, int dim, std::size_t particles, std::size_t refined) {
  DeckRun r = run_deck(kDecks + deck, deck);
  ASSERT_EQ(r.status, 0) << r.log;
  Table t = read_csv(r.out / "history.csv");
  ASSERT_GT(t.rows.size(), 10u);
  auto n = t.column("particles");
  auto children = t.column("refinement/children");
  const std::size_t per_parent = dim == 2 ? 4 : 8;
  EXPECT_EQ(n.front(), particles);
  // Step 1 splits the right half; the children are at max_level and never split again.
  EXPECT_EQ(n[1], particles - refined + refined * per_parent);
  EXPECT_EQ(children[1], refined * per_parent);
  for (std::size_t k = 2; k < n.size(); ++k) {
    EXPECT_EQ(n[k], n[1]) << "row " << k;
    EXPECT_EQ(children[k], 0) << "row " << k;
  }
  // Across the first step, which is also the split: no internal force acts yet (a rigid motion has
  // no strain rate, the density is uniform), so every total changes only by the split, which
  // keeps mass, momentum, angular momentum and kinetic energy exactly (round-off, relative 1e-13).
  const char* exact[] = {"mass", "momentum_x", "momentum_y", "angular_momentum_z", "kinetic_energy"};
  const double momentum = std::hypot(t.column("momentum_x")[0], t.column("momentum_y")[0]);
  for (const char* name : exact) {
    auto c = t.column(name);
    const double scale = std::string(name).rfind("momentum_", 0) == 0 ? momentum : std::abs(c[0]);
    const double change = std::abs(c[1] - c[0]) / scale;
    std::printf("[measured] %s: relative change of %s across the split: %.2e\n", deck.c_str(), name, change);
    EXPECT_LT(change, 1e-13) << name;
  }
  // Afterwards the run goes on as SPH does: mass exactly (summation round-off), momentum to
  // round-off (antisymmetric pair forces); angular momentum is not conserved exactly by the
  // deviatoric pair forces, which are not central, once the refined region's density disturbance
  // has set up stresses; its drift is reported, not asserted.
  const double mass = max_relative_drift(t.column("mass"));
  const double px = max_relative_drift(t.column("momentum_x"));
  const double lz = max_relative_drift(t.column("angular_momentum_z"));
  std::printf("[measured] %s: %zu steps, relative drift of mass %.2e, momentum_x %.2e, angular momentum %.2e\n",
              deck.c_str(), t.rows.size() - 1, mass, px, lz);
  EXPECT_LT(mass, 1e-13);
  EXPECT_LT(px, 1e-12);
}


// The deck `from` with each (old, new) replacement applied, written to a temporary file.
std::string write_deck(const std::string& name, const std::string& from,
                       const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(kDecks + from);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [old_text, new_text] : edits) {
    auto at = text.find(old_text);
    EXPECT_NE(at, std::string::npos) << old_text;
    if (at != std::string::npos) text.replace(at, old_text.size(), new_text);
  }
  auto path = std::filesystem::temp_directory_path() / ("adaptsph-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(RefinementRun, SplitsTheRightHalfOnceAndConserves2D) { check_spinning_run("spinning-refined.deck", 2, 800, 400); }
TEST(RefinementRun, SplitsTheRightHalfOnceAndConserves3D) {
  check_spinning_run("spinning-refined-3d.deck", 3, 250, 125);
}

// An elastic block split at the peak of a stretch and then brought to rest: back at its initial
// shape and unloaded it has no stress, so the mean von Mises stress at rest is what the split
// locked in. Measured, as fractions of the peak (0.32 MPa): 1.0e-3 without refinement (the
// discretisation's own), 2.8e-3 with the children's stress and density reconstructed linearly,
// 2.3e-2 with them copied (each child keeps its parent's centre's strain). The bound, 1e-2 of the
// peak, lies between the two with a margin of 3.6 and 2.3.
double residual_over_peak(const std::string& tag, const std::string& args) {
  DeckRun r = run_deck(kDecks + "stretched-block.deck", tag, args);
  EXPECT_EQ(r.status, 0) << r.log;
  Table t = read_csv(r.out / "history.csv");
  auto peak = t.column("max_von_mises");
  const double residual = t.column("mean:von_mises:block").back() / *std::max_element(peak.begin(), peak.end());
  std::printf("[measured] %s: mean von Mises at rest / peak = %.2e\n", tag.c_str(), residual);
  return residual;
}

TEST(RefinementRun, ALoadedBlockSplitAtPeakStressComesBackToRestWithoutStress) {
  EXPECT_LT(residual_over_peak("stretched-uniform", "refine_at=1"), 1e-2);
  EXPECT_LT(residual_over_peak("stretched-linear", ""), 1e-2);
  EXPECT_GT(residual_over_peak("stretched-copy", "Refinement/child_stress=copy"), 1e-2)
      << "the copied state is expected to lock stress in; if it no longer does, the bound above tests nothing";
}

TEST(RefinementRun, AHigherMaxLevelSplitsTheChildrenAgain) {
  DeckRun r = run_deck(kDecks + "spinning-refined.deck", "level2", "Refinement/max_level=2 Problem/max_steps=3");
  ASSERT_EQ(r.status, 0) << r.log;
  auto n = read_csv(r.out / "history.csv").column("particles");
  ASSERT_GE(n.size(), 3u);
  EXPECT_EQ(n[1], 400 + 1600);
  EXPECT_EQ(n[2], 400 + 1600 * 4) << "the level-1 children are split once more";
  EXPECT_EQ(n[3], n[2]) << "then nothing: level 2 is the maximum";
}

TEST(RefinementRun, ImposedParticlesAreNeverSplit) {
  std::string deck = write_deck("fixed.deck", "spinning-refined.deck",
                                {{"[Conditions]\n", "[Conditions]\n  [hold]\n    type = fixed\n    region = 'x > 0.75 * W'\n  []\n"}});
  DeckRun r = run_deck(deck, "fixed", "Problem/max_steps=2");
  ASSERT_EQ(r.status, 0) << r.log;
  auto n = read_csv(r.out / "history.csv").column("particles");
  // 40 x 20 lattice: columns 20..39 are right of the middle, 30..39 held fixed.
  EXPECT_EQ(n[1], 800 - 200 + 200 * 4);
}

// With refine_imposed the held particles are split too, and their children stay held: the hold
// follows them (ParticleSelection) and they copy the imposed flag. The spinning plate pulls on
// the hold; its centre of mass (which a split keeps) must not move: 1.8e-16 m measured, round-off.
// Were the children not followed, the hold would select none of them, leave them free and report
// a jump of its whole centre (measured so: 1.75e-2 m).
TEST(RefinementRun, ImposedParticlesAreSplitWithRefineImposedAndStayHeld) {
  std::string deck = write_deck("fixed-refined.deck", "spinning-refined.deck",
                                {{"[Conditions]\n", "[Conditions]\n  [hold]\n    type = fixed\n    region = 'x > 0.75 * W'\n  []\n"}});
  DeckRun r = run_deck(deck, "fixed-refined", "Problem/max_steps=20 Refinement/refine_imposed=true");
  ASSERT_EQ(r.status, 0) << r.log;
  Table t = read_csv(r.out / "history.csv");
  auto n = t.column("particles");
  ASSERT_GE(n.size(), 3u);
  EXPECT_EQ(n[1], 800 - 400 + 400 * 4) << "the held particles are split with the rest of the right half";
  double moved = 0.0;
  for (const char* c : {"Conditions/hold/displacement_x", "Conditions/hold/displacement_y"})
    for (double d : t.column(c)) moved = std::max(moved, std::abs(d));
  std::printf("[measured] largest displacement of the hold's centre of mass: %.2e m\n", moved);
  EXPECT_LT(moved, 1e-15);
}

TEST(RefinementCheck, ACriterionOnAFieldNoModuleWritesIsRefused) {
  // Without a strength model nothing writes von_mises.
  std::string deck = write_deck("no-stress.deck", "spinning-refined.deck",
                                {{"      type = region\n      region = 'x > W / 2'\n", "      type = von_mises\n      threshold = 100 MPa\n"},
                                 {"    [Strength]\n      type = elastic\n    []\n", ""}});
  DeckRun r = run_deck(deck, "no-stress", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("von_mises"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("Refinement/Criteria/right_half"), std::string::npos) << r.log;
}

TEST(RefinementCheck, RefinementWithoutCriteriaOrPatternIsRefused) {
  std::string no_pattern = write_deck(
      "no-pattern.deck", "spinning-refined.deck",
      {{"  [Pattern]\n    type = cubical\n    dispersion = 0.333333\n    smoothing_length_ratio = 0.85\n  []\n", ""}});
  DeckRun r = run_deck(no_pattern, "no-pattern", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("[Refinement] has no [Pattern]"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find(":45:"), std::string::npos) << "points at the [Refinement] block's line\n" << r.log;

  std::string no_criteria = write_deck(
      "no-criteria.deck", "spinning-refined.deck",
      {{"  [Criteria]\n    [right_half]\n      type = region\n      region = 'x > W / 2'\n    []\n  []\n", ""}});
  r = run_deck(no_criteria, "no-criteria", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("[Refinement] has no criteria"), std::string::npos) << r.log;
}

TEST(RefinementCheck, OutOfRangeLimitsAreRefusedWithTheirLocation) {
  DeckRun r = run_deck(kDecks + "spinning-refined.deck", "bad-level", "Refinement/max_level=0", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("max_level"), std::string::npos) << r.log;
  r = run_deck(kDecks + "spinning-refined.deck", "bad-combine", "Refinement/combine=most", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("combine"), std::string::npos) << r.log;
}

TEST(RefinementCheck, APatternTheKernelCannotDoIsRefusedByCheck) {
  // Computed when the plan is built, so `adaptsph check` already says so.
  DeckRun r = run_deck(kDecks + "spinning-refined.deck", "negative-mass",
                       "Kernel/type=gaussian Refinement/Pattern/centre=true Refinement/Pattern/dispersion=0.5", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("lambda = -"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("smoothing_length_ratio with positive masses"), std::string::npos) << r.log;
  r = run_deck(kDecks + "spinning-refined.deck", "wide", "Refinement/Pattern/dispersion=2.5", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("not below the support"), std::string::npos) << r.log;
}

// The coordination-number criteria on a lattice of free particles stretched along x
// (tests/refinement/decks/stretching-lattice.deck): positions are known exactly, x = x0 + rate
// (x0 - W/2) t, so the neighbour counts the criteria see can be counted here, by brute force, for
// the first split, before any child changes them.
namespace {

constexpr double kRate = 100, kSupport = 3.2e-3;  // support = 2 h, h = 1.6 mm
constexpr int kColumns = 30, kRows = 15;

// Each lattice particle's neighbour count (|x_i - x_j| < support) at stretch lambda.
std::vector<int> lattice_counts(double lambda) {
  std::vector<int> count;
  for (int a = 0; a < kColumns; ++a)
    for (int b = 0; b < kRows; ++b) {
      int c = 0;
      for (int i = 0; i < kColumns; ++i)
        for (int j = 0; j < kRows; ++j) {
          if (i == a && j == b) continue;
          const double dx = lambda * (i - a) * 1e-3, dy = (j - b) * 1e-3;
          c += dx * dx + dy * dy < kSupport * kSupport;
        }
      count.push_back(c);
    }
  return count;
}

struct FirstSplit {
  double time = -1;
  std::size_t parents = 0;
};

// The first history row with children: its time and how many particles were split (4 children
// each, max_level = 1).
FirstSplit first_split(const std::string& args) {
  DeckRun r = run_deck(kDecks + "stretching-lattice.deck", "stretch", args);
  EXPECT_EQ(r.status, 0) << r.log;
  Table t = read_csv(r.out / "history.csv");
  const double n0 = t.column("particles").front();
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    if (t.at(k, "particles") > n0) return {t.at(k, "time"), static_cast<std::size_t>((t.at(k, "particles") - n0) / 3)};
  return {};
}

}  // namespace

// coordination_number_drop: a particle is split once it has fewer than 0.9 of the neighbours it
// started with. The four at (+-3, +-1) dx leave an interior particle's support at
// lambda = sqrt((3.2^2 - 1) / 9) = 1.01325, t = 132.5 us: 32 of 36 is below 0.9; nothing before.
// Particles near the ends lose fewer of theirs and wait.
TEST(RefinementCriteria, CoordinationNumberDropSplitsWhenNeighboursLeave) {
  const double lambda1 = std::sqrt((3.2 * 3.2 - 1) / 9), t1 = (lambda1 - 1) / kRate;
  const std::vector<int> start = lattice_counts(1.0), after = lattice_counts(lambda1 + 1e-9);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < start.size(); ++i) expected += after[i] < 0.9 * start[i];
  const FirstSplit s = first_split("drop=true");
  std::printf("[measured] first split at t = %.1f us (predicted %.1f us, rows every 10 us): %zu particles, predicted %zu\n",
              1e6 * s.time, 1e6 * t1, s.parents, expected);
  EXPECT_GT(s.time, t1);
  EXPECT_LE(s.time, t1 + 10e-6 + 1e-9);
  EXPECT_GT(expected, 100u);
  EXPECT_EQ(s.parents, expected);
}

// coordination_number with a fixed threshold of 33 splits at the first step every particle that
// has fewer to begin with (the edges), before anything has moved.
TEST(RefinementCriteria, CoordinationNumberThresholdSplitsTheEdgesAtOnce) {
  const std::vector<int> start = lattice_counts(1.0);
  const std::size_t expected = std::count_if(start.begin(), start.end(), [](int c) { return c < 33; });
  const FirstSplit s = first_split("drop=false count=true");
  std::printf("[measured] first split at t = %.1f us: %zu particles, predicted %zu\n", 1e6 * s.time, s.parents, expected);
  EXPECT_NEAR(s.time, 10e-6, 1e-9);  // the first history row after the start
  EXPECT_EQ(s.parents, expected);
}

// field_above on a component: v_x = rate (x - W/2) > 0.6 m/s for the nine columns right of
// x = W/2 + 6 mm, 9 x 15 particles, at the first step; per_level raises the threshold for children.
TEST(RefinementCriteria, FieldAboveSplitsWhereTheComponentExceedsTheThreshold) {
  const FirstSplit s = first_split("drop=false fast=true");
  EXPECT_NEAR(s.time, 10e-6, 1e-9);
  EXPECT_EQ(s.parents, 9u * kRows);
  // With max_level = 2 and per_level = 1.5 the children, which inherit v_x, are split again where
  // v_x > 0.9 m/s: the six columns right of x = W/2 + 9 mm. 450 - 135 + 135 x 4 - 90 x 4 + 90 x 16.
  DeckRun r = run_deck(kDecks + "stretching-lattice.deck", "stretch-levels",
                       "drop=false fast=true Refinement/max_level=2 Refinement/Criteria/fast/per_level=1.5");
  ASSERT_EQ(r.status, 0) << r.log;
  Table t = read_csv(r.out / "history.csv");
  EXPECT_EQ(t.column("particles").back(), 450 - 135 + 135 * 4 - 90 * 4 + 90 * 16);
}

TEST(RefinementCheck, FieldAboveNamesAMissingField) {
  DeckRun r = run_deck(kDecks + "stretching-lattice.deck", "stretch-bad",
                       "drop=false fast=true Refinement/Criteria/fast/field=plastic_strain");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("[Refinement/Criteria/fast] reads particle field 'plastic_strain', but no module writes it"),
            std::string::npos)
      << r.log;
}
