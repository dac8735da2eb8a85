// Contact verification: decks in decks/contact/ run through the adaptsph executable, their history
// compared with analytic references. The assumptions and tolerances are stated in each test and in
// the decks' headers.
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kDecks = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/contact/";

using adaptsph::testing::Table;

/// adaptsph run DECK with overrides; the history CSV it wrote.
Table run_deck(const std::string& deck, const std::string& tag, const std::string& args = "") {
  adaptsph::testing::DeckRun r = adaptsph::testing::run_deck(kDecks + deck, "contact-" + tag, args);
  EXPECT_EQ(r.status, 0) << r.log;
  Table t = adaptsph::testing::read_csv(r.out / "history.csv");
  EXPECT_GT(t.rows.size(), 2u) << r.log;
  return t;
}

// Centre-of-mass height change from the momentum history (trapezoidal), for the gravitational energy.
std::vector<double> com_height(const Table& t) {
  std::vector<double> y(t.rows.size(), 0.0);
  const double M = t.at(0, "mass");
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    y[i] = y[i - 1] + 0.5 * (t.at(i, "momentum_y") + t.at(i - 1, "momentum_y")) / M * (t.at(i, "time") - t.at(i - 1, "time"));
  return y;
}

}  // namespace

// d. An elastic block dropped on a rigid floor (decks/contact/block-drop.deck, 2D plane strain).
TEST(BlockDrop, ReboundsWithoutPenetrationAndBoundedEnergy) {
  const double v0 = 1.0, g = 9.81, R = 0.25e-3;
  Table t = run_deck("block-drop.deck", "drop");
  ASSERT_GT(t.rows.size(), 2u);
  const double M = t.at(0, "mass");
  const auto y = com_height(t);
  const double E0 = t.at(0, "kinetic_energy");
  double min_distance = R, peak = 0.0;
  bool touched = false;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    min_distance = std::min(min_distance, t.at(i, "Contact/floor/min_distance"));
    touched = touched || t.at(i, "Contact/floor/contacts") > 0;
    const double E = t.at(i, "kinetic_energy") + t.at(i, "internal_energy") + t.at(i, "Contact/floor/potential_energy") +
                     M * g * y[i];
    peak = std::max(peak, E / E0);
  }
  const std::size_t last = t.rows.size() - 1;
  const double v_after = t.at(last, "momentum_y") / M;
  const double E_end = t.at(last, "kinetic_energy") + t.at(last, "internal_energy") + M * g * y[last];
  std::printf("[ measured ] min distance %.3f R, rebound %.3f v0, energy peak %.4f E0, end %.4f E0\n", min_distance / R,
              v_after / v0, peak, E_end / E0);
  EXPECT_TRUE(touched);
  EXPECT_GT(min_distance, 0.2 * R);           // no particle came near the surface, let alone through it
  EXPECT_EQ(t.at(last, "Contact/floor/contacts"), 0);  // it left the floor
  EXPECT_GT(v_after, 0.5 * v0);
  EXPECT_LE(v_after, 1.0 * v0);
  // The SPH internal energy follows the stored elastic energy only to some percent during the
  // impact (the contact alone conserves energy to 2e-4, ParticleBounce); bounded, and back at the end.
  EXPECT_LT(peak, 1.08);
  EXPECT_NEAR(E_end / E0, 1.0, 0.03);
}

TEST(BlockDrop, DampingDissipatesEnergyAndSlowsTheRebound) {
  const double g = 9.81;
  Table t = run_deck("block-drop.deck", "drop-damped", "Contact/floor/damping=0.3");
  ASSERT_GT(t.rows.size(), 2u);
  const double M = t.at(0, "mass");
  const auto y = com_height(t);
  const double E0 = t.at(0, "kinetic_energy");
  const std::size_t last = t.rows.size() - 1;
  const double W = t.at(last, "Contact/floor/dissipated_energy");
  const double E_end = t.at(last, "kinetic_energy") + t.at(last, "internal_energy") + M * g * y[last];
  std::printf("[ measured ] dissipated %.4f E0, end energy + dissipated %.4f E0, rebound %.3f v0\n", W / E0,
              (E_end + W) / E0, t.at(last, "momentum_y") / M);
  EXPECT_GT(W, 0.02 * E0);
  EXPECT_NEAR((E_end + W) / E0, 1.0, 0.03);  // what the damping took is what the block lost
  EXPECT_LT(t.at(last, "momentum_y") / M, 0.97);
}

