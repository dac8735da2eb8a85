// Verification against analytic references. Each test runs a deck from
// decks/verification/ through the adaptsph executable, the way a user does (`adaptsph run DECK
// Problem/output_directory=... [resolution overrides]`), reads what the run wrote (history CSV,
// VTK .vtp files) and compares it with the analytic value; the tolerance and the assumptions are
// stated in each test.
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kDecks = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/verification/";

using adaptsph::testing::DeckRun;
using adaptsph::testing::read_csv;
using adaptsph::testing::Table;
using RunResult = DeckRun;

/// adaptsph run decks/verification/DECK Problem/output_directory=<temp> ARGS, as a user runs it.
DeckRun run_deck(const std::string& deck, const std::string& tag, const std::string& args = "") {
  return adaptsph::testing::run_deck(kDecks + deck, "physics-" + tag, args);
}

/// The (time, file) entries of a .pvd collection.
std::vector<std::pair<double, std::string>> pvd_entries(const fs::path& pvd) {
  std::ifstream in(pvd);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::pair<double, std::string>> e;
  const std::regex ds(R"re(timestep="([^"]+)"[^>]*file="([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ds); it != std::sregex_iterator(); ++it)
    e.emplace_back(std::stod((*it)[1]), (*it)[2]);
  return e;
}

/// Least-squares slope of y(x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

// ---- a. elastic wave front speed ----

namespace {

/// Position of the step front on the line y = y0 in one .vtp file: the frontmost point where the
/// x velocity, averaged over the particle rows within one spacing of the line, rises through
/// `level`, interpolated linearly between particle columns.
double front_position(const fs::path& vtp, double y0, double dx, double level) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(vtp.c_str());
  reader->Update();
  vtkPolyData* data = reader->GetOutput();
  vtkDataArray* v = data->GetPointData()->GetArray("velocity");
  if (!v || data->GetNumberOfPoints() == 0) {
    ADD_FAILURE() << vtp << " has no velocity";
    return NAN;
  }
  std::map<long, std::pair<double, int>> columns;  // column index -> (sum of v_x, count)
  std::map<long, double> column_x;
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    double x[3];
    data->GetPoint(i, x);
    if (std::fabs(x[1] - y0) > dx) continue;
    long c = std::lround(x[0] / dx - 0.5);
    columns[c].first += v->GetComponent(i, 0);
    columns[c].second += 1;
    column_x[c] += x[0];
  }
  std::vector<double> xs, vs;
  for (const auto& [c, s] : columns) {
    xs.push_back(column_x[c] / s.second);
    vs.push_back(s.first / s.second);
  }
  for (std::size_t k = vs.size() - 1; k > 0; --k)
    if (vs[k - 1] >= level && vs[k] < level)
      return xs[k - 1] + (level - vs[k - 1]) * (xs[k] - xs[k - 1]) / (vs[k] - vs[k - 1]);
  ADD_FAILURE() << "no front in " << vtp;
  return NAN;
}

/// Front speed: least-squares slope of the front position over the output times t >= t_from.
double front_speed(const fs::path& out, double y0, double dx, double level, double t_from) {
  std::vector<double> t, x;
  for (const auto& [time, file] : pvd_entries(out / "particles.pvd")) {
    if (time < t_from) continue;
    t.push_back(time);
    x.push_back(front_position(out / file, y0, dx, level));
  }
  EXPECT_GE(t.size(), 4u);
  return slope(t, x);
}

}  // namespace

// A plane step in uniaxial strain travels at the P-wave speed c_p = sqrt((K + 4G/3) / rho0); the
// particle velocity behind it is the piston's v0, so the front is where v_x = v0 / 2. Assumptions
// (see the deck): on the centre line of the 60 mm wide block the waves from the corners of the pushed
// end stay > 10 mm behind the front up to t = 8 us, so the front is in uniaxial strain; it is
// fitted over t = 3..8 us, after it has formed. Tolerance 3 % at both resolutions, and the finer one
// must be at least as close. What is left is understood: the kernel gradient's first moment on the
// lattice (0.9906 for wendland_c4, h = 1.5 dx: c -0.5 %) and the dispersion of the discrete scheme,
// which makes the half-amplitude point of the step lag by ~ (h^2 c t)^(1/3) (speed -0.6 % at
// dx = 0.5 mm, -0.4 % at 0.25 mm).
TEST(PWave, FrontTravelsAtTheUniaxialStrainWaveSpeed) {
  const double E = 200e9, nu = 0.3, rho0 = 7800, H = 60e-3, v0 = 1.0;
  const double c_p = std::sqrt(E * (1 - nu) / (rho0 * (1 + nu) * (1 - 2 * nu)));  // 5875 m/s
  std::vector<double> error;
  for (double dx : {0.5e-3, 0.25e-3}) {
    std::string tag = "pwave-" + std::to_string(std::lround(dx * 1e6)) + "um";
    RunResult r = run_deck("elastic-wave.deck", tag, "dx=" + std::to_string(dx * 1e3) + "mm");
    ASSERT_EQ(r.status, 0) << r.log;
    const double c = front_speed(r.out, H / 2, dx, 0.5 * v0, 3e-6);
    error.push_back(c / c_p - 1);
    std::printf("[ p-wave   ] dx = %.2f mm: front speed %.1f m/s, c_p = %.1f m/s (%+.2f %%)\n", dx * 1e3, c, c_p,
                100 * error.back());
    EXPECT_NEAR(c / c_p, 1.0, 0.03) << "dx = " << dx;
    fs::remove_all(r.out);
  }
  EXPECT_LE(std::fabs(error[1]), std::fabs(error[0])) << "the finer resolution is not closer to c_p";
}

// ---- d. conservation in a free spinning and translating body ----

// No external force: linear momentum is conserved to round-off (pair forces are equal and opposite);
// angular momentum to 1e-10 relative (the deviatoric pair forces are not exactly central, but the
// body barely strains in rigid motion: the corrected velocity gradient is exact for it). Energy:
// kinetic + internal (sum m e, e from sigma : L / rho) changes only by the leapfrog's time
// discretisation and by the mismatch between the corrected velocity gradient in the stress power and
// the uncorrected kernel gradient in the momentum equation; measured 1.4e-10 of the initial kinetic
// energy over 1000 steps, tolerance 1e-8.
TEST(SpinningBody, ConservesMomentumAngularMomentumAndEnergyOver1000Steps) {
  RunResult r = run_deck("spinning-body.deck", "spin", "Problem/max_steps=1000");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  ASSERT_GT(h.rows.size(), 2u);
  std::vector<double> step = h.column("step"), px = h.column("momentum_x"), py = h.column("momentum_y"),
                      lz = h.column("angular_momentum_z"), ke = h.column("kinetic_energy"),
                      ie = h.column("internal_energy");
  EXPECT_EQ(step.back(), 1000);
  const double p0 = std::hypot(px[0], py[0]);
  double dp = 0, dl = 0, de = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    dp = std::max(dp, std::hypot(px[i] - px[0], py[i] - py[0]) / p0);
    dl = std::max(dl, std::fabs(lz[i] - lz[0]) / std::fabs(lz[0]));
    de = std::max(de, std::fabs(ke[i] + ie[i] - ke[0] - ie[0]) / ke[0]);
  }
  std::printf("[ spin     ] max relative change over 1000 steps: momentum %.2e, angular momentum %.2e, "
              "energy %.2e\n", dp, dl, de);
  EXPECT_LT(dp, 1e-10);
  EXPECT_LT(dl, 1e-10);
  EXPECT_LT(de, 1e-8);
  fs::remove_all(r.out);
}

