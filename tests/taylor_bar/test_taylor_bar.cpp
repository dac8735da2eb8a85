// The Taylor bar impact (decks/taylor-bar/taylor-bar.deck) at a coarse resolution, run through the
// adaptsph executable as a user runs it. The final length is compared with Taylor's one-dimensional
// estimate, the momentum with the wall's impulse, the energy with the initial kinetic energy, and
// the heating at the impact face with the adiabatic bounds of the Johnson-Cook flow stress.
#include "../support/deck_run.hpp"

#include <cmath>

namespace {

using adaptsph::testing::DeckRun;
using adaptsph::testing::Table;

// The deck's constants (42CrMo4).
const double kRho = 7830, kV0 = 287, kL0 = 32.4e-3, kRadius = 3.2e-3;
const double kA = 806e6, kB = 614e6, kN = 0.168, kC = 0.0089, kCp = 460, kBeta = 0.9;
const double kRoom = 293.15, kMelt = 1540 + 273.15, kM = 1.1;
const double kDx = 0.8e-3;  // 4 particles across the radius: about 30 s on one core

double flow_stress(double ep, double rate, double T) {
  const double Ts = std::clamp((T - kRoom) / (kMelt - kRoom), 0.0, 1.0);
  return (kA + kB * std::pow(ep, kN)) * (1 + kC * std::log(std::max(rate, 1.0))) * (1 - std::pow(Ts, kM));
}

// Taylor (1948): a rigid rear part of length X, decelerated by the dynamic flow stress sigma at the
// plastic front, which eats into it. From the final length L_f and the undeformed length X his
// one-dimensional analysis gives
//   sigma / (rho v0^2) = (L_0 - X) / (2 (L_0 - L_f) ln(L_0 / X)),
// the formula experimenters use to read a dynamic yield stress off a recovered bar. With a
// vanishing plastic zone (X = L_f) it becomes L_f / L_0 = exp(-rho v0^2 / (2 sigma)).
double taylor_stress(double Lf, double X) { return kRho * kV0 * kV0 * (kL0 - X) / (2 * (kL0 - Lf) * std::log(kL0 / X)); }
double taylor_ratio(double sigma) { return std::exp(-kRho * kV0 * kV0 / (2 * sigma)); }

class TaylorBar : public adaptsph::testing::SharedDeckRun<TaylorBar> {
 public:
  static DeckRun start() {
    return adaptsph::testing::run_deck(std::string(ADAPTSPH_SOURCE_DIR) + "/decks/taylor-bar/taylor-bar.deck",
                                       "taylor", "dx=0.8mm");
  }