// The penalty contact alone (point masses, decks/contact/particle-bounce.deck).
namespace {
// The rebound speed of one particle from the equation of motion of the deck's header: RK4.
double reference_rebound(double v0, double psi, double R, double m, double zeta) {
  auto accel = [&](double y, double v) {
    if (y >= R) return 0.0;
    const double u = 1 - y / R;
    const double c = 2 * zeta * std::sqrt(4 * psi * u * u * u / R * m);  // local stiffness |F'(y)|
    return std::max(psi * u * u * u * u - c * v, 0.0) / m;
  };
  double y = R, v = -v0;
  const double h = 1e-4 * R / v0;
  for (long long k2 = 0; k2 < 100000000 && !(y >= R && v > 0); ++k2) {
    double k1y = v, k1v = accel(y, v);
    double k2y = v + 0.5 * h * k1v, k2v = accel(y + 0.5 * h * k1y, v + 0.5 * h * k1v);
    double k3y = v + 0.5 * h * k2v, k3v = accel(y + 0.5 * h * k2y, v + 0.5 * h * k2v);
    double k4y = v + h * k3v, k4v = accel(y + h * k3y, v + h * k3v);
    y += h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return v;
}
}  // namespace

TEST(ParticleBounce, ConservativeWithoutDampingAndTheExpectedLossWithIt) {
  const double v0 = 1.0, psi = 500.0, R = 0.25e-3, m = 1000 * 0.5e-3 * 0.5e-3;
  Table t = run_deck("particle-bounce.deck", "bounce");
  ASSERT_GT(t.rows.size(), 2u);
  const double M = t.at(0, "mass"), E0 = t.at(0, "kinetic_energy");
  double worst = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    worst = std::max(worst, std::abs(t.at(i, "kinetic_energy") + t.at(i, "Contact/floor/potential_energy") - E0) / E0);
  const std::size_t last = t.rows.size() - 1;
  std::printf("[ measured ] undamped: rebound %.6f v0, energy error %.2e\n", t.at(last, "momentum_y") / M / v0, worst);
  EXPECT_NEAR(t.at(last, "momentum_y") / M, v0, 1e-3 * v0);
  EXPECT_LT(worst, 1e-3);

  for (double zeta : {0.05, 0.2}) {
    Table d = run_deck("particle-bounce.deck", "bounce-damped", "Contact/floor/damping=" + std::to_string(zeta));
    ASSERT_GT(d.rows.size(), 2u);
    const std::size_t e = d.rows.size() - 1;
    const double v = d.at(e, "momentum_y") / M;
    const double ref = reference_rebound(v0, psi, R, m, zeta);
    const double lost = E0 - d.at(e, "kinetic_energy");
    std::printf("[ measured ] zeta %.2f: rebound %.4f v0, reference %.4f v0; lost %.4f E0, dissipated monitor %.4f E0\n",
                zeta, v / v0, ref / v0, lost / E0, d.at(e, "Contact/floor/dissipated_energy") / E0);
    EXPECT_NEAR(v / ref, 1.0, 0.02);
    EXPECT_NEAR(d.at(e, "Contact/floor/dissipated_energy") / lost, 1.0, 0.02);
  }
}

// The floor's impulse monitor: the time integral of the force on it with the leapfrog's weights. An
// undamped bounce reverses the particles' momentum, so the floor took -2 M v0; at every output the
// particles' momentum plus the floor's impulse is the initial momentum (no other force acts).
TEST(ParticleBounce, FloorImpulseBalancesTheParticlesMomentum) {
  const double v0 = 1.0;
  Table t = run_deck("particle-bounce.deck", "bounce-impulse");
  ASSERT_GT(t.rows.size(), 2u);
  const double M = t.at(0, "mass"), P0 = t.at(0, "momentum_y");
  double worst = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    worst = std::max(worst, std::abs(t.at(i, "momentum_y") + t.at(i, "Bodies/floor/impulse_y") - P0));
  const std::size_t last = t.rows.size() - 1;
  const double I = t.at(last, "Bodies/floor/impulse_y");
  std::printf("[ measured ] floor impulse %.6f M v0, momentum + impulse error %.2e M v0\n", I / (M * v0),
              worst / (M * v0));
  EXPECT_NEAR(I, -2 * M * v0, 2e-3 * M * v0);
  EXPECT_EQ(t.at(last, "Bodies/floor/impulse_x"), 0.0);
  EXPECT_LT(worst, 1e-12 * M * v0);
}

// e. An elastic block between two rigid plates (decks/contact/plate-press.deck, plane strain).
TEST(PlatePress, ReactionForceMatchesPlaneStrainElasticity) {
  const double E = 10e6, nu = 0.3, W = 10e-3;
  Table t = run_deck("plate-press.deck", "press");
  ASSERT_GT(t.rows.size(), 2u);
  const double h0 = t.at(0, "mean:position_y:top") - t.at(0, "mean:position_y:bottom");
  double F = 0, Ffloor = 0, eps = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double time = t.at(i, "time");
    if (time < 1.2e-3 || time > 2.0e-3) continue;
    F += t.at(i, "Bodies/plate/force_y");  // the particles push the plate up
    Ffloor += t.at(i, "Bodies/floor/force_y");
    eps += (h0 - (t.at(i, "mean:position_y:top") - t.at(i, "mean:position_y:bottom"))) / h0;
    ++n;
  }
  ASSERT_GT(n, 10);
  F /= n;
  Ffloor /= n;
  eps /= n;
  const double analytic = E / (1 - nu * nu) * eps * W;
  std::printf("[ measured ] strain %.4f, plate force %.1f N/m, plane strain E/(1-nu^2) eps W = %.1f N/m (%.2f %%)\n", eps,
              F, analytic, 100 * (F / analytic - 1));
  EXPECT_GT(eps, 0.003);
  EXPECT_NEAR(F / analytic, 1.0, 0.04);
  EXPECT_NEAR(-Ffloor / F, 1.0, 0.01);  // the floor pushes back as hard
}