// The same plate stretching freely (v = 500/s (x - x_c), no spin) for 12 us, past 0.9 of its kinetic
// energy turned into internal energy and back: with momentum_correction the pair forces do exactly
// the work sigma : L, so kinetic + internal energy changes only by the time integration. The stress
// power is integrated as the trapezoid of the stress at the start and at the end of the step, as the
// leapfrog's two kicks do the work, which makes it second order: measured 4.7e-4 at cfl 0.3 and
// 5.3e-5 at 0.1 (ratio 8.9). All of it at the end-of-step stress was first order: 0.49 and 0.16
// (ratio 3.0). Tolerances: 2e-3 at cfl 0.3, and a ratio above 6 (order 1.6) for the order.
TEST(StretchingBody, EnergyIsConservedToSecondOrderInTheStep) {
  double error[2];
  const char* cfl[2] = {"0.3", "0.1"};
  for (int k = 0; k < 2; ++k) {
    RunResult r = run_deck("spinning-body.deck", std::string("stretch") + cfl[k],
                           std::string("'Conditions/spin/velocity=10 * omega * (x - W/2), 10 * omega * (y - H/2)' "
                                       "SPH/momentum_correction=true Problem/end_time=12us SPH/cfl=") + cfl[k]);
    ASSERT_EQ(r.status, 0) << r.log;
    Table h = read_csv(r.out / "history.csv");
    const std::vector<double> ke = h.column("kinetic_energy"), ie = h.column("internal_energy");
    double worst = 0, converted = 0;
    for (std::size_t i = 0; i < ke.size(); ++i) {
      worst = std::max(worst, std::fabs((ke[i] + ie[i]) / (ke[0] + ie[0]) - 1));
      converted = std::max(converted, ie[i] / ke[0]);
    }
    error[k] = worst;
    std::printf("[ stretch  ] cfl %s: %zu rows, largest |E / E0 - 1| %.3e, up to %.2f of E0 internal\n", cfl[k], ke.size(),
                worst, converted);
    EXPECT_GT(converted, 0.5);  // the energy really went through the stress
    fs::remove_all(r.out);
  }
  EXPECT_LT(error[0], 2e-3);
  EXPECT_GT(error[0] / error[1], 6.0);
}

