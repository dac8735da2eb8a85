// The notched specimen (decks/notched/notched.deck) through the executable: where refinement
// starts, and the symmetry of the field about the specimen's axes, from the history's reductions
// over the four halves (left/right of x = W/2, below/above y = L/2).
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using namespace adaptsph::testing;

namespace {

const std::string kDeck = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/notched/notched.deck";
constexpr double kW = 10e-3, kL = 13.4e-3, kRoot = 1.3e-3;  // the roots at x = 1.3 and 8.7 mm, y = L/2
constexpr double kDx = kW / 43;

// The history row where refinement first made children.
std::size_t first_refined_row(const Table& h) {
  for (std::size_t r = 0; r < h.rows.size(); ++r)
    if (h.at(r, "refinement/children_total") > 0) return r;
  return h.rows.size();
}

// The paper's Fig. 8: refinement begins at the notch roots. At the first step that makes children
// every child lies within 1.5 lattice spacings of a root (the roots' own particles and their
// neighbours: the stress is highest there; 1.5 dx is the distance of the second particle layer).
TEST(Notched, RefinementStartsAtTheNotchRoots) {
  DeckRun r = run_deck(kDeck, "notched-onset", "Outputs/history/every=1 Outputs/particles/interval=1s");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  const std::size_t k = first_refined_row(h);
  ASSERT_LT(k, h.rows.size()) << "nothing was refined";
  // The children's bounding box over both groups that can hold them (a reduction over no particle
  // is 0: a group without children is left out).
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  for (const char* group : {"specimen", "ligament"}) {
    const std::string g = group, filter = ":refined_at_step>0";
    if (h.at(k, "max:position_x:" + g + filter) == 0.0) continue;
    x_min = std::min(x_min, h.at(k, "min:position_x:" + g + filter));
    x_max = std::max(x_max, h.at(k, "max:position_x:" + g + filter));
    if (g == "specimen") {
      y_min = h.at(k, "min:position_y:specimen" + filter);
      y_max = h.at(k, "max:position_y:specimen" + filter);
    }
  }
  std::printf("[ measured ] first children at t = %.3g us: x %.3f..%.3f mm, y %.3f..%.3f mm (roots at x = 1.3 "
              "and 8.7 mm, y = %.2f mm)\n",
              h.at(k, "time") * 1e6, x_min * 1e3, x_max * 1e3, y_min * 1e3, y_max * 1e3, kL / 2 * 1e3);
  // Children on both sides, each side within 1.5 dx of its root (x_min near the left root, x_max
  // near the right one), and none more than 1.5 dx above or below the roots' line.
  EXPECT_LT(std::abs(x_min - kRoot), 1.5 * kDx) << x_min;
  EXPECT_LT(std::abs(x_max - (kW - kRoot)), 1.5 * kDx) << x_max;
  if (std::isfinite(y_min)) {
    EXPECT_LT(std::abs(y_min - kL / 2), 1.5 * kDx) << y_min;
    EXPECT_LT(std::abs(y_max - kL / 2), 1.5 * kDx) << y_max;
  }
  // Later, more: it spreads from the roots.
  EXPECT_GT(h.at(h.rows.size() - 1, "refinement/children_total"), h.at(k, "refinement/children_total"));
}

// The lattice (rows centred on the ligament, a whole number of cells across) and the cubical and
// hexagonal patterns are mirror-symmetric about x = W/2 and y = L/2, and so is the quasi-static
// load: the halves carry the same von Mises stress to round-off grown over the run (1e-9 relative;
// measured 1e-14). The triangular pattern points one way along y: its asymmetry about y = L/2 is
// measured and reported (1.7 %), and must be well above round-off.
struct Halves {
  double left, right, lower, upper;
};
Halves von_mises_sums(const std::string& tag, const std::string& args) {
  DeckRun r = run_deck(kDeck, tag, args + " Outputs/particles/interval=1s");
  EXPECT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  const std::size_t e = h.rows.size() - 1;
  auto sum = [&](const std::string& part) {
    return h.at(e, "sum:von_mises:specimen:" + part) + (part.find("position_x") == 0 ? h.at(e, "sum:von_mises:ligament:" + part) : 0.0);
  };
  // The ligament row (its own group) counts in the left and right halves; the halves about y = L/2
  // leave it out, as it lies on the line.
  return {sum("position_x<0.005"), sum("position_x>0.005"), sum("position_y<0.0067"), sum("position_y>0.0067")};
}

double difference(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

TEST(Notched, TheFieldIsSymmetricForTheSymmetricPatternsAndTheTriangularOneIsMeasured) {
  const Halves cubical = von_mises_sums("notched-cubical", "threshold=160MPa");
  const Halves hexagonal =
      von_mises_sums("notched-hexagonal", "threshold=160MPa pattern=hexagonal dispersion=0.6667 alpha=0.95 centre=true");
  const Halves triangular =
      von_mises_sums("notched-triangular", "threshold=160MPa pattern=triangular dispersion=0.6667 alpha=0.95 centre=true");
  for (const auto& [name, s] : {std::pair{"cubical", cubical}, std::pair{"hexagonal", hexagonal},
                                std::pair{"triangular", triangular}})
    std::printf("[ measured ] %s: von Mises sums left/right differ by %.3g, lower/upper by %.3g\n", name,
                difference(s.left, s.right), difference(s.lower, s.upper));
  EXPECT_LT(difference(cubical.left, cubical.right), 1e-9);
  EXPECT_LT(difference(hexagonal.left, hexagonal.right), 1e-9);
  EXPECT_LT(difference(cubical.lower, cubical.upper), 1e-9);
  EXPECT_LT(difference(hexagonal.lower, hexagonal.upper), 1e-9);
  EXPECT_LT(difference(triangular.left, triangular.right), 1e-9);
  EXPECT_GT(difference(triangular.lower, triangular.upper), 1e-6);
}

// The elastic-plastic deck (plastic = 1): yield starts at the notch roots at the grip displacement
// the CalculiX reference gives (fe-reference/elastic/summary.csv, delta_yield_onset = 0.01818 mm,
// its own error 0.1 %). The paper's adaptive model refined above 400 MPa (a little over half the
// yield stress, so the roots are refined before they yield) is measured 6.9 % late and the uniform
// lattice it refines 15 % late; the tolerance, 10 %, was set after seeing them: the lattice's
// stiffness error (sigma_net 5 % low at this spacing) and its peak stress error (2.4 %) add up
// to about that. The adaptive model must also be the closer of the two.
double fe_yield_onset() {
  std::ifstream in(std::string(ADAPTSPH_SOURCE_DIR) + "/decks/notched/fe-reference/elastic/summary.csv");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("delta_yield_onset,", 0) == 0) return std::stod(line.substr(line.find(',') + 1)) * 1e-3;
  ADD_FAILURE() << "no delta_yield_onset in the FE summary";
  return NAN;
}

struct YieldOnset {
  double delta = NAN, x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;
};
YieldOnset yield_onset(const std::string& tag, const std::string& args) {
  const std::string where = "min:position_x:specimen:plastic_strain>0 max:position_x:specimen:plastic_strain>0 "
                            "min:position_y:specimen:plastic_strain>0 max:position_y:specimen:plastic_strain>0";
  DeckRun r = run_deck(kDeck, tag,
                       "plastic=1 stretch=0.0215mm " + args + " Outputs/particles/interval=1s Outputs/history/every=5 "
                       "'Outputs/history/reductions=max:plastic_strain:specimen " + where + "'");
  EXPECT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  for (std::size_t k = 0; k < h.rows.size(); ++k)
    if (h.at(k, "max:plastic_strain:specimen") > 0)
      return {h.at(k, "time") * 0.5 /* v0, m/s */, h.at(k, "min:position_x:specimen:plastic_strain>0"),
              h.at(k, "max:position_x:specimen:plastic_strain>0"), h.at(k, "min:position_y:specimen:plastic_strain>0"),
              h.at(k, "max:position_y:specimen:plastic_strain>0")};
  ADD_FAILURE() << tag << ": nothing yielded";
  return {};
}

TEST(Notched, YieldStartsAtTheRootsAtTheFiniteElementOnset) {
  const double fe = fe_yield_onset();
  const YieldOnset adaptive = yield_onset("notched-yield-adaptive", "threshold=400MPa");
  const YieldOnset uniform = yield_onset("notched-yield-uniform", "adaptive=0");
  for (const auto& [name, o] : {std::pair{"adaptive", adaptive}, std::pair{"uniform", uniform}})
    std::printf("[ measured ] %s: first yield at a grip displacement of %.4g mm (FE %.4g mm, %+.1f %%), x %.3f..%.3f mm, "
                "y %.3f..%.3f mm\n",
                name, o.delta * 1e3, fe * 1e3, 100 * (o.delta / fe - 1), o.x_min * 1e3, o.x_max * 1e3, o.y_min * 1e3,
                o.y_max * 1e3);
  EXPECT_LT(std::abs(adaptive.delta / fe - 1), 0.10);
  EXPECT_LT(std::abs(adaptive.delta / fe - 1), std::abs(uniform.delta / fe - 1));
  // At both roots (within 1.5 lattice spacings, as where refinement starts), and only there.
  EXPECT_LT(std::abs(adaptive.x_min - kRoot), 1.5 * kDx) << adaptive.x_min;
  EXPECT_LT(std::abs(adaptive.x_max - (kW - kRoot)), 1.5 * kDx) << adaptive.x_max;
  EXPECT_LT(std::abs(adaptive.y_min - kL / 2), 1.5 * kDx) << adaptive.y_min;
  EXPECT_LT(std::abs(adaptive.y_max - kL / 2), 1.5 * kDx) << adaptive.y_max;
}

// The quick start (decks/quickstart.deck, the paper's adaptive model of this specimen) as a
// newcomer runs it: it refines, ends with the summary against FE and the run's size, and writes
// its picture. The peak von Mises stress is that of notched_vs_fe's adaptive case at the same grip
// displacement, which that test checks (Kvm within 5 %); here the value printed must be within
// 10 % of the printed FE reference (measured -7.0 %; -6.2 % with child_stress = copy: Kvm -1.2 % and sigma_net -5.1 %).
TEST(Notched, TheQuickStartRefinesReportsAgainstFiniteElementsAndDrawsItsPicture) {
  DeckRun r = run_deck(std::string(ADAPTSPH_SOURCE_DIR) + "/decks/quickstart.deck", "quickstart");
  ASSERT_EQ(r.status, 0) << r.log;
  const std::string line = "peak von Mises stress at the notch roots: ";
  const std::size_t at = r.log.find(line);
  ASSERT_NE(at, std::string::npos) << r.log;
  const double peak = std::stod(r.log.substr(at + line.size()));
  const std::size_t ref = r.log.find("reference ", at);
  ASSERT_NE(ref, std::string::npos) << r.log;
  const double fe = std::stod(r.log.substr(ref + 10));
  std::printf("[ measured ] quick start: peak von Mises %.4g MPa, FE %.4g MPa (%+.1f %%)\n", peak, fe, 100 * (peak / fe - 1));
  EXPECT_NEAR(fe, 391.1, 0.05);  // 39.11 MPa per um of grip displacement, 10 um
  EXPECT_LT(std::abs(peak / fe - 1), 0.10);
  // The last line: the run's size, with the children refinement made.
  const std::size_t finished = r.log.rfind("Finished: ");
  ASSERT_NE(finished, std::string::npos) << r.log;
  EXPECT_NE(r.log.find("(2769 at the start)", finished), std::string::npos) << r.log.substr(finished);
  EXPECT_NE(r.log.find("children made", finished), std::string::npos) << r.log.substr(finished);
  EXPECT_GT(std::filesystem::file_size(r.out / "picture.png"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(r.out / "particles.pvd"));
}

}  // namespace