// Momentum exchange with a free rigid body (decks/contact/rigid-impact.deck).
TEST(RigidImpact, MomentumOfParticlesAndRigidBodyIsConserved) {
  Table t = run_deck("rigid-impact.deck", "impact");
  ASSERT_GT(t.rows.size(), 2u);
  const double cx0 = 2e-3, cy0 = 0;
  auto total = [&](std::size_t i) {
    const double px = t.at(i, "momentum_x") + t.at(i, "Bodies/disc/momentum_x");
    const double py = t.at(i, "momentum_y") + t.at(i, "Bodies/disc/momentum_y");
    const double cx = cx0 + t.at(i, "Bodies/disc/displacement_x"), cy = cy0 + t.at(i, "Bodies/disc/displacement_y");
    const double L = t.at(i, "angular_momentum_z") + t.at(i, "Bodies/disc/angular_momentum_z") +
                     cx * t.at(i, "Bodies/disc/momentum_y") - cy * t.at(i, "Bodies/disc/momentum_x");
    return std::array<double, 3>{px, py, L};
  };
  const auto a = total(0);
  double dp = 0, dL = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto b = total(i);
    dp = std::max({dp, std::abs(b[0] - a[0]), std::abs(b[1] - a[1])});
    dL = std::max(dL, std::abs(b[2] - a[2]));
  }
  const std::size_t last = t.rows.size() - 1;
  const double given = t.at(last, "Bodies/disc/momentum_x");
  std::printf("[ measured ] disc took %.3f of the momentum; momentum error %.2e, angular momentum error %.2e (relative)\n",
              given / a[0], dp / std::abs(a[0]), dL / std::abs(a[2]));
  EXPECT_GT(given, 0.2 * a[0]);  // a real exchange happened
  EXPECT_GT(std::abs(t.at(last, "Bodies/disc/angular_momentum_z")), 0.0);
  EXPECT_LT(dp, 1e-10 * std::abs(a[0]));
  EXPECT_LT(dL, 1e-10 * std::abs(a[2]));
}

