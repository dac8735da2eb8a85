// run(): a plan from its set-up to its end time, step by step, and the checks that stop a run
// that has gone unstable.
#include <adaptsph/checkpoint.hpp>
#include <adaptsph/fingerprint.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/setup.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <utility>

namespace adaptsph {

namespace fs = std::filesystem;

namespace {

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "request_stop is called from signal handlers");

// Times and steps in diagnoses: std::to_string would print a 1e-8 s step as 0.000000.
std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

// |v|^2 of particle i.
double speed2(const FieldArray& v, std::size_t i) {
  double s2 = 0.0;
  for (int k = 0; k < v.components; ++k) s2 += v.at(i)[k] * v.at(i)[k];
  return s2;
}

// The fastest signal at the start: |v| + c of any particle (c where a material gives it).
double fastest_signal(const Particles& p) {
  const FieldArray& v = p.field("velocity");
  const FieldArray* c = p.has_field("sound_speed") ? &p.field("sound_speed") : nullptr;
  double fastest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) fastest = std::max(fastest, std::sqrt(speed2(v, i)) + (c ? c->at(i)[0] : 0.0));
  return fastest;
}

// Stops the run at the first particle whose state is not finite, or that is faster than the speed
// limit (`limit`, `why` says where it comes from), naming it. An instability (a time step past the
// stable one, an ill-conditioned correction) grows the energy exponentially: the speed limit
// catches it while the state is still finite and the outputs mean something.
void check_state(const Simulation& sim, double limit, const std::string& why) {
  const Particles& p = sim.particles;
  const FieldArray& x = p.field("position");
  const FieldArray& v = p.field("velocity");
  const double limit2 = limit * limit;
  // First whether any particle fails, in one pass over the arrays (a serial walk particle by
  // particle took 1.6 % of the 2D benchmark scene's run); then which one, in index order.
  const std::size_t count = p.size() * static_cast<std::size_t>(x.components);
  const double* xs = x.data.data();
  const double* vs = v.data.data();
  const auto n = static_cast<std::int64_t>(count);
  bool finite = true;
#pragma omp parallel for reduction(&& : finite) if (count >= kMinParallelLoop)
  for (std::int64_t k = 0; k < n; ++k) finite = finite && std::isfinite(xs[k]) && std::isfinite(vs[k]);
  bool fast = false;
  if (finite && limit > 0.0) {
    const auto np = static_cast<std::int64_t>(p.size());
#pragma omp parallel for reduction(|| : fast) if (p.size() >= kMinParallelLoop)
    for (std::int64_t i = 0; i < np; ++i) fast = fast || speed2(v, static_cast<std::size_t>(i)) > limit2;
  }
  if (finite && !fast) return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const FieldArray* f : {&x, &v})
      for (int c = 0; c < f->components; ++c)
        if (!std::isfinite(f->at(i)[c]))
          throw RunError("step " + std::to_string(sim.step) + ", t = " + seconds(sim.time) + ": particle id " +
                         std::to_string(p.id[i]) + " has a non-finite " + (f == &x ? "position" : "velocity") +
                         "; the run is unstable (reduce the time step or check the material data)");
    const double s2 = speed2(v, i);
    if (limit > 0.0 && s2 > limit2) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4g m/s", std::sqrt(s2));
      // A child is the usual suspect in an adaptive run: too small an h for its spacing.
      const std::string child =
          p.level[i] > 0 ? " (a child of refinement level " + std::to_string(p.level[i]) +
                               ": a [Refinement/Pattern] smoothing_length_ratio that leaves the children too few "
                               "neighbours makes them unstable)"
                         : "";
      throw RunError("step " + std::to_string(sim.step) + ", t = " + seconds(sim.time) + ": particle id " +
                     std::to_string(p.id[i]) + child + " moves at " + buf + ", faster than the speed limit " + why +
                     "; the run is unstable, its energy growing without bound (reduce the time step, or see "
                     "docs/stability.md for the settings that hold), or set [Problem] speed_limit");
    }
  }
}

// The speed limit of the run and where it comes from: [Problem] speed_limit, else 10 times the
// fastest |v| + c at the start (`start_speed`).
std::pair<double, std::string> speed_limit(const ProblemSettings& settings, double start_speed) {
  char buf[128];
  if (settings.speed_limit > 0.0) {
    std::snprintf(buf, sizeof buf, "%.4g m/s ([Problem] speed_limit)", settings.speed_limit);
    return {settings.speed_limit, buf};
  }
  std::snprintf(buf, sizeof buf, "%.4g m/s (10 times the fastest |v| + c at the start)", 10.0 * start_speed);
  return {10.0 * start_speed, buf};
}

