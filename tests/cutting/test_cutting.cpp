// The orthogonal cutting scene (decks/cutting/orthogonal-cutting.deck, paper Sect. 4.4) on a short
// cut, run through the adaptsph executable: the adaptive version on the 0.1 mm lattice (the steady
// window starts after 0.6 mm of tool travel and ends at 1.5 mm). Checked: a continuous chip forms
// and carries away the removed layer, the material separates at the cut line through the fracture
// strain, the cutting force is steady and lies in the band of the classical theory, the tool's
// work is accounted for, the step does not collapse, the shear zones at the edge are refined and
// what the tool has passed is coarsened.
#include "../support/deck_run.hpp"

#include <cmath>
#include <numeric>

namespace {

using adaptsph::testing::DeckRun;
using adaptsph::testing::Table;

// The deck's constants.
const double kDx = 0.1e-3, kHeight = 1.2e-3, kDepth = 0.4e-3, kPartingWidth = 0.2e-3, kV = 10.0, kRamp = 10e-6;
const double kLength = 4e-3, kGap = 0.6 * kDx;
const double kRho = 7700, kSigmaY = 711e6, kMu = 0.3, kRake = 10 * M_PI / 180;
const double kAhead = 3 * kDepth, kBehind = kDepth, kPassed = 2 * kDepth;
const double kSteadyFrom = 0.6e-3;

// Merchant (1945): the shear angle that minimises the cutting work of a single shear plane in a
// rigid-perfectly plastic material with the shear flow stress k = sigma_y / sqrt(3) (von Mises)
// and the rake-face friction angle beta = atan(mu), and its cutting force per unit width.
double merchant_force() {
  const double beta = std::atan(kMu), phi = M_PI / 4 + kRake / 2 - beta / 2, k = kSigmaY / std::sqrt(3.0);
  return k * kDepth * std::cos(beta - kRake) / (std::sin(phi) * std::cos(phi + beta - kRake));
}

class OrthogonalCutting : public adaptsph::testing::SharedDeckRun<OrthogonalCutting> {
 public:
  static DeckRun start() {
    return adaptsph::testing::run_deck(std::string(ADAPTSPH_SOURCE_DIR) + "/decks/cutting/orthogonal-cutting.deck",
                                       "cutting", "travel=1.5mm Outputs/particles/interval=1s Outputs/meshes/interval=1s");
  }