// The 3D companion (decks/contact/rigid-impact-3d.deck): a tilted torus spinning about two axes
// ploughs through free particles with friction. Its torque is taken about the particles'
// positions, so the total angular momentum about the origin, particles' plus the torus's
// L_c + x_c x P, is conserved as well as the momentum.
namespace {
std::array<double, 6> momenta_3d(const Table& t, std::size_t i, const std::array<double, 3>& c0) {
  const char* ax[] = {"x", "y", "z"};
  std::array<double, 3> P{}, c{}, Pb{};
  for (int d = 0; d < 3; ++d) {
    Pb[d] = t.at(i, std::string("Bodies/torus/momentum_") + ax[d]);
    P[d] = t.at(i, std::string("momentum_") + ax[d]) + Pb[d];
    c[d] = c0[d] + t.at(i, std::string("Bodies/torus/displacement_") + ax[d]);
  }
  const std::array<double, 3> cxP = {c[1] * Pb[2] - c[2] * Pb[1], c[2] * Pb[0] - c[0] * Pb[2], c[0] * Pb[1] - c[1] * Pb[0]};
  std::array<double, 6> out{};
  for (int d = 0; d < 3; ++d) {
    out[d] = P[d];
    out[3 + d] = t.at(i, std::string("angular_momentum_") + ax[d]) + t.at(i, std::string("Bodies/torus/angular_momentum_") + ax[d]) + cxP[d];
  }
  return out;
}
const std::array<double, 3> kTorusCentre = {1e-3, 0.5e-3, 5e-3};  // the deck's torus centre
}  // namespace

TEST(RigidImpact3D, MomentumOfParticlesAndTumblingTorusIsConserved) {
  Table t = run_deck("rigid-impact-3d.deck", "impact3d");
  ASSERT_GT(t.rows.size(), 100u);
  const auto a = momenta_3d(t, 0, kTorusCentre);
  const double P = std::hypot(a[0], a[1], a[2]), L = std::hypot(a[3], a[4], a[5]);
  double dp = 0, dL = 0, contacts = 0, closest = 1;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto b = momenta_3d(t, i, kTorusCentre);
    for (int d = 0; d < 3; ++d) {
      dp = std::max(dp, std::abs(b[d] - a[d]));
      dL = std::max(dL, std::abs(b[3 + d] - a[3 + d]));
    }
    contacts = std::max(contacts, t.at(i, "Contact/torus/contacts"));
    closest = std::min(closest, t.at(i, "Contact/torus/min_distance"));
  }
  const std::size_t last = t.rows.size() - 1;
  const double Lx0 = t.at(0, "Bodies/torus/angular_momentum_x"), Lx = t.at(last, "Bodies/torus/angular_momentum_x");
  const double Pz0 = t.at(0, "Bodies/torus/momentum_z"), Pz = t.at(last, "Bodies/torus/momentum_z");
  std::printf("[ measured ] up to %.0f contacts, closest %.2f R; the torus kept %.3f of its momentum_z and %.3f of its "
              "spin L_x; momentum error %.2e, angular momentum error %.2e (relative)\n",
              contacts, closest / 0.4e-3, Pz / Pz0, Lx / Lx0, dp / P, dL / L);
  EXPECT_GT(contacts, 10);
  EXPECT_GT(closest, 0.0);               // nothing went through the surface
  EXPECT_LT(Pz / Pz0, 0.9);              // a real exchange: the torus was slowed
  EXPECT_LT(std::abs(Lx / Lx0 - 1), 0.9);
  EXPECT_GT(std::abs(Lx / Lx0 - 1), 0.1);  // and its spin changed
  EXPECT_LT(dp, 1e-10 * P);
  EXPECT_LT(dL, 1e-10 * L);
}

// Flying away from the particles the torus tumbles freely: its angular momentum (world frame) is
// constant and so is its kinetic energy, sum over principal axes of (R^T L)_k^2 / (2 I_k), which the
// integration of the rotation keeps only if it turns the inertia tensor consistently.
TEST(RigidImpact3D, TorqueFreeTumblingKeepsAngularMomentumAndEnergy) {
  Table t = run_deck("rigid-impact-3d.deck", "tumble", "v0=-3m/s");
  ASSERT_GT(t.rows.size(), 100u);
  double dK = 0, dL = 0, contacts = 0;
  const double K0 = t.at(0, "Bodies/torus/kinetic_energy");
  const char* ax[] = {"x", "y", "z"};
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    dK = std::max(dK, std::abs(t.at(i, "Bodies/torus/kinetic_energy") - K0));
    for (auto a : ax) {
      const std::string c = std::string("Bodies/torus/angular_momentum_") + a;
      dL = std::max(dL, std::abs(t.at(i, c) - t.at(0, c)));
    }
    contacts = std::max(contacts, t.at(i, "Contact/torus/contacts"));
  }
  std::printf("[ measured ] torque-free: kinetic energy kept to %.2e, angular momentum to %.2e\n", dK / K0, dL);
  EXPECT_EQ(contacts, 0);
  EXPECT_EQ(dL, 0.0);  // no torque, nothing changes it
  EXPECT_LT(dK, 1e-9 * K0);
}