// The smallest step any module allows now. Throws when none sets a limit, or when the step has
// collapsed to a millionth of the first (`first_dt`, 0 before the first step): the state is
// blowing up.
double stable_time_step(const Plan& plan, const Simulation& sim, double first_dt) {
  const TimeStepLimit limit = time_step_limit(plan, sim);
  const double dt = limit.dt;
  if (!std::isfinite(dt)) throw RunError("no module limits the time step; set 'dt' in [Integrator]");
  const double first = first_dt > 0.0 ? first_dt : dt;  // a first step of 0 or NaN fails too
  if (!(dt > 1e-6 * first))
    throw RunError("step " + std::to_string(sim.step) + ", t = " + seconds(sim.time) + ": the time step collapsed to " +
                   seconds(dt) + " (first step " + seconds(first) + "), limited by " + limit.limiter +
                   "; the run is unstable (see the last output for where)");
  return dt;
}

}  // namespace

void request_stop(int signal) { stop_signal.store(signal); }
int stop_requested() { return stop_signal.load(); }

std::vector<std::string> check_restart(const Plan& plan, const Checkpoint& checkpoint, bool force) {
  std::vector<std::string> problems;
  const auto now = plan_settings(plan);
  const auto& then = checkpoint.settings();
  // The dimension decides how the state is read: never forced.
  for (const auto& [key, value] : then) {
    if (safe_to_change_on_restart(key) || (force && key != "Problem/dimension")) continue;
    auto it = now.find(key);
    if (it == now.end())
      problems.push_back("'" + key + "' was " + value + " in the checkpoint's run and is not in this deck");
    else if (it->second != value)
      problems.push_back("'" + key + "' was " + value + " in the checkpoint's run and is " + it->second + " now");
  }
  if (force) return problems;
  for (const auto& [key, value] : now)
    if (!safe_to_change_on_restart(key) && !then.count(key))
      problems.push_back("'" + key + "' = " + value + " is new since the checkpoint's run");
  if (const std::string build = build_fingerprint(); checkpoint.build() != build)
    problems.push_back("the checkpoint was written by another build of adaptsph or its modules (" + checkpoint.build() +
                       ", this one is " + build + "), which need not continue it bit for bit");
  return problems;
}

TimeStepLimit time_step_limit(const Plan& plan, const Simulation& sim) {
  TimeStepLimit limit{std::numeric_limits<double>::infinity(), "", false};
  for (const auto& m : plan.modules)
    if (const double d = m.module->stable_time_step(sim); d < limit.dt) limit = {d, m.label(), false};
  for (const auto& m : plan.framework_modules)
    if (const double d = m->stable_time_step(sim); d < limit.dt) limit = {d, "the SPH scheme (CFL)", true};
  return limit;
}

