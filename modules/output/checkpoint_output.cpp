// output/hdf5_checkpoint: asks the run for a checkpoint of its whole state (adaptsph/checkpoint.hpp,
// docs/checkpoint.md) every `interval` of simulated time, every `every` steps and every
// `wall_interval` of wall-clock time, whichever set, and at the end; keeps the newest `keep`.
// The run writes the file after the step's outputs, so what it holds continues them exactly.
#include "output_schedule.hpp"

#include <adaptsph/checkpoint.hpp>
#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <chrono>
#include <cstdio>

namespace adaptsph {
namespace {

namespace fs = std::filesystem;

class CheckpointOutput : public Module {
 public:
  explicit CheckpointOutput(const ModuleArgs& a)
      : interval_(a.params.real("interval")),
        schedule_(interval_),
        every_(a.params.integer("every")),
        wall_interval_(a.params.real("wall_interval")),
        keep_(static_cast<std::size_t>(a.params.integer("keep"))),
        prefix_(a.params.has("file_prefix") ? a.params.string("file_prefix") : a.block_name),
        before_failure_(a.params.boolean("before_failure")) {}

  void declare(ModuleDeclaration& d) override { d.runs_at(Stage::output); }

  void setup(Simulation& sim) override {
    dir_ = sim.output_directory();
    if (before_failure_) sim.failure_checkpoint = dir_ / prefix_;
    schedule_.restart();
    schedule_.wrote(0.0);  // the first one an interval in, not at the first step
    last_wall_ = std::chrono::steady_clock::now();
  }

  void run(Stage, Simulation& sim) override {
    if (sim.step == 0) return;  // the deck is the initial state
    const bool by_time = interval_ > 0 && schedule_.due(sim);
    const bool by_steps = every_ > 0 && sim.step % every_ == 0;
    const bool by_wall = wall_interval_ > 0 &&
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_wall_).count() >= wall_interval_;
    if (interval_ > 0 && by_time) schedule_.wrote(sim.time);
    if (by_time || by_steps || by_wall) request(sim);
  }

  // At the end, and when the run stops on a signal: the state to continue from, before the other
  // outputs write their last files.
  void run_ends(Simulation& sim) override {
    if (sim.step > 0 && last_step_ != sim.step) request(sim);
  }

  void finish(Simulation& sim) override {
    if (!written_.empty())
      sim.log() << "Checkpoint: " << written_.back() << " (continue with: adaptsph run DECK --restart "
                << written_.back() << ")\n";
  }

  // The files by name: a run restarted in another output directory (--force) removes its own
  // old checkpoints, not those of the directory it was copied from.
  void save_state(StateWriter& w, const Simulation&) const override {
    std::vector<std::string> names;
    for (const auto& f : written_) names.push_back(fs::path(f).filename().string());
    w.write("files", names);
    w.write("last_step", static_cast<std::int64_t>(last_step_));
    schedule_.save(w);
  }
  void restore_state(const StateReader& r, Simulation&) override {
    written_.clear();
    for (const auto& f : r.texts("files")) written_.push_back((dir_ / fs::path(f).filename()).string());
    last_step_ = r.integer("last_step");
    schedule_.restore(r);
  }

 private:
  void request(Simulation& sim) {
    const fs::path path = checkpoint_path(dir_ / prefix_, sim.step);
    // The oldest go first, so that `keep` remain once this one is written.
    while (written_.size() >= keep_) {
      std::error_code ec;
      if (written_.front() != path.string()) fs::remove(written_.front(), ec);
      written_.erase(written_.begin());
    }
    written_.push_back(path.string());
    sim.checkpoint_request = path;
    last_step_ = sim.step;
    last_wall_ = std::chrono::steady_clock::now();
  }

  double interval_;
  output::OutputSchedule schedule_;
  long long every_;
  double wall_interval_;
  std::size_t keep_;
  std::string prefix_;
  bool before_failure_;
  fs::path dir_;
  std::vector<std::string> written_;
  long long last_step_ = -1;
  std::chrono::steady_clock::time_point last_wall_;
};

}  // namespace

void register_checkpoint(Registrar& r) {
  Schema s("output", "hdf5_checkpoint",
           "Checkpoints of the whole state (HDF5, docs/checkpoint.md) to continue the run from with `adaptsph run "
           "DECK --restart FILE`: <file_prefix>-<step>.h5 in the output directory, at the intervals set and at the "
           "end (also when the run is stopped by SIGINT or SIGTERM).");
  s.real("interval", dim::time, "simulated time between checkpoints; 0: none by simulated time").optional("0").at_least(0);
  s.integer("every", "steps between checkpoints; 0: none by steps").optional("0").at_least(0);
  s.real("wall_interval", dim::time, "wall-clock time between checkpoints; 0: none by wall-clock time")
      .optional("30 min")
      .at_least(0);
  s.integer("keep", "how many of the newest checkpoints to keep").optional("2").at_least(1);
  s.string("file_prefix", "file name prefix (default: the block name)").optional();
  s.boolean("before_failure",
            "keep the state before each step in memory, and when a step fails (a non-finite state, a collapsing time "
            "step) write it as a checkpoint of the step before (a copy of the particle fields per step)")
      .optional("true");
  r.add<CheckpointOutput>(std::move(s));
}

}  // namespace adaptsph
