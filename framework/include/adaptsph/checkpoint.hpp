#pragma once
// Checkpoints: the whole state of a run in one HDF5 file, and a restart from it that continues
// bit-identically (docs/checkpoint.md has the file's layout). The HDF5 headers stay in
// checkpoint.cpp.
//
// Under domain decomposition each rank will hold its part of the particles: the particle arrays
// are written as whole datasets here, and the layout keeps them one dataset per array so that
// ranks can later write hyperslabs of it.
#include <adaptsph/export.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace adaptsph {

class Plan;
class Simulation;

/// A checkpoint's file name: <stem>-<step, 9 digits>.h5 ("out/checkpoint-000001234.h5"), so that
/// the names of a run's checkpoints sort by step.
ADAPTSPH_API std::filesystem::path checkpoint_path(const std::filesystem::path& stem, long long step);

/// What the run loop keeps besides the Simulation and the modules.
struct RunCounters {
  double first_dt = 0.0;  ///< the first step's dt, against which a collapsing step is judged
  double start_speed = 0.0;  ///< the fastest |v| + c at the start, against which a runaway particle is judged
};

/// Every setting that decides the state's meaning, "Block/key" -> its value as text (the
/// variables as "name"), from the plan: what a restart compares with the checkpoint's.
ADAPTSPH_API std::map<std::string, std::string> plan_settings(const Plan& plan);

/// A checkpoint's content held in memory: what the run keeps of the state before each step, so
/// that a step that fails can leave the state it started from.
class ADAPTSPH_API StateImage {
 public:
  StateImage();
  ~StateImage();
  StateImage(const StateImage&) = delete;
  StateImage& operator=(const StateImage&) = delete;
  /// Copies the state: particles, clock, monitors, bodies, every module's own state.
  void capture(const Plan& plan, const Simulation& sim, const RunCounters& counters);
  bool empty() const;
  long long step() const;  ///< of the state captured
  /// Through a temporary file renamed into place, so that a reader (or a restart after a kill)
  /// never finds a partial checkpoint under that name.
  /// With the run's settings (plan_settings) and deck text, which a restart checks.
  void write(const std::filesystem::path& path, const std::map<std::string, std::string>& settings,
             const std::string& deck_text) const;
  struct Data;

 private:
  std::unique_ptr<Data> data_;
};

/// Writes the state to `path` (StateImage::capture, then write).
ADAPTSPH_API void write_checkpoint(const std::filesystem::path& path, const Plan& plan, const Simulation& sim,
                                   const RunCounters& counters, const std::string& deck_text);

/// A checkpoint opened for a restart. Opening reads and checks the file's identity (it is an
/// HDF5 file, of this format and version) and throws RunError saying what is wrong.
class ADAPTSPH_API Checkpoint {
 public:
  explicit Checkpoint(std::filesystem::path path);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  const std::filesystem::path& path() const { return path_; }
  double time() const { return time_; }
  long long step() const { return step_; }
  const std::string& build() const { return build_; }
  const std::map<std::string, std::string>& settings() const { return settings_; }

  /// Puts the state back: particles, time, step, dt, monitors, bodies, then every module's own
  /// state (Module::restore_state). Call after the modules' setup.
  void restore(Plan& plan, Simulation& sim, RunCounters& counters) const;

 private:
  std::filesystem::path path_;
  long long file_ = -1;  ///< the open HDF5 file (an hid_t)
  double time_ = 0.0;
  long long step_ = 0;
  std::string build_;
  std::map<std::string, std::string> settings_;
};

/// The settings a restart may change without making the state meaningless: the end time, the
/// step limit, and anything under [Outputs] (intervals, added outputs). The output directory is
/// not: a restart continues the files in it.
ADAPTSPH_API bool safe_to_change_on_restart(const std::string& setting);

}  // namespace adaptsph