// The pair loops evaluate each pair once and add it to both particles; each thread adds what it
// gives particles past its block of rows after the loop. So one and two threads sum in another
// order: the runs agree to round-off, not bit for bit, and both keep momentum and angular
// momentum. 0.2 mm spacing: 5000 particles, above the size from which loops run threaded.
TEST(SpinningBody, OneAndTwoThreadsAgreeToRoundOff) {
  std::vector<Table> runs;
  for (const char* threads : {"1", "2"}) {
    ::setenv("OMP_NUM_THREADS", threads, 1);
    RunResult r = run_deck("spinning-body.deck", std::string("threads") + threads,
                           "Geometry/plate/spacing=0.2mm Problem/max_steps=100");
    ::unsetenv("OMP_NUM_THREADS");
    ASSERT_EQ(r.status, 0) << r.log;
    runs.push_back(read_csv(r.out / "history.csv"));
    fs::remove_all(r.out);
  }
  ASSERT_EQ(runs[0].rows.size(), runs[1].rows.size());
  const double p0 = std::hypot(runs[0].at(0, "momentum_x"), runs[0].at(0, "momentum_y"));
  const double l0 = std::fabs(runs[0].at(0, "angular_momentum_z")), e0 = runs[0].at(0, "kinetic_energy");
  double dp = 0, dl = 0, de = 0, drift = 0;
  for (std::size_t i = 0; i < runs[0].rows.size(); ++i) {
    dp = std::max(dp, std::hypot(runs[1].at(i, "momentum_x") - runs[0].at(i, "momentum_x"),
                                 runs[1].at(i, "momentum_y") - runs[0].at(i, "momentum_y")) / p0);
    dl = std::max(dl, std::fabs(runs[1].at(i, "angular_momentum_z") - runs[0].at(i, "angular_momentum_z")) / l0);
    de = std::max(de, std::fabs(runs[1].at(i, "kinetic_energy") - runs[0].at(i, "kinetic_energy")) / e0);
    drift = std::max(drift, std::hypot(runs[1].at(i, "momentum_x") - runs[1].at(0, "momentum_x"),
                                       runs[1].at(i, "momentum_y") - runs[1].at(0, "momentum_y")) / p0);
  }
  std::printf("[ threads  ] 1 against 2 threads over 100 steps: momentum %.2e, angular momentum %.2e, kinetic "
              "energy %.2e; momentum drift with 2 threads %.2e\n", dp, dl, de, drift);
  // Round-off of sums over ~20 neighbours, grown over 100 steps: far below 1e-10.
  EXPECT_LT(dp, 1e-10);
  EXPECT_LT(dl, 1e-10);
  EXPECT_LT(de, 1e-10);
  EXPECT_LT(drift, 1e-10);
}

