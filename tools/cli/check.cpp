// adaptsph check DECK [overrides]: validate the deck, set it up and evaluate the forces once, and
// warn when its time step will make the run very long.
#include "cli.hpp"
#include "estimate.hpp"

#include <adaptsph/simulation.hpp>

#include <cstdio>
#include <iostream>

namespace adaptsph::cli {

namespace {

// Over either, check warns. 1e10 particle-steps take about 1.5 h on one core in 2D and 5 h in 3D
// at the rates the benchmark measures (README, "Benchmark": 1.9e6 and 5.7e5 particle-steps per
// second per core, SPH scheme and an elastic-plastic material). A million steps is long at any
// size and mostly means a step far below what the physics needs.
constexpr double kManySteps = 1e6;
constexpr double kManyParticleSteps = 1e10;
constexpr double kRate2D = 1.9e6, kRate3D = 5.7e5;

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string hours(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, seconds < 3600 ? "%.0f min" : "%.1f h", seconds < 3600 ? seconds / 60 : seconds / 3600);
  return buf;
}

int check(const Invocation& call) {
  auto plan = plan_from(call);
  const std::string ok_line = call.args[0] + ": ok (" + std::to_string(plan->modules.size()) + " modules, " +
                              std::to_string(plan->settings.dimension) + "D)";
  RunEstimate e;
  try {
    e = estimate_run(*plan);
  } catch (const RunError& stopped) {
    std::cout << ok_line << std::endl;
    Diagnostics d;
    d.warning(SourceLocation{}, std::string("cannot estimate the run's length: ") + stopped.what());
    std::cerr << d.format();
    return ok;
  }
  std::cout << ok_line << '\n';
  std::cout << "estimate: " << e.particles << " particles, first time step " << g(e.first_dt) << " s ("
            << e.limiter << "), " << g(e.steps) << " steps to " << (e.step_limited ? "Problem/max_steps" : "t = " + g(e.end_time) + " s")
            << ", " << g(e.particle_steps) << " particle-steps" << std::endl;
  if (e.steps <= kManySteps && e.particle_steps <= kManyParticleSteps) return ok;
  Diagnostics d;
  Diagnostic& w = d.warning(SourceLocation{}, "the run will be very long: about " + g(e.steps) + " time steps and " +
                                                  g(e.particle_steps) + " particle-steps (check warns above " +
                                                  g(kManySteps) + " steps or " + g(kManyParticleSteps) +
                                                  " particle-steps)");
  w.notes.push_back("the first time step is " + g(e.first_dt) + " s, limited by " + e.limiter +
                    (e.detail.empty() ? "" : ": " + e.detail));
  if (e.limiter == "the SPH scheme (CFL)")
    w.notes.push_back("the CFL step is cfl h / (c + |v| + ...): a finer spacing or a stiffer material makes it smaller, "
                      "and a Poisson's ratio near 0.5 makes the bulk modulus, and with it c, grow without bound");
  if (e.sph) {
    const double rate = plan->settings.dimension == 2 ? kRate2D : kRate3D;
    w.notes.push_back("at the " + g(rate) + " particle-steps per second per core the benchmark measures in " +
                      std::to_string(plan->settings.dimension) + "D (README, Benchmark), about " +
                      hours(e.particle_steps / rate) + " on one core");
  }
  w.notes.push_back("estimated as end_time / the first time step, on the initial state after one force evaluation");
  std::cerr << d.format();
  return ok;
}

}  // namespace

Command check_command() {
  return {"check",
          "  check DECK [Block/sub/key=value ...]  validate, estimate the run's length; exit 0 when the deck is good,\n"
          "                                        1 otherwise\n",
          nullptr, check};
}

}  // namespace adaptsph::cli
