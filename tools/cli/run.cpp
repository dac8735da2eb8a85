// adaptsph run DECK [overrides]: validate the deck, then run it, showing its progress.
#include "cli.hpp"
#include "progress.hpp"

#include <adaptsph/simulation.hpp>

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iostream>

namespace adaptsph::cli {

namespace {

/// Redrawn on a terminal, at most once a second; plain flushed lines into a file or pipe.
Progress::Options progress_options() {
  Progress::Options o;
  if (::isatty(STDOUT_FILENO)) {
    o.mode = Progress::Mode::redraw;
    winsize size{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0) o.width = size.ws_col;
  }
  return o;
}

/// What --summary writes: the run's size, also when it stopped, for tools that compare runs
/// (adaptsph study). One "key = value" per line.
struct RunTally {
  long long steps = 0;
  double time = 0.0, end_time = 0.0;
  std::size_t initial_particles = 0, peak_particles = 0, final_particles = 0;
  double particle_steps = 0.0;  ///< the particles of every step, summed
  bool started = false;

  void sample(const Simulation& sim) {
    const std::size_t n = sim.particles.size();
    if (!started) initial_particles = n;
    // The output stage runs once before the first step, then after each step.
    if (started) particle_steps += static_cast<double>(n);
    started = true;
    steps = sim.step;
    time = sim.time;
    end_time = sim.settings().end_time;
    peak_particles = std::max(peak_particles, n);
    final_particles = n;
  }

  void write(const std::string& path, const char* status, const std::string& diagnosis) const {
    std::ofstream out(path);
    out.precision(17);
    out << "status = " << status << "\nsteps = " << steps << "\ntime = " << time << "\nend_time = " << end_time
        << "\nparticles_initial = " << initial_particles << "\nparticles_peak = " << peak_particles
        << "\nparticles_final = " << final_particles << "\nparticle_steps = " << particle_steps << '\n';
    if (!diagnosis.empty()) {
      std::string one_line = diagnosis;
      std::replace(one_line.begin(), one_line.end(), '\n', ' ');
      out << "diagnosis = " << one_line << '\n';
    }
    if (!out) std::cerr << "warning: could not write the run summary " << path << '\n';
  }
};

void options(po::options_description& opts) {
  opts.add_options()("summary", po::value<std::string>()->value_name("FILE"),
                     "write the run's steps, particle counts and particle-steps to FILE at its end, also "
                     "when it stops");
}

int run_deck(const Invocation& call) {
  auto plan = plan_from(call);
  const auto summary = call.get<std::string>("summary");
  Progress progress(std::cout, progress_options());
  RunTally tally;
  // Stage output runs once before the first step and once after each.
  auto observe = [&](Stage stage, const Simulation& sim) {
    if (stage != Stage::output) return;
    progress.update(progress_sample(sim));
    tally.sample(sim);
  };
  try {
    run(*plan, progress.log(), observe);
  } catch (const RunError& e) {
    progress.finish();
    if (summary) tally.write(*summary, "stopped", e.what());
    throw;
  } catch (...) {
    progress.finish();
    throw;
  }
  progress.finish();
  if (summary) tally.write(*summary, "finished", "");
  return ok;
}

}  // namespace

Command run_command() {
  return {"run", "  run DECK [Block/sub/key=value ...]    validate the deck, then run it\n", options, run_deck};
}

}  // namespace adaptsph::cli