RunSummary run(Plan& plan, std::ostream& log, const StageObserver& observer, const RunOptions& options) {
  auto wall_start = std::chrono::steady_clock::now();
  RunCounters counters;
  Simulation sim(plan.settings, plan.variables);
  sim.set_log(log);
  for (const auto& spec : plan.scheduler.fields()) sim.particles.add_field(spec);
  std::error_code ec;
  fs::create_directories(sim.output_directory(), ec);
  if (ec) throw RunError("cannot create output directory '" + sim.output_directory().string() + "': " + ec.message());

  std::vector<FieldArray*> reset;
  auto prepare_reset = [&] {
    reset.clear();
    for (const auto& name : sim.particles.field_names()) {
      FieldArray& f = sim.particles.field(name);
      if (f.spec.reset_each_step) reset.push_back(&f);
    }
  };
  auto run_part = [&](StepPart part) {
    if (part == StepPart::forces)
      for (FieldArray* f : reset) std::fill(f->data.begin(), f->data.end(), 0.0);
    for (const StageInfo& s : kStages) {
      if (s.part != part) continue;
      plan.scheduler.run_stage(s.stage, sim);
      if (observer) observer(s.stage, sim);
    }
  };
  auto finish_all = [&] {
    for (auto& m : plan.modules) m.module->finish(sim);
    for (auto& m : plan.framework_modules) m->finish(sim);
    log.flush();  // what the modules said at the end is out, also when the run stops
  };
  if (plan.kernel) {
    sim.set_kernel(std::make_shared<Kernel>(*plan.kernel, sim.dimension()));
    sim.neighbours = NeighbourList({plan.kernel->support(), plan.neighbour_skin, plan.neighbour_patch});
  }

  // A checkpoint asked for by an output (Simulation::checkpoint_request), after every output.
  auto write_requested_checkpoint = [&] {
    if (sim.checkpoint_request.empty()) return;
    write_checkpoint(sim.checkpoint_request, plan, sim, counters, options.deck_text);
    sim.checkpoint_request.clear();
  };
  // The state before the step being taken, when an output asks for it (Simulation::failure_checkpoint).
  StateImage before_step;
  std::size_t initial_particles = 0;
  RunSummary r;
  try {
    for (auto& m : plan.modules) m.module->setup(sim);
    for (auto& m : plan.framework_modules) m->setup(sim);
    if (sim.particles.size() == 0) throw RunError("the deck creates no particles; add a [Geometry] block");
    initial_particles = sim.particles.size();
    if (options.restart) {
      // The state as the checkpoint left it at the end of its step, outputs done: the loop goes
      // on with the next step.
      options.restart->restore(plan, sim, counters);
      log << "Restarted '" << plan.settings.name << "' from " << options.restart->path().string() << " at step "
          << sim.step << ", t = " << sim.time << " s: " << sim.particles.size() << " particles, "
          << plan.settings.dimension << "D, to t = " << plan.settings.end_time << " s" << std::endl;
    }
    prepare_reset();
    if (!options.restart) {
      // Flushed, with what setup logged: the log of a run killed later shows that it started.
      log << "Running '" << plan.settings.name << "': " << sim.particles.size() << " particles, "
          << plan.settings.dimension << "D, to t = " << plan.settings.end_time << " s" << std::endl;
      run_part(StepPart::forces);
      run_part(StepPart::record);
      write_requested_checkpoint();
    }
    if (counters.start_speed == 0.0) counters.start_speed = fastest_signal(sim.particles);
    const auto [limit, limit_why] = speed_limit(plan.settings, counters.start_speed);
    const double end = plan.settings.end_time;
    double& first_dt = counters.first_dt;
    while (sim.time < end * (1.0 - 1e-12) && sim.step < plan.settings.max_steps) {
      if (const int signal = stop_requested()) {
        r.stopped_by_signal = signal;
        log << "Stopping at step " << sim.step << ", t = " << sim.time << " s: signal " << signal << " received"
            << std::endl;
        break;
      }
      if (!sim.failure_checkpoint.empty()) before_step.capture(plan, sim, counters);
      const double dt = stable_time_step(plan, sim, first_dt);
      if (first_dt == 0.0) first_dt = dt;
      sim.dt = std::min(dt, end - sim.time);
      run_part(StepPart::kick_drift);
      run_part(StepPart::forces);
      run_part(StepPart::kick);
      sim.time += sim.dt;
      ++sim.step;
      check_state(sim, limit, limit_why);
      run_part(StepPart::adapt);
      if (plan.scheduler.has_stage(Stage::refinement) || plan.scheduler.has_stage(Stage::coarsening)) prepare_reset();
      run_part(StepPart::record);
      write_requested_checkpoint();
    }
    for (auto& m : plan.modules) m.module->run_ends(sim);
    for (auto& m : plan.framework_modules) m->run_ends(sim);
    write_requested_checkpoint();
  } catch (const RunError&) {
    if (!before_step.empty()) {
      const fs::path file = checkpoint_path(sim.failure_checkpoint, before_step.step());
      try {
        before_step.write(file, plan_settings(plan), options.deck_text);
        log << "The state before the failing step: " << file.string() << " (restart from it with --restart)"
            << std::endl;
      } catch (const RunError& e) {
        log << "warning: " << e.what() << std::endl;
      }
    }
    finish_all();
    throw;
  } catch (...) {
    finish_all();
    throw;
  }
  // The timing first, so that the log ends with what the modules report (where the output is, a
  // summary's figures) and the run's size.
  plan.scheduler.report_timing(log, sim.output_directory() / "timing.csv");
  log << "Timing written to " << (sim.output_directory() / "timing.csv").string() << "\n\n";
  finish_all();
  r.steps = sim.step;
  r.time = sim.time;
  r.particles = sim.particles.size();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  log << "Finished: " << r.steps << " steps to t = " << r.time << " s in " << r.wall_seconds << " s wall time; "
      << r.particles << " particles";
  if (r.particles != initial_particles) log << " (" << initial_particles << " at the start)";
  // The adaptivity's counters, when the deck adapts.
  for (const auto& [monitor, what] : {std::pair{"refinement/children_total", "children made"},
                                      std::pair{"coarsening/merges_total", "merges"}})
    if (auto it = sim.monitors.find(monitor); it != sim.monitors.end())
      log << ", " << std::llround(it->second) << ' ' << what;
  if (sim.neighbours.builds() > 0) {
    log << "; neighbour list: " << sim.neighbours.builds() << " builds";
    if (sim.neighbours.patches() > 0) log << ", " << sim.neighbours.patches() << " patches";
  }
  log << std::endl;
  return r;
}

}  // namespace adaptsph