// The paper's Sect. 4.3 scene without adaptivity (decks/contact/torus-membrane.deck): the torus
// falls freely (leapfrog is exact for uniform gravity) until the first contact, is stopped by the
// clamped membrane and thrown back up, slower than it came (the membrane keeps some energy and the
// artificial viscosity dissipates some), then decelerates at g again.
TEST(TorusMembrane, FallsFreelyIsStoppedAndRebounds) {
  Table t = run_deck("torus-membrane.deck", "torus", "Problem/end_time=6ms Outputs/particles/interval=2ms");
  ASSERT_GT(t.rows.size(), 100u);
  const double g = 9.81, v0 = 1.0;
  double fall_error = 0, t_contact = -1, v_impact = 0, v_rebound = -1, lowest = 0;
  std::size_t i = 0;
  for (; i < t.rows.size() && t.at(i, "Contact/torus/contacts") == 0; ++i) {
    const double s = t.at(i, "time");
    fall_error = std::max(fall_error, std::abs(t.at(i, "Bodies/torus/displacement_z") - (-v0 * s - 0.5 * g * s * s)));
    v_impact = t.at(i, "Bodies/torus/velocity_z");
  }
  ASSERT_LT(i, t.rows.size()) << "the torus never touched the membrane";
  t_contact = t.at(i, "time");
  std::size_t left = 0;
  for (; i < t.rows.size(); ++i) {
    lowest = std::min(lowest, t.at(i, "Bodies/torus/displacement_z"));
    if (!left && t.at(i, "Contact/torus/contacts") == 0) left = i;
    v_rebound = std::max(v_rebound, t.at(i, "Bodies/torus/velocity_z"));
  }
  ASSERT_GT(left, 0u) << "the torus never left the membrane";
  const std::size_t last = t.rows.size() - 1;
  // From two rows after the last contact: the row where the count first reads 0 may still
  // follow a kick by the last contact force.
  ASSERT_LT(left + 2, last);
  const double a_after = (t.at(last, "Bodies/torus/velocity_z") - t.at(left + 2, "Bodies/torus/velocity_z")) /
                         (t.at(last, "time") - t.at(left + 2, "time"));
  const double gap = 2e-3 - 0.5e-3;  // the deck's gap minus the contact range: where contact begins
  std::printf("[ measured ] free fall to %.2e m of v0 t + g t^2 / 2; first contact at %.3f ms; impact %.3f m/s, "
              "rebound %.3f m/s (restitution %.3f); dent %.3f mm; deceleration after leaving %.3f m/s^2\n",
              fall_error, 1e3 * t_contact, -v_impact, v_rebound, v_rebound / -v_impact, 1e3 * (-lowest - gap), -a_after);
  EXPECT_LT(fall_error, 1e-12);
  EXPECT_GT(v_rebound, 0.3 * -v_impact);  // thrown back up,
  EXPECT_LT(v_rebound, -v_impact);         // but not faster than it came
  EXPECT_NEAR(-a_after, g, 1e-6 * g);      // flying free again
}