namespace {

// The first step of the free spinning plate is limited by the CFL condition alone (no stress, so no
// acceleration yet): dt = cfl * h / (c + max |v|), where c must be the longitudinal wave speed
// sqrt((K + 4G/3) / rho), not the bulk sound speed sqrt(K / rho) of the equation of state.
TEST(TimeStep, FirstStepFollowsTheLongitudinalWaveSpeed) {
  RunResult r = run_deck("spinning-body.deck", "dt", "Problem/max_steps=2");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  std::vector<double> dt = h.column("dt"), step = h.column("step");
  ASSERT_GE(dt.size(), 2u);
  ASSERT_EQ(step[1], 1);
  // The deck: 20 mm x 10 mm, spacing 0.5 mm (cell centres), h = 1.2 spacing, v = (vx - w (y - H/2),
  // w (x - W/2)) with vx = 2 m/s, w = 50 rad/s; aluminium E = 70 GPa, nu = 0.33, rho = 2700.
  const double E = 70e9, nu = 0.33, rho = 2700, K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double c_p = std::sqrt((K + 4 * G / 3) / rho), c_bulk = std::sqrt(K / rho);
  double vmax = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j) {
      double x = (i + 0.5) * 0.5e-3, y = (j + 0.5) * 0.5e-3;
      vmax = std::max(vmax, std::hypot(2.0 - 50.0 * (y - 5e-3), 50.0 * (x - 10e-3)));
    }
  const double hsm = 1.2 * 0.5e-3, cfl = 0.3;
  EXPECT_NEAR(dt[1], cfl * hsm / (c_p + vmax), 1e-9 * dt[1]);
  EXPECT_LT(dt[1], 0.9 * cfl * hsm / (c_bulk + vmax)) << "the bulk sound speed would allow a longer, unstable step";
  fs::remove_all(r.out);
}

// The dissipation limits the step too (docs/solid-mechanics.md, the time step): the artificial viscosity
// adds 0.6 (alpha c + beta max_j mu_ij) to the signal speed, and the hourglass viscosity zeta c h is a
// diffusion, dt <= cfl h / (4.5 zeta c). In rigid motion no pair approaches (mu = 0) and no velocity
// difference is unexplained, so the first step is the formula with the wave speed alone; without these
// terms it would be cfl h / (c + max |v|).
TEST(TimeStep, FirstStepCountsArtificialViscosityAndHourglassControl) {
  const double E = 70e9, nu = 0.33, rho = 2700, K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double c_p = std::sqrt((K + 4 * G / 3) / rho), hsm = 1.2 * 0.5e-3, cfl = 0.3;
  double vmax = 0;  // the spinning plate of the test above
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j)
      vmax = std::max(vmax, std::hypot(2.0 - 50.0 * ((j + 0.5) * 0.5e-3 - 5e-3), 50.0 * ((i + 0.5) * 0.5e-3 - 10e-3)));
  const struct {
    std::string args;
    double dt;
  } cases[] = {{"SPH/viscosity_alpha=1 SPH/viscosity_beta=2", cfl * hsm / (c_p + 0.6 * c_p + vmax)},
               {"SPH/hourglass_control=1", cfl * hsm / (4.5 * c_p)}};
  for (const auto& c : cases) {
    RunResult r = run_deck("spinning-body.deck", "dt-dissipation", "Problem/max_steps=2 " + c.args);
    ASSERT_EQ(r.status, 0) << r.log;
    Table h = read_csv(r.out / "history.csv");
    std::vector<double> dt = h.column("dt");
    ASSERT_GE(dt.size(), 2u);
    EXPECT_NEAR(dt[1], c.dt, 1e-9 * c.dt) << c.args;
    fs::remove_all(r.out);
  }
}

}  // namespace

