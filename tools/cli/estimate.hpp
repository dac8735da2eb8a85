#pragma once
// How long a deck's run will be, from its first time step: what `adaptsph check` warns about.
#include <adaptsph/setup.hpp>

#include <string>

namespace adaptsph::cli {

struct RunEstimate {
  std::size_t particles = 0;
  double first_dt = 0.0;  ///< the step run() takes first
  std::string limiter;    ///< what sets it, as run() names it in a time-step diagnosis
  std::string detail;     ///< why, when known (the sound speed behind the SPH scheme's CFL step)
  double end_time = 0.0;
  double steps = 0.0;  ///< end_time / first_dt, or Problem/max_steps when that is fewer
  bool step_limited = false;
  double particle_steps = 0.0;  ///< steps * particles (refinement and merging change the count)
  bool sph = false;             ///< the deck has [Materials]: the SPH pair loops set the cost per step
};

/// Runs the plan up to its first time step: setup, one force evaluation and the initial outputs,
/// as run() does before every run (so the step is the one run() would take), into a scratch
/// output directory that is removed afterwards. Throws what run() throws (InputError from a
/// module's setup, RunError); `plan` is unchanged.
RunEstimate estimate_run(Plan& plan);

}  // namespace adaptsph::cli