// decks/contact/torus-membrane-adaptive.deck, coarse (dx = 1.5 mm: two layers, 1 568 particles),
// to 4.5 ms: the impact, its splits and the rebound, side by side with the uniform run at the same
// spacing. The test adds a group for the top half of the membrane under the torus's tube (the
// footprint) and sums the refined mass (children: an eighth of the parents' mass) in it and in the
// rest of the membrane.
//   - The first children appear while the torus touches, and all of them in the footprint: the
//     contact loads the membrane before its bending does (at 1 mm and in this run alike).
//   - The energy (membrane, contact, torus, the damping's and contact's work) departs from E0 by at
//     most 5 % of E0 more than the uniform run's does. The uniform run has an SPH excursion of its
//     own (measured 12.0 %: the internal energy is not exactly the stored elastic energy while the
//     membrane deforms), the adaptive one 11.8 % (15.3 % with child_stress = copy; the margin was
//     set after seeing these); before distances were counted from each particle's surface, the
//     first splits under the torus took the energy to 3.3 E0. At 4.5 ms the adaptive run still
//     holds +6.1 % of E0 against +1.4 %: the stress the splits leave (docs/dynamic-scenes.md).
//   - The torus is thrown back up at more than 0.3 of its impact speed (measured: uniform 0.65 m/s,
//     adaptive 0.60 m/s).
TEST(TorusMembraneAdaptive, RefinesTheFootprintFirstAndKeepsTheEnergy) {
  const double dx = 1.5e-3, parent_mass = 1000 * dx * dx * dx;
  const std::string children = "mass<" + std::to_string(parent_mass / 2);
  const std::string in_footprint = "sum:mass:footprint:" + children, elsewhere = "sum:mass:membrane:" + children;
  const std::string args = "dx=1.5mm Problem/end_time=4.5ms Geometry/footprint/type=region_group "
                           "'Geometry/footprint/region=(sqrt(x^2 + y^2) - major)^2 < minor^2 && z > -thickness / 2' "
                           "'Outputs/history/reductions=" + in_footprint + " " + elsewhere + "'";
  Table t = run_deck("torus-membrane-adaptive.deck", "torus-adaptive", args);
  Table u = run_deck("torus-membrane.deck", "torus-uniform-coarse", args);
  ASSERT_GT(t.rows.size(), 100u);
  ASSERT_GT(u.rows.size(), 100u);
  std::size_t first = 0;
  while (first < t.rows.size() && t.at(first, "refinement/children_total") == 0) ++first;
  ASSERT_LT(first, t.rows.size()) << "nothing was refined";
  struct Balance {
    double worst = 0, last = 0, rebound = -1;
  };
  auto balance = [](const Table& h) {
    auto energy = [&](std::size_t i) {
      double e = 0;
      for (const char* c : {"kinetic_energy", "internal_energy", "Contact/torus/potential_energy", "Contact/torus/dissipated_energy",
                            "Conditions/damping/dissipated_energy", "Bodies/torus/kinetic_energy", "Bodies/torus/potential_energy"})
        e += h.at(i, c);
      return e;
    };
    Balance b;
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      b.worst = std::max(b.worst, std::abs(energy(i) / energy(0) - 1));
      b.rebound = std::max(b.rebound, h.at(i, "Bodies/torus/velocity_z"));
    }
    b.last = energy(h.rows.size() - 1) / energy(0) - 1;
    return b;
  };
  const Balance adaptive = balance(t), uniform = balance(u);
  std::printf("[ measured ] first children at %.3f ms: %.0f, %.3g kg of them in the footprint, %.3g kg elsewhere, "
              "%.0f contacts; %.0f children by 4.5 ms\n",
              1e3 * t.at(first, "time"), t.at(first, "refinement/children_total"), t.at(first, in_footprint),
              t.at(first, elsewhere), t.at(first, "Contact/torus/contacts"), t.at(t.rows.size() - 1, "refinement/children_total"));
  std::printf("[ measured ] energy: largest departure from E0 %.2f %% adaptive, %.2f %% uniform; at 4.5 ms %+.2f %% and "
              "%+.2f %%; rebound %.3f and %.3f m/s\n",
              100 * adaptive.worst, 100 * uniform.worst, 100 * adaptive.last, 100 * uniform.last, adaptive.rebound, uniform.rebound);
  EXPECT_GT(t.at(first, "Contact/torus/contacts"), 0);
  EXPECT_GT(t.at(first, in_footprint), 0);
  EXPECT_EQ(t.at(first, elsewhere), 0);
  EXPECT_LT(adaptive.worst, uniform.worst + 0.05);
  EXPECT_GT(adaptive.rebound, 0.3 * 1.0);  // v0 = 1 m/s
}