 protected:
  static double last(const std::string& column) { return history_->column(column).back(); }
  // The checks of the one run; a single test, so that CTest runs the deck once.
  void shape();
  void dynamic_flow_stress();
  void momentum();
  void energy();
  void penetration();
  void heating();
};

TEST_F(TaylorBar, ImpactOnARigidWall) {
  using adaptsph::testing::check_property;
  check_property("shape", [&] { shape(); });
  check_property("Taylor's dynamic flow stress in the Johnson-Cook range", [&] { dynamic_flow_stress(); });
  check_property("momentum against the wall's impulse", [&] { momentum(); });
  check_property("energy accounted for", [&] { energy(); });
  check_property("penetration", [&] { penetration(); });
  check_property("adiabatic heating", [&] { heating(); });
}

double final_length(const Table& h) {
  const double top = h.column("max:position_z:rod").back();
  const double bottom = std::min(h.column("min:position_z:face").back(), h.column("min:position_z:centre").back());
  return top - bottom + kDx;  // the outermost particle centres lie half a spacing inside the surfaces
}

// The bar has shortened plastically, mushroomed and left the wall. L_f / L_0 < 0.9 is Taylor's
// estimate for a flow stress of 3 GPa, twice the largest Johnson-Cook value met here.
void TaylorBar::shape() {
  const double Lf = final_length(*history_);
  const double diameter = std::max(last("max:position_x:face") - last("min:position_x:face"),
                                   last("max:position_y:face") - last("min:position_y:face")) + kDx;
  std::printf("[ measured ] L_f = %.3f mm, L_f / L_0 = %.4f; impact-face diameter %.3f mm (D_0 %.1f mm); face centre: "
              "plastic strain %.3f, temperature %.1f K; run %.1f s\n",
              1e3 * Lf, Lf / kL0, 1e3 * diameter, 2e3 * kRadius, last("mean:plastic_strain:centre"),
              last("mean:temperature:centre"), run_->seconds);
  EXPECT_LT(Lf / kL0, taylor_ratio(3e9));
  EXPECT_GT(Lf / kL0, taylor_ratio(kA) - 0.1);
  EXPECT_GT(diameter, 1.3 * 2 * kRadius);
  EXPECT_EQ(last("Contact/wall/contacts"), 0);  // no particle within the contact range at the end
}

// Undeformed length X: from the top of the bar down to the plastic zone, the highest particle with
// a plastic strain above 1 % (a radial strain of 0.5 %, about the smallest diameter change a
// calliper resolves on the recovered 6.4 mm rod). The plastic front lies between that particle and
// the next one up, half a spacing above it, as the top surface lies half a spacing above the top
// particle, so X is the difference of the two particle heights.
double undeformed_length(const Table& h, const std::string& threshold) {
  return h.column("max:position_z:rod").back() - h.column("max:position_z:rod:plastic_strain>" + threshold).back();
}

// Taylor's formula applied to the simulated bar as to a recovered one: the dynamic flow stress it
// gives must lie between the lowest flow stress any material point has, A (no hardening, no rate
// effect, room temperature; heating never takes a point below A here), and the highest the bulk of
// the deforming zone reaches, the JC stress at ep = 1 and 1e5 /s without thermal softening, 806 to
// 1566 MPa. (The vanishing-plastic-zone form would need L_f / L_0 in [0.670, 0.814]; the simulated
// plastic zone is more than half the final length, so that form does not apply.)
void TaylorBar::dynamic_flow_stress() {
  const double Lf = final_length(*history_), X = undeformed_length(*history_, "0.01");
  const double sigma = taylor_stress(Lf, X);
  const double lo = kA, hi = flow_stress(1.0, 1e5, kRoom);
  std::printf("[ measured ] L_f / L_0 = %.4f, X / L_0 = %.3f (%.3f with ep > 0.001): Taylor's sigma = %.0f MPa "
              "(%.0f MPa), range %.0f to %.0f MPa; the vanishing-zone form gives %.0f MPa\n",
              Lf / kL0, X / kL0, undeformed_length(*history_, "0.001") / kL0, 1e-6 * sigma,
              1e-6 * taylor_stress(Lf, undeformed_length(*history_, "0.001")), 1e-6 * lo, 1e-6 * hi,
              1e-6 * kRho * kV0 * kV0 / (2 * std::log(kL0 / Lf)));
  ASSERT_GT(X, 0.05 * kL0);  // a rear part stayed elastic
  ASSERT_LT(X, Lf);
  EXPECT_GT(sigma, lo);
  EXPECT_LT(sigma, hi);
}

// The wall is the only external force: the particles' momentum plus the wall's impulse (monitor
// Bodies/wall/impulse_*) is the initial momentum to round-off, at every output.
void TaylorBar::momentum() {
  const Table& h = *history_;
  const auto pz = h.column("momentum_z"), Iz = h.column("Bodies/wall/impulse_z");
  const auto px = h.column("momentum_x"), py = h.column("momentum_y");
  const double P0 = pz.front();
  ASSERT_NEAR(P0, -h.column("mass").front() * kV0, 1e-12 * std::fabs(P0));
  double worst = 0, sideways = 0;
  for (std::size_t i = 0; i < pz.size(); ++i) {
    worst = std::max(worst, std::fabs(pz[i] + Iz[i] - P0));
    sideways = std::max({sideways, std::fabs(px[i]), std::fabs(py[i])});
  }
  std::printf("[ measured ] wall impulse %.4f of the initial momentum; |P + I - P0| <= %.2e |P0|, sideways %.2e |P0|\n",
              Iz.back() / P0, worst / std::fabs(P0), sideways / std::fabs(P0));
  EXPECT_LT(worst, 1e-10 * std::fabs(P0));
  EXPECT_LT(sideways, 1e-9 * std::fabs(P0));  // the frictionless wall pushes along z only
  EXPECT_GT(Iz.back() / P0, 1.0);               // it stopped the bar and threw it back
}

// Kinetic + internal (the stress power integrated: elastic and plastic work, and the artificial
// viscosity's heat) + contact energy against the initial kinetic energy. The deck sets
// [SPH] momentum_correction, so the pair forces do exactly the work sigma : L that the internal
// energy integrates (without it the sum reaches 1.23 E0).
void TaylorBar::energy() {
  const Table& h = *history_;
  const auto K = h.column("kinetic_energy"), U = h.column("internal_energy");
  const auto Ec = h.column("Contact/wall/potential_energy"), Wd = h.column("Contact/wall/dissipated_energy");
  const double E0 = K.front();
  ASSERT_NEAR(E0, 0.5 * h.column("mass").front() * kV0 * kV0, 1e-9 * E0);
  double lowest = 1, highest = 0;
  for (std::size_t i = 0; i < K.size(); ++i) {
    const double E = (K[i] + U[i] + Ec[i] + Wd[i]) / E0;
    lowest = std::min(lowest, E);
    highest = std::max(highest, E);
  }
  const double end = (K.back() + U.back() + Ec.back() + Wd.back()) / E0;
  std::printf("[ measured ] energy: %.4f to %.4f E0 during the run, %.4f E0 at the end (kinetic %.4f E0)\n", lowest,
              highest, end, K.back() / E0);
  // Never created beyond the time integration's error: the stress power is integrated with the
  // step's end-of-step stress, first order in dt (measured 0.3 %).
  EXPECT_LT(highest, 1.0 + 5e-3);
  EXPECT_NEAR(end, 1.0, 0.02);
}

// The minimum distance to the wall stays positive: no particle went through it (eq. 17 pushes back
// with at most psi).
void TaylorBar::penetration() {
  const auto d = history_->column("Contact/wall/min_distance");
  const double closest = *std::min_element(d.begin(), d.end());
  const double R = kDx / 2;
  std::printf("[ measured ] closest approach %.3f R\n", closest / R);
  EXPECT_GT(closest, 0.2 * R);
}

// Adiabatic heating at the face centre: dT = beta sigma_y dep / (rho c_p) with sigma_y between
// A (1 - T*^m) at the final temperature and the flow stress at the final strain and 1e6 /s, cold.
void TaylorBar::heating() {
  const double ep = last("mean:plastic_strain:centre"), T = last("mean:temperature:centre");
  const double ep_max = last("max:plastic_strain:centre");
  const double lo = kBeta * kA * (1 - std::pow((T - kRoom) / (kMelt - kRoom), kM)) * ep / (kRho * kCp);
  const double hi = kBeta * flow_stress(ep_max, 1e6, kRoom) * ep / (kRho * kCp);
  std::printf("[ measured ] face centre: ep %.3f, T - T0 = %.1f K (adiabatic bounds %.1f to %.1f K)\n", ep, T - kRoom,
              lo, hi);
  EXPECT_GT(ep, 0.3);  // the face centre is where the bar strains most
  EXPECT_GT(T - kRoom, lo);
  EXPECT_LT(T - kRoom, hi);
}

}  // namespace
