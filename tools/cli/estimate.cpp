#include "estimate.hpp"

#include <adaptsph/simulation.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

namespace adaptsph::cli {

namespace {

namespace fs = std::filesystem;

/// Thrown by the observer to end run() once its first step is chosen.
struct FirstStepTaken {};

/// A fresh directory under the system's temporary directory.
fs::path scratch_directory() {
  std::string pattern = (fs::temp_directory_path() / "adaptsph-check-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw RunError("cannot create a scratch directory in " + fs::temp_directory_path().string());
  return pattern;
}

std::string number(double v, const char* unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %s", v, unit);
  return buf;
}

/// The largest sound speed and where, and which modules set it: the usual reason the SPH scheme's
/// CFL step is small (a bulk modulus that grows without bound as Poisson's ratio nears 0.5).
std::string sound_speed_detail(const Plan& plan, const Simulation& sim) {
  const Particles& p = sim.particles;
  if (!p.has_field("sound_speed") || p.size() == 0) return {};
  const double* c = p.field("sound_speed").data.data();
  std::size_t fastest = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (c[i] > c[fastest]) fastest = i;
  std::string writers;
  for (const auto& m : plan.modules)
    for (const auto& use : m.declaration.stages())
      for (const auto& field : use.writes)
        if (field == "sound_speed" && writers.find(m.label()) == std::string::npos)
          writers += (writers.empty() ? "" : ", ") + m.label();
  const auto g = static_cast<std::size_t>(p.group[fastest]);
  std::string out = "the sound speed is up to " + number(c[fastest], "m/s");
  if (g < p.group_names().size()) out += " (group '" + p.group_names()[g] + "')";
  if (!writers.empty()) out += ", set by " + writers;
  return out;
}

}  // namespace

RunEstimate estimate_run(Plan& plan) {
  RunEstimate e;
  e.end_time = plan.settings.end_time;
  bool chosen = false;
  auto observe = [&](Stage stage, const Simulation& sim) {
    if (stage == Stage::output && sim.step == 0) {
      // The state the first step is chosen on, and the limiter as run() names it.
      e.particles = sim.particles.size();
      e.sph = sim.particles.has_field("sound_speed");
      const TimeStepLimit limit = time_step_limit(plan, sim);
      e.limiter = limit.limiter;
      e.detail = limit.by_sph_scheme ? sound_speed_detail(plan, sim) : std::string();
    }
    if (stage == Stage::predict) {
      e.first_dt = sim.dt;  // run() set it before this stage
      chosen = true;
      throw FirstStepTaken{};
    }
  };
  const fs::path output = plan.settings.output_directory, scratch = scratch_directory();
  plan.settings.output_directory = scratch;
  auto restore = [&] {
    std::error_code ec;
    fs::remove_all(scratch, ec);
    plan.settings.output_directory = output;
  };
  std::ostringstream log;  // the run's own log is not what check reports
  try {
    run(plan, log, observe);
  } catch (const FirstStepTaken&) {
  } catch (...) {
    restore();
    throw;
  }
  restore();
  if (!chosen) return e;  // the end time is 0: no step at all
  e.steps = e.first_dt > 0.0 ? std::ceil(e.end_time / e.first_dt * (1.0 - 1e-12)) : 0.0;
  if (plan.settings.max_steps > 0 && e.steps > static_cast<double>(plan.settings.max_steps)) {
    e.steps = static_cast<double>(plan.settings.max_steps);
    e.step_limited = true;
  }
  e.particle_steps = e.steps * static_cast<double>(e.particles);
  return e;
}

}  // namespace adaptsph::cli