 protected:
  static std::vector<double> col(const std::string& c) { return history_->column(c); }
  // The edge's travel at each row (the deck's velocity ramp integrated, as the history writes it).
  static std::vector<double> travel() {
    auto d = col("Bodies/tool/displacement_x");
    for (double& x : d) x = -x;
    return d;
  }
  // Mean of `c` over the rows of the steady window.
  static double window_mean(const std::string& c) {
    const auto v = col(c), s = travel();
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (s[i] >= kSteadyFrom) sum += v[i], ++n;
    return n ? sum / n : NAN;
  }
  void chip();
  void force();
  void energy();
  void stability();
  void refinement();
  void coarsening();
};

TEST_F(OrthogonalCutting, ChipForceEnergyAndAdaptivity) {
  using adaptsph::testing::check_property;
  check_property("a continuous chip carries the removed layer away", [&] { chip(); });
  check_property("steady cutting force in the band of the classical theory", [&] { force(); });
  check_property("the tool's work is accounted for", [&] { energy(); });
  check_property("no time-step collapse", [&] { stability(); });
  check_property("refinement at the cutting edge", [&] { refinement(); });
  check_property("coarsening behind the tool", [&] { coarsening(); });
}

// The chip group is the layer above the parting band, (height - cut line - half the band) thick.
// All of it that the edge has passed has gone through the primary shear zone into the chip: the
// chip's strained mass (plastic strain > 0.3) is 0.75 to 1.05 of the layer's mass over the travel
// (measured 0.83-0.96 at 0.1 and 0.05 mm from 0.6 to 2.5 mm of travel: the chip's free-surface row
// shears less, and the chip forms in bursts of about a depth of cut at 0.1 mm), and none of it is
// pushed under the edge: the layer's lowest particle stays above the cut line less one spacing.
// The chip material never fails (its damage stays 0: one piece, continuous), the parting band
// does (D = 1: the material separated through the fracture strain), and the chip rises above the
// uncut surface by more than the depth of cut.
void OrthogonalCutting::chip() {
  const auto m = col("sum:mass:chip:plastic_strain>0.3"), s = travel(), low = col("min:position_y:chip");
  const double layer = kHeight - (kHeight - kDepth) - kPartingWidth / 2;
  const double fraction = m.back() / (kRho * layer * s.back());
  const auto chip_damage = col("max:damage:chip");
  const double top = col("max:position_y:chip").back(), lowest = *std::min_element(low.begin(), low.end());
  std::printf("[ measured ] strained chip mass %.3f of the layer passed; chip top %.3f mm above the surface (depth %.1f mm); "
              "layer's lowest particle %.3f mm above the cut line; parting band damage %.2f, chip damage %.2f\n",
              fraction, 1e3 * (top - kHeight), 1e3 * kDepth, 1e3 * (lowest - (kHeight - kDepth)),
              col("max:damage:parting").back(), *std::max_element(chip_damage.begin(), chip_damage.end()));
  EXPECT_GT(fraction, 0.75);
  EXPECT_LT(fraction, 1.05);
  EXPECT_GT(lowest, kHeight - kDepth - kDx);
  EXPECT_EQ(*std::max_element(chip_damage.begin(), chip_damage.end()), 0.0);
  EXPECT_EQ(col("max:damage:parting").back(), 1.0);
  EXPECT_GT(top - kHeight, kDepth);
}

// The cutting force per unit width averaged over the window, from the tool's impulse. Band: at most
// Merchant's force (his single shear plane at the work-minimising angle is an upper-bound estimate
// of the rigid-perfectly plastic cut at this friction), at least half of it (the SPH chip is
// sheared less than the single plane's kinematics ask: measured 0.59 of Merchant's force at 0.1 and
// 0.05 mm over 2.5 mm of travel, docs/dynamic-scenes.md). Steady: the two halves of the window
// differ by less than the force's own scatter, 20 % (its standard deviation over the window is
// 0.1-0.15 of the mean).
void OrthogonalCutting::force() {
  const auto I = col("Bodies/tool/impulse_x"), t = col("time"), s = travel();
  std::size_t a = 0;
  while (a < s.size() && s[a] < kSteadyFrom) ++a;
  const std::size_t b = s.size() - 1, mid = (a + b) / 2;
  auto mean = [&](std::size_t i, std::size_t j) { return (I[j] - I[i]) / (t[j] - t[i]); };
  const double Fc = mean(a, b), first = mean(a, mid), second = mean(mid, b), Ft = window_mean("Bodies/tool/force_y");
  const double FM = merchant_force();
  std::printf("[ measured ] cutting force %.1f kN/m (halves %.1f, %.1f), thrust %.1f kN/m; Merchant %.1f kN/m: ratio %.3f\n",
              1e-3 * Fc, 1e-3 * first, 1e-3 * second, 1e-3 * Ft, 1e-3 * FM, Fc / FM);
  EXPECT_LT(Fc, FM);
  EXPECT_GT(Fc, 0.5 * FM);
  EXPECT_NEAR(first / second, 1.0, 0.2);
  EXPECT_GT(Ft, 0.0);  // the chip presses the rake face: beta > gamma pushes the tool away from the work
}

// The tool does work F_x V on the particles; it goes into their kinetic and internal energy (the
// stress power: plastic work, the elastic energy, the artificial viscosity's heat) and into the
// contact's potential and its friction heat. The sum is the tool's work to 2 % (measured 0.6 % at
// 0.1 mm uniform: the stress power integrated with the end-of-step stress is first-order in dt).
void OrthogonalCutting::energy() {
  const auto F = col("Bodies/tool/force_x"), s = travel();
  double W = 0;
  for (std::size_t i = 1; i < F.size(); ++i) W += 0.5 * (F[i] + F[i - 1]) * (s[i] - s[i - 1]);
  auto last = [&](const std::string& c) { return col(c).back() - col(c).front(); };
  const double E = last("kinetic_energy") + last("internal_energy") + last("Contact/tool/dissipated_energy") +
                   last("Contact/tool/potential_energy");
  std::printf("[ measured ] tool work %.2f J/m, particles + contact %.2f J/m (%.4f); friction heat %.3f of the work\n",
              W, E, E / W, last("Contact/tool/dissipated_energy") / W);
  EXPECT_NEAR(E / W, 1.0, 0.02);
}

// The separation (failed particles, particles leaving the body, contact at the rounded edge) must
// not shrink the step: it stays above a quarter of the first (the children's step is half the
// lattice's, so a quarter leaves a factor two for the contact and the viscosity).
void OrthogonalCutting::stability() {
  const auto dt = col("dt");
  const double first = dt[1];
  double lowest = first;
  // the last row's step is cut to reach the end time
  for (std::size_t i = 1; i + 1 < dt.size(); ++i) lowest = std::min(lowest, dt[i]);
  std::printf("[ measured ] step: first %.3g s, smallest %.3g s (%.2f), run %.1f s\n", first, lowest, lowest / first,
              run_->seconds);
  EXPECT_GT(lowest, 0.25 * first);
}

// Refinement: children exist, and while the tool cuts every refined particle of the removed layer
// (the chip group) lies within the refinement zone, from `ahead` in front of the edge to `behind`
// it, give or take the distance the material moves after its split (the chip slides up and
// curls forwards: one depth of cut).
void OrthogonalCutting::refinement() {
  const auto s = travel(), lo = col("min:position_x:chip:refined_at_step>0"), hi = col("max:position_x:chip:refined_at_step>0");
  const auto children = col("refinement/children_total");
  ASSERT_GT(children.back(), 0.0);
  int rows = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] < kSteadyFrom || col("sum:mass:chip:refined_at_step>0")[i] == 0) continue;
    const double edge = kLength + kGap - s[i];
    EXPECT_GT(lo[i], edge - kAhead - kDepth) << "travel " << s[i];
    EXPECT_LT(hi[i], edge + kBehind + kDepth) << "travel " << s[i];
    ++rows;
  }
  std::printf("[ measured ] %.0f children made; refined chip particles near the edge in %d rows of the window\n",
              children.back(), rows);
  EXPECT_GT(rows, 10);
}

// Coarsening: what the tool has passed merges back into its parents (whole families restored).
void OrthogonalCutting::coarsening() {
  const double restored = col("coarsening/families_restored_total").back();
  std::printf("[ measured ] %.0f families restored behind the tool\n", restored);
  EXPECT_GT(restored, 0.0);
}

}  // namespace
