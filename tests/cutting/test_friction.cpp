// Coulomb friction with the stick limit (contact/penalty_mesh friction_stick_limit), the friction
// of the cutting tool: decks/cutting/friction-slide.deck, point masses sliding on a floor under
// gravity, run through the adaptsph executable.
#include "../support/deck_run.hpp"

#include <cmath>
#include <regex>

namespace {

using adaptsph::testing::DeckRun;
using adaptsph::testing::Table;

const std::string kDeck = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/cutting/friction-slide.deck";
const double kV0 = 1.0, kG = 100.0, kMu = 0.5;  // the deck's

// The first time step `adaptsph check` estimates, from its "first time step X s" line.
double first_step(const DeckRun& r) {
  std::smatch m;
  const std::regex re("first time step ([0-9.eE+-]+) s");
  if (!std::regex_search(r.log, m, re)) return NAN;
  return std::stod(m[1]);
}

}  // namespace

// Constant deceleration mu g: the leapfrog is exact for it, so the sliding distance is v0^2 / (2 mu g)
// up to the last step, where the stick limit stops the particles within one step instead of
// reversing them; the bound is that step's travel, v dt < mu g dt^2 (dt = 1.2e-4 s: 1.4e-4 of the
// distance). After stopping they stay at rest (no sign change of v_x beyond round-off) and the floor
// carries their weight at the same distance throughout.
TEST(FrictionSlide, CoulombFrictionStopsTheSlideAtTheDistanceOfConstantDeceleration) {
  DeckRun r = adaptsph::testing::run_deck(kDeck, "friction-slide");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = adaptsph::testing::read_csv(r.out / "history.csv");
  ASSERT_GT(h.rows.size(), 100u);
  const auto x = h.column("mean:position_x:row"), vmax = h.column("max:velocity_x:row"),
             vmin = h.column("min:velocity_x:row"), dt = h.column("dt"), t = h.column("time");
  const double distance = x.back() - x.front(), expected = kV0 * kV0 / (2 * kMu * kG);
  double slowest = 0;
  for (double d : dt) slowest = std::max(slowest, d);
  std::printf("[ measured ] distance %.7f m, v0^2 / (2 mu g) = %.7f m (%.2e); final v_x %.2e m/s, most negative %.2e m/s; "
              "step %.3g s\n", distance, expected, distance / expected - 1, vmax.back(), *std::min_element(vmin.begin(), vmin.end()), dt[5]);
  EXPECT_NEAR(distance / expected, 1.0, kMu * kG * slowest * slowest / expected);
  EXPECT_LT(std::fabs(vmax.back()), 1e-12 * kV0);
  for (std::size_t i = 0; i < vmin.size(); ++i) ASSERT_GT(vmin[i], -1e-12 * kV0) << "reversed at t = " << t[i];
  // Decelerating at mu g until v0 / (mu g): halfway there the speed is v0 / 2.
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.9 * kV0 / (kMu * kG)) {
      EXPECT_NEAR(vmax[i], kV0 - kMu * kG * t[i], kMu * kG * dt[i]) << "t = " << t[i];
    }
  }
  const auto ylo = h.column("min:position_y:row"), yhi = h.column("max:position_y:row");
  EXPECT_NEAR(ylo.back(), ylo.front(), 1e-9 * ylo.front());
  EXPECT_NEAR(yhi.back(), yhi.front(), 1e-9 * yhi.front());
  std::filesystem::remove_all(r.out);

  // The same deck without the stick limit: the regularised friction's damping mu psi / (m v_reg)
  // sets the step (1.5e-9 s), the spring's would be 1.2e-4 s.
  DeckRun c = adaptsph::testing::run_deck(kDeck, "friction-slide-check", "Contact/floor/friction_stick_limit=false", "check");
  ASSERT_EQ(c.status, 0) << c.log;
  std::printf("[ measured ] without the stick limit the first step is %.3g s\n", first_step(c));
  EXPECT_LT(first_step(c), 1e-4 * dt[5]);
  std::filesystem::remove_all(c.out);
}
