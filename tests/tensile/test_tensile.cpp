// The ordinary tensile test of the paper (Sect. 4.1, Fig. 4a), decks/tensile/tensile.deck, run
// through the executable with and without adaptivity. Engineering strain e = grip displacement / L,
// engineering stress s = grip force / H (per unit thickness, plane strain), compared with perfect
// plasticity in plane strain: s_pp(e) = 2 sigma_y / sqrt(3) / (1 + e) (the width of a uniformly
// stretched incompressible strip is H / (1 + e)).
//
// Numerical fracture: the first strain at which s falls below half its running peak (the gauge has
// come apart; a physical neck of a perfectly plastic strip loses far less by 15 %), or the strain
// at which the run stopped because its time step collapsed.
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace adaptsph::testing;

namespace {

const std::string kDeck = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/tensile/tensile.deck";
constexpr double kL = 0.05, kH = 0.0125, kSigmaY = 711e6;
const double kPlateau = 2.0 / std::sqrt(3.0) * kSigmaY;

struct Curve {
  std::vector<double> strain, stress, fixed_stress, particles;
  double fracture_strain = INFINITY;  // INFINITY: none detected
};

Curve read_curve(const DeckRun& r) {
  Curve c;
  Table t = read_csv(r.out / "history.csv");
  auto d = t.column("Conditions/pull/displacement_x");
  auto f = t.column("Conditions/pull/force_x");
  auto f0 = t.column("Conditions/fixed_grip/force_x");
  c.particles = t.column("particles");
  double peak = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    c.strain.push_back(d[k] / kL);
    c.stress.push_back(-f[k] / kH);
    c.fixed_stress.push_back(f0[k] / kH);
    peak = std::max(peak, c.stress.back());
    if (std::isinf(c.fracture_strain) && peak > 0.5 * kPlateau && c.stress.back() < 0.5 * peak)
      c.fracture_strain = c.strain.back();
  }
  // A run that stops (exit status 2: the time step collapsed) has come apart where it stopped.
  if (r.status != 0 && std::isinf(c.fracture_strain) && !c.strain.empty()) c.fracture_strain = c.strain.back();
  return c;
}

// Largest |s / s_pp - 1| and largest grip-force mismatch for strains in [from, to].
void plateau_deviation(const Curve& c, double from, double to, double* dev, double* mismatch) {
  *dev = 0.0;
  *mismatch = 0.0;
  for (std::size_t k = 0; k < c.strain.size(); ++k) {
    const double e = c.strain[k];
    if (e < from || e > to) continue;
    *dev = std::max(*dev, std::abs(c.stress[k] / (kPlateau / (1 + e)) - 1));
    *mismatch = std::max(*mismatch, std::abs(c.fixed_stress[k] - c.stress[k]) / c.stress[k]);
  }
}

struct TensileRun {
  DeckRun run;
  Curve curve;
};
TensileRun run_tensile(bool adaptive) {
  TensileRun r;
  r.run = adaptive ? run_deck(kDeck, "tensile-adaptive", "adaptive=1")
                   : run_deck(kDeck, "tensile-standard", "adaptive=0");
  r.curve = read_curve(r.run);
  return r;
}

// The plateau: from 2 yield strains (once sigma_zz has reached sigma_xx / 2) until the neck takes
// the force below the perfectly plastic line; at the deck's grip speed that is after 8 %.
constexpr double kPlateauFrom = 0.01, kPlateauTo = 0.08;

