#pragma once
// Running a study's cases: each an `adaptsph run` process of its own (so its wall time, CPU
// time and peak memory are its own), up to `jobs` at once, skipping the cases whose record says
// they ran with the same deck, overrides and build.
#include "study.hpp"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace adaptsph::study {

/// What a case's run left: `<output>/cases/<case>/case.record`, "key = value" lines.
struct Record {
  std::string key;     ///< the fingerprint of deck, overrides, threads and build it ran with
  std::string status;  ///< finished or failed
  int exit_code = 0;
  std::string diagnosis;  ///< why it stopped or failed
  double wall_seconds = 0.0, cpu_seconds = 0.0;
  double peak_memory_mib = 0.0;  ///< the largest resident set of the process
  long long steps = 0;
  double time = 0.0, end_time = 0.0;
  double particles_initial = 0, particles_peak = 0, particles_final = 0;
  double particle_steps = 0.0;
  bool reused = false;  ///< read from an earlier run of the study, not run now

  /// The run stopped with a diagnosis (exit 2: non-finite state, time-step collapse): what it
  /// wrote up to then is a result, and running it again would give the same.
  bool stopped() const { return status == "failed" && exit_code == 2; }
  /// Finished or stopped: its outputs can be measured, and a resumed study keeps it.
  bool has_result() const { return status == "finished" || stopped(); }
};

std::optional<Record> read_record(const std::filesystem::path& path);
void write_record(const std::filesystem::path& path, const Record& r);

/// Where a case's files go.
std::filesystem::path case_directory(const Study& study, const Case& c);
std::filesystem::path case_output(const Study& study, const Case& c);

/// The fingerprint of everything that decides a case's result: the base deck's files, the
/// case's overrides, its thread count, and `build` (adaptsph::build_fingerprint()).
std::string case_key(const Study& study, const Case& c, const std::string& build);

struct RunOptions {
  int jobs = 1;
  std::filesystem::path executable;  ///< adaptsph
  std::vector<std::string> module_paths;  ///< passed on as --module-path
  std::ostream* out = nullptr;            ///< progress; null: silent
  bool redraw = false;                    ///< out is a terminal
};

/// Runs the cases that have no current record; returns every case's record, in study order.
std::vector<Record> run_cases(const Study& study, const RunOptions& options);

}  // namespace adaptsph::study