namespace {

// Uniaxial tension of an elastic-perfectly plastic strip (strength/von_mises), 2D plane strain with
// free lateral edges. The stress is the mean sigma_xx = -p + S_xx of the particles in the middle of
// the gauge (region group 'centre'), the strain the grip displacement over the gauge length.
// References: elastic slope E / (1 - nu^2) (plane strain, sigma_yy = 0), within 3 %; plateau
// 2 sigma_y / sqrt(3) (plane strain, plastically incompressible, sigma_zz = sigma_xx / 2), within 2 %,
// measured between 2 and 4 yield strains, before the centre is constrained by necking. The grip force
// is not used: the kernel sums carry less force next to the free edges (about 3.5 % here). At
// dx = 1 mm the strip holds the plateau to beyond 4 yield strains; at dx = 0.5 mm its slope is closer
// (-0.2 %) but it fractures numerically at about 3.8 yield strains (without adaptivity, as in the
// paper's Sect. 4.1), so the plateau window is checked at the coarser resolution.
TEST(PlasticTension, ElasticSlopeAndPlateauInTheGauge) {
  RunResult r = run_deck("tension-plastic.deck", "tension", "dx=1mm Problem/end_time=0.2ms");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  std::vector<double> sxx = h.column("mean:stress_xx:centre"), p = h.column("mean:pressure:centre"),
                      u = h.column("Conditions/pull/displacement_x");
  ASSERT_GT(sxx.size(), 10u);
  const double E = 200e9, nu = 0.3, sigma_y = 200e6, L = 0.06;
  const double modulus = E / (1 - nu * nu), plateau = 2 * sigma_y / std::sqrt(3.0);
  const double yield_strain = 1.125 * sigma_y / modulus;  // first yield at sigma_y / sqrt(1 - nu + nu^2)
  double sum_se = 0, sum_ee = 0;
  int elastic = 0, plastic = 0;
  for (std::size_t i = 0; i < sxx.size(); ++i) {
    const double strain = u[i] / L, stress = sxx[i] - p[i];
    if (strain > 0.1 * yield_strain && strain < 0.8 * yield_strain) {
      sum_se += stress * strain;
      sum_ee += strain * strain;
      ++elastic;
    }
    if (strain > 2 * yield_strain && strain < 4 * yield_strain) {
      EXPECT_NEAR(stress / plateau, 1.0, 0.02) << "strain " << strain;
      ++plastic;
    }
  }
  ASSERT_GE(elastic, 3);
  ASSERT_GE(plastic, 3);
  const double slope = sum_se / sum_ee;  // least squares through the origin
  std::printf("[ tension  ] elastic slope %.1f GPa (reference %.1f), %d plateau samples\n", slope / 1e9,
              modulus / 1e9, plastic);
  EXPECT_NEAR(slope / modulus, 1.0, 0.03);
  fs::remove_all(r.out);
}

// ---- 9b. oscillating plate (Gray, Monaghan & Swift 2001) ----

// Times at which the tip's vertical displacement from its start changes sign, linearly interpolated.
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> out;
  for (std::size_t i = 2; i < y.size(); ++i) {
    const double a = y[i - 1] - y[0], b = y[i] - y[0];
    if (a * b < 0) out.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
  }
  return out;
}