// Standard SPH comes apart in the neck before 15 %, after following the perfectly plastic path.
void standard_fractures_before_15_percent(const TensileRun& r) {
  ASSERT_TRUE(r.run.status == 0 || r.run.status == 2) << r.run.log;
  const Curve& c = r.curve;
  ASSERT_GT(c.strain.size(), 20u) << r.run.log;
  std::printf("[measured] standard SPH: numerical fracture at engineering strain %.4f (%.0f s)\n", c.fracture_strain,
              r.run.seconds);
  EXPECT_LT(c.fracture_strain, 0.15);
  double dev = 0, mismatch = 0;
  plateau_deviation(c, kPlateauFrom, std::min(kPlateauTo, c.fracture_strain), &dev, &mismatch);
  std::printf("[measured] standard SPH: plateau %g-%g %% within %.2f %% of 2 sigma_y / sqrt(3) / (1 + e), grips "
              "differ by %.2f %%\n", 100 * kPlateauFrom, 100 * kPlateauTo, 100 * dev, 100 * mismatch);
  EXPECT_LT(dev, 0.05);
}

// The paper's result: the same deck with refinement in the neck reaches 15 % (the deck runs to
// 16 %) with no numerical fracture, on the perfectly plastic path over the plateau and on the
// standard run's path until that one comes apart.
void adaptive_reaches_15_percent_without_fracture(const TensileRun& r, const Curve& s) {
  const Curve& a = r.curve;
  ASSERT_EQ(r.run.status, 0) << r.run.log;
  ASSERT_GT(a.strain.size(), 20u) << r.run.log;
  std::printf("[measured] adaptive SPH: %g -> %g particles, reached engineering strain %.4f, numerical fracture at "
              "%.4f (inf: none); %.0f s\n",
              a.particles.front(), a.particles.back(), a.strain.back(), a.fracture_strain, r.run.seconds);
  EXPECT_GT(a.particles.back(), a.particles.front());  // it did refine
  EXPECT_GE(a.strain.back(), 0.15);
  EXPECT_TRUE(std::isinf(a.fracture_strain)) << "fractured at " << a.fracture_strain;
  double dev = 0, mismatch = 0;
  plateau_deviation(a, kPlateauFrom, kPlateauTo, &dev, &mismatch);
  std::printf("[measured] adaptive SPH: plateau %g-%g %% within %.2f %% of 2 sigma_y / sqrt(3) / (1 + e), grips "
              "differ by %.2f %%\n", 100 * kPlateauFrom, 100 * kPlateauTo, 100 * dev, 100 * mismatch);
  EXPECT_LT(dev, 0.05);

  // Same path as standard SPH until 1 % strain before that one comes apart: within 3 % of s_pp.
  ASSERT_GT(s.strain.size(), 20u);
  double largest = 0.0, upto = s.fracture_strain - 0.01;
  std::size_t k = 0;
  for (std::size_t i = 0; i < a.strain.size() && a.strain[i] <= upto; ++i) {
    while (k + 1 < s.strain.size() && s.strain[k + 1] <= a.strain[i]) ++k;  // standard at or before a.strain[i]
    if (k + 1 >= s.strain.size()) break;
    const double w = (a.strain[i] - s.strain[k]) / (s.strain[k + 1] - s.strain[k]);
    const double standard_stress = (1 - w) * s.stress[k] + w * s.stress[k + 1];
    largest = std::max(largest, std::abs(a.stress[i] - standard_stress) / kPlateau);
  }
  std::printf("[measured] adaptive and standard SPH differ by at most %.2f %% of 2 sigma_y / sqrt(3) up to e = %.3f\n",
              100 * largest, upto);
  EXPECT_LT(largest, 0.03);
}

// One test for both runs: the adaptive run is compared with the standard one, and CTest runs each
// test in a process of its own, so separate tests would run the standard deck twice.
TEST(TensileTest, StandardSphFracturesBefore15PercentAndAdaptiveSphDoesNot) {
  const TensileRun standard = run_tensile(false);
  {
    SCOPED_TRACE("standard SPH");
    standard_fractures_before_15_percent(standard);
  }
  const TensileRun adaptive = run_tensile(true);
  {
    SCOPED_TRACE("adaptive SPH");
    adaptive_reaches_15_percent_without_fracture(adaptive, standard.curve);
  }
}

}  // namespace