// The deck's coarsening at rest (at_rest = true, coarsen_ratio = 1): families merge back once every
// child is slower than rest_speed and below the refinement threshold. With the paper's tenth of the
// threshold nothing merges on this membrane (docs/dynamic-scenes.md: the splits leave a residual
// stress above it). Measured at 1.5 mm: contact 1.54-5.16 ms, 704 children, the first merge at
// 5.74 ms, 56 of the 88 families merged by 10 ms. The bound of a third of the families was set
// after seeing that; the rest are physics: nothing merges while the torus touches, merging at rest
// moves no kinetic energy, and mass is kept.
TEST(TorusMembraneAdaptive, CoarsensAtRestAfterTheTorusHasLeft) {
  Table t = run_deck("torus-membrane-adaptive.deck", "torus-at-rest",
                     "dx=1.5mm at_rest=true coarsen_ratio=1 Outputs/particles/interval=1s Outputs/meshes/interval=1s");
  ASSERT_GT(t.rows.size(), 100u);
  std::size_t last_contact = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.at(i, "Contact/torus/contacts") > 0) last_contact = i;
  ASSERT_GT(last_contact, 0u) << "the torus never touched";
  ASSERT_LT(last_contact + 1, t.rows.size()) << "the torus is still in contact at the end";
  const std::size_t end = t.rows.size() - 1;
  const double families = t.at(end, "refinement/children_total") / 8, merges = t.at(end, "coarsening/merges_total");
  double rebound = 0, e0 = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) rebound = std::max(rebound, t.at(i, "Bodies/torus/velocity_z"));
  for (const char* c : {"kinetic_energy", "internal_energy", "Bodies/torus/kinetic_energy", "Bodies/torus/potential_energy"})
    e0 += t.at(0, c);
  std::size_t first_merge = 0;
  while (first_merge < t.rows.size() && t.at(first_merge, "coarsening/merges_total") == 0) ++first_merge;
  std::printf("[ measured ] contact until %.3f ms, first merge at %.3f ms, %.0f of %.0f families merged by %.1f ms; "
              "kinetic energy change of the merges %.2e E0; rebound %.3f m/s\n",
              1e3 * t.at(last_contact, "time"), first_merge < t.rows.size() ? 1e3 * t.at(first_merge, "time") : -1.0, merges,
              families, 1e3 * t.at(end, "time"), t.at(end, "coarsening/kinetic_energy_change_total") / e0, rebound);
  EXPECT_GT(families, 0);
  EXPECT_EQ(t.at(last_contact, "coarsening/merges_total"), 0) << "families merged while the torus touched";
  EXPECT_GE(merges, families / 3);
  EXPECT_LT(std::abs(t.at(end, "coarsening/kinetic_energy_change_total")), 1e-3 * e0);
  EXPECT_NEAR(t.at(end, "mass"), t.at(0, "mass"), 1e-12 * t.at(0, "mass"));
  EXPECT_GT(rebound, 0.3 * 1.0);  // v0 = 1 m/s
}

// The adaptive runs on the 1.5 mm lattice (children at 0.75 mm) against the uniform lattice at the
// children's spacing, to 6 ms (the torus has left by 5.2 ms). Measured: uniform 0.75 mm 0.692 m/s,
// dent 0.806 mm; the deck as it is 0.615 m/s (-11 %) and 0.920 mm (+14 %), further from it than
// the uniform 1.5 mm lattice (0.652, 0.865): its splits come under load and its clamp stays coarse
// (docs/dynamic-scenes.md, "What limits the adaptive run"). Split early (refine_stress = 0.02 MPa)
// with the clamp refined as well: 0.667 m/s (-3.6 %) and 0.839 mm (+4.1 %). The tolerances, 15 % /
// 20 % for the deck and 6 % for the early split, were set after seeing these figures: they hold
// what the adaptive runs reach today, so that a change that makes them worse fails.
TEST(TorusMembraneAdaptive, ReboundAndDentAgainstTheLatticeOfTheChildren) {
  const std::string common = "Problem/end_time=6ms Outputs/particles/interval=1s Outputs/meshes/interval=1s";
  auto rebound_and_dent = [](const Table& h) {
    double rebound = 0, lowest = 0;
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      rebound = std::max(rebound, h.at(i, "Bodies/torus/velocity_z"));
      lowest = std::min(lowest, h.at(i, "Bodies/torus/displacement_z"));
    }
    return std::pair<double, double>{rebound, -lowest - 1.5e-3};  // the deck's gap: contact begins 1.5 mm down
  };
  const auto [fine_v, fine_dent] = rebound_and_dent(run_deck("torus-membrane.deck", "torus-fine", "dx=0.75mm " + common));
  const auto [deck_v, deck_dent] = rebound_and_dent(run_deck("torus-membrane-adaptive.deck", "torus-adaptive-6ms", "dx=1.5mm " + common));
  const auto [early_v, early_dent] = rebound_and_dent(run_deck(
      "torus-membrane-adaptive.deck", "torus-early", "dx=1.5mm refine_stress=0.02MPa Refinement/refine_imposed=true " + common));
  std::printf("[ measured ] rebound and dent: uniform 0.75 mm %.3f m/s, %.3f mm; adaptive %.3f m/s (%+.1f %%), %.3f mm "
              "(%+.1f %%); split early with the clamp %.3f m/s (%+.1f %%), %.3f mm (%+.1f %%)\n",
              fine_v, 1e3 * fine_dent, deck_v, 100 * (deck_v / fine_v - 1), 1e3 * deck_dent, 100 * (deck_dent / fine_dent - 1),
              early_v, 100 * (early_v / fine_v - 1), 1e3 * early_dent, 100 * (early_dent / fine_dent - 1));
  EXPECT_NEAR(deck_v / fine_v, 1.0, 0.15);
  EXPECT_NEAR(deck_dent / fine_dent, 1.0, 0.20);
  EXPECT_NEAR(early_v / fine_v, 1.0, 0.06);
  EXPECT_NEAR(early_dent / fine_dent, 1.0, 0.06);
}