// The clamped plate started in its first bending mode. Reference: the Timoshenko-beam period
// 0.2565 s (plane strain, shear coefficient 5/6, rotary inertia; Euler-Bernoulli gives 0.2540 s),
// tolerance 5 %. At n = 12 particles through the thickness the measured period is 0.2658 s
// (+3.6 %; the deck's header has the convergence table). Half a period is enough: the first zero
// crossing of the tip displacement is at T / 2, so the run stops at 0.17 s.
TEST(PlateOscillation, PeriodMatchesTheTimoshenkoBeamAt12ParticlesThroughTheThickness) {
  RunResult r = run_deck("plate-oscillation.deck", "plate12", "n=12 Problem/end_time=0.17s Outputs/particles/interval=1s");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  std::vector<double> zc = zero_crossings(h.column("time"), h.column("mean:position_y:tip"));
  ASSERT_GE(zc.size(), 1u) << "the tip did not come back";
  const double period = 2.0 * zc[0], reference = 0.2565;
  std::printf("[ measured ] period %.4f s, Timoshenko %.4f s (%+.2f %%)\n", period, reference,
              100.0 * (period / reference - 1.0));
  EXPECT_NEAR(period / reference, 1.0, 0.05);
  fs::remove_all(r.out);
}

// With [SPH] momentum_correction the pair forces do exactly the work sigma : L of the corrected
// velocity gradient. Without it this run (n = 8, no hourglass control) blew up near the surfaces at
// t ~ 0.05 s; with it, it runs. Kinetic + internal energy still rises by 12 % in 0.17 s: the stress
// power sigma_(n+1) : L_(n+1/2) over-counts by (1/2) d(sigma) : d(eps) each step, a first-order
// error in dt that the unresolved hourglass noise makes large (with hourglass_control = 0.3 it is
// below 1 %). Tolerance 20 %, so a return of the instability fails.
TEST(PlateOscillation, CorrectedMomentumIsStableAndConservesEnergy) {
  RunResult r = run_deck("plate-oscillation.deck", "plate8",
                         "n=8 SPH/hourglass_control=0 Problem/end_time=0.17s Outputs/particles/interval=1s");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  std::vector<double> ke = h.column("kinetic_energy"), ie = h.column("internal_energy");
  ASSERT_GT(ke.size(), 10u);
  double de = 0;
  for (std::size_t i = 0; i < ke.size(); ++i) de = std::max(de, std::fabs(ke[i] + ie[i] - ke[0] - ie[0]) / ke[0]);
  std::printf("[ measured ] largest relative change of kinetic + internal energy %.2e\n", de);
  EXPECT_LT(de, 0.2);
  fs::remove_all(r.out);
}

// Strong hourglass control at the default cfl: its viscosity zeta c h is a diffusion whose limit is
// below the sound speed's step at zeta = 1. Before the step counted it, this run (n = 8, zeta = 1)
// blew up at step 472 (t = 5.5 ms, non-finite velocity); now the diffusive limit holds it. Its heat
// goes into the internal energy, so kinetic + internal energy is kept: measured rise 3.6e-4 to
// t = 20 ms, 1e-2 allowed.
TEST(PlateOscillation, StrongHourglassControlIsStableAtTheDefaultStep) {
  RunResult r = run_deck("plate-oscillation.deck", "plate-hourglass",
                         "n=8 SPH/hourglass_control=1 Problem/end_time=0.02s Outputs/particles/interval=1s");
  ASSERT_EQ(r.status, 0) << r.log;
  Table h = read_csv(r.out / "history.csv");
  std::vector<double> ke = h.column("kinetic_energy"), ie = h.column("internal_energy");
  ASSERT_GT(ke.size(), 10u);
  double de = 0;
  for (std::size_t i = 0; i < ke.size(); ++i) de = std::max(de, (ke[i] + ie[i] - ke[0] - ie[0]) / ke[0]);
  std::printf("[ measured ] largest relative rise of kinetic + internal energy %.2e\n", de);
  EXPECT_LT(de, 1e-2);
  fs::remove_all(r.out);
}

}  // namespace
