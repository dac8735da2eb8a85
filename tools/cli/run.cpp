// adaptsph run DECK [overrides]: validate the deck, then run it, showing its progress.
#include "cli.hpp"
#include "progress.hpp"

#include <adaptsph/checkpoint.hpp>
#include <adaptsph/simulation.hpp>

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>

namespace adaptsph::cli {

namespace fs = std::filesystem;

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

  // Through a temporary renamed into place, so a tool reading it never finds half of it.
  void write(const std::string& path, const char* status, const std::string& diagnosis) const {
    const fs::path tmp = fs::path(path).parent_path() / ("." + fs::path(path).filename().string() + ".tmp");
    write_to(tmp.string(), status, diagnosis);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) std::cerr << "warning: could not write the run summary " << path << ": " << ec.message() << '\n';
  }

  void write_to(const std::string& path, const char* status, const std::string& diagnosis) const {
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
                     "when it stops")(
      "restart", po::value<std::string>()->value_name("CHECKPOINT"),
      "continue from a checkpoint (an hdf5_checkpoint output's .h5 file, or the directory holding them: the newest)")(
      "force", "restart even when the deck's settings or the build changed since the checkpoint");
}

// A directory stands for its newest checkpoint (the largest step in the names <prefix>-<step>.h5).
fs::path checkpoint_file(const fs::path& given) {
  std::error_code ec;
  if (!fs::is_directory(given, ec)) return given;
  fs::path newest;
  for (const auto& e : fs::directory_iterator(given, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".h5" || p.filename().string().front() == '.') continue;
    if (newest.empty() || p.filename().string().substr(p.filename().string().rfind('-') + 1) >
                              newest.filename().string().substr(newest.filename().string().rfind('-') + 1))
      newest = p;
  }
  if (newest.empty()) throw InputError(SourceLocation{}, "--restart " + given.string() + ": no checkpoint (.h5) in that directory");
  return newest;
}

// The deck file as it was, and the overrides given, for the checkpoints' record of the run.
std::string deck_text(const Invocation& call) {
  std::ifstream in(call.args[0]);
  std::ostringstream text;
  text << in.rdbuf() << "\n# command-line overrides:";
  for (std::size_t i = 1; i < call.args.size(); ++i) text << " '" << call.args[i] << "'";
  text << '\n';
  return text.str();
}

// SIGINT and SIGTERM stop the run after its current step, outputs and a last checkpoint written.
extern "C" void on_stop_signal(int signal) { request_stop(signal); }

int run_deck(const Invocation& call) {
  auto plan = plan_from(call);
  const auto summary = call.get<std::string>("summary");
  RunOptions run_options;
  run_options.deck_text = deck_text(call);
  std::unique_ptr<Checkpoint> checkpoint;
  if (const auto restart = call.get<std::string>("restart")) {
    const fs::path file = checkpoint_file(*restart);
    try {
      checkpoint = std::make_unique<Checkpoint>(file);
    } catch (const RunError& e) {
      throw InputError(SourceLocation{}, std::string("--restart: ") + e.what());
    }
    const auto problems = check_restart(*plan, *checkpoint, call.has("force"));
    if (!problems.empty()) {
      Diagnostics d;
      for (const auto& p : problems)
        d.error(SourceLocation{}, "--restart " + file.string() + ": " + p)
            .notes.push_back("the state would not mean what this deck says; put the setting back, or restart with "
                             "--force to continue anyway");
      throw InputError(d);
    }
    run_options.restart = checkpoint.get();
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  Progress progress(std::cout, progress_options());
  RunTally tally;
  // Stage output runs once before the first step and once after each.
  auto observe = [&](Stage stage, const Simulation& sim) {
    if (stage != Stage::output) return;
    progress.update(progress_sample(sim));
    tally.sample(sim);
  };
  RunSummary result;
  try {
    result = run(*plan, progress.log(), observe, run_options);
  } catch (const RunError& e) {
    progress.finish();
    if (summary) tally.write(*summary, "stopped", e.what());
    throw;
  } catch (...) {
    progress.finish();
    throw;
  }
  progress.finish();
  if (result.stopped_by_signal) {
    if (summary) tally.write(*summary, "stopped", "stopped by signal " + std::to_string(result.stopped_by_signal));
    return 128 + result.stopped_by_signal;  // as a shell reports a process the signal ended
  }
  if (summary) tally.write(*summary, "finished", "");
  return ok;
}

}  // namespace

Command run_command() {
  return {"run", "  run DECK [Block/sub/key=value ...]    validate the deck, then run it\n", options, run_deck};
}

}  // namespace adaptsph::cli