// The same block pressed into the floor (its bottom layer 0.3 dx from it, inside R = dx / 2) and
// split whole at the end of the first step. With reference_spacing each particle's distance counts
// from its own surface, so the 4 children under each bottom particle have their parent's surface
// and together their parent's force: 36 psi (1 - 0.6)^4 = 9.216 N before and after the split. With
// R scaled by the size instead (no reference_spacing), the children sit at 0.05 dx, a fifth of
// their R, and push 16 times as hard (measured: 9.21 N -> 147 N, the contact energy x 16).
TEST(SplitInContact, ReferenceSpacingKeepsTheContactForce) {
  Table t = run_deck("split-on-floor.deck", "split-contact",
                     "gap=-0.2mm Contact/floor/psi=10N Contact/floor/reference_spacing=1mm Problem/end_time=1us");
  ASSERT_GT(t.rows.size(), 3u);
  ASSERT_EQ(t.at(1, "particles"), 8 * 144);  // split at the end of the first step
  const double expected = 36 * 10.0 * std::pow(1 - 0.3 / 0.5, 4);
  const double before = -t.at(1, "Bodies/floor/force_z"), after = -t.at(2, "Bodies/floor/force_z");
  const double energy_before = t.at(1, "Contact/floor/potential_energy"), energy_after = t.at(2, "Contact/floor/potential_energy");
  std::printf("[ measured ] force %.5f N before the split, %.5f N after (%.2e), contact energy %.3e J -> %.3e J (%.2e); "
              "expected %.5f N\n", before, after, after / before - 1, energy_before, energy_after,
              energy_after / energy_before - 1, expected);
  // One step of the block's own motion changes the force by 0.05-0.1 % (measured without the split).
  EXPECT_NEAR(before / expected, 1.0, 2e-3);
  EXPECT_NEAR(after / before, 1.0, 5e-3);
  EXPECT_NEAR(energy_after / energy_before, 1.0, 5e-3);
  EXPECT_EQ(t.at(2, "Contact/floor/contacts"), 4 * 36);
}

// A block at rest just outside the floor's range, split whole at the first step
// (decks/contact/split-on-floor.deck). With reference_mass each child has the spring of its own
// size: its children stay outside their range, nothing moves, and the spring's step halves with
// the spacing. One spring for all puts the 144 bottom children inside R (measured without
// reference_mass: 144 contacts, kinetic energy 0.24 J, the step down to 0.12 of the parents').
TEST(SplitOnFloor, ChildrenGetTheSpringOfTheirSize) {
  Table t = run_deck("split-on-floor.deck", "split");
  ASSERT_GT(t.rows.size(), 5u);
  const std::size_t last = t.rows.size() - 1;
  ASSERT_EQ(t.at(0, "particles"), 144);
  ASSERT_EQ(t.at(1, "particles"), 8 * 144);  // split at the end of the first step
  ASSERT_EQ(t.at(last, "particles"), 8 * 144);
  double contacts = 0, kinetic = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    contacts = std::max(contacts, t.at(i, "Contact/floor/contacts"));
    kinetic = std::max(kinetic, t.at(i, "kinetic_energy"));
  }
  const double ratio = t.at(2, "dt") / t.at(1, "dt");  // the last step is cut to end_time
  std::printf("[ measured ] contacts %.0f, largest kinetic energy %.2e J, step after / before the split %.6f\n",
              contacts, kinetic, ratio);
  EXPECT_EQ(contacts, 0);
  // At rest on the lattice of half the spacing with the same h / spacing: only round-off moves it.
  EXPECT_LT(kinetic, 1e-15);
  EXPECT_NEAR(ratio, 0.5, 1e-9);  // k / m of a spring a times as large goes as a^-2
}
