#pragma once
// The running state of one simulation: particles, time, and the problem settings.
#include <adaptsph/bodies.hpp>
#include <adaptsph/kernel.hpp>
#include <adaptsph/neighbours.hpp>
#include <adaptsph/particles.hpp>
#include <adaptsph/values.hpp>

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace adaptsph {

/// The deck's [Problem] block.
struct ADAPTSPH_API ProblemSettings {
  int dimension = 3;
  double end_time = 0.0;
  long long max_steps = 0;
  double speed_limit = 0.0;  ///< 0: 10 times the fastest |v| + c at the start
  std::string name;
  std::filesystem::path output_directory;
  std::filesystem::path deck_directory;  ///< relative file names in the deck are resolved here
};

/// A run that cannot go on (non-finite state, no time step): stops with this diagnosis.
class ADAPTSPH_API RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~RunError() override;  // out of line: see InputError
};

class ADAPTSPH_API Simulation {
 public:
  Simulation(ProblemSettings settings, DeckVariables variables);

  int dimension() const { return settings_.dimension; }
  const ProblemSettings& settings() const { return settings_; }
  const DeckVariables& variables() const { return variables_; }
  const std::filesystem::path& output_directory() const { return settings_.output_directory; }

  Particles particles;
  double time = 0.0;
  double dt = 0.0;       ///< the step being taken (set before the predict stage)
  long long step = 0;    ///< steps completed

  /// The deck's kernel, tabulated; null when the deck has no [Kernel].
  const Kernel* kernel() const { return kernel_.get(); }
  void set_kernel(std::shared_ptr<const Kernel> k) { kernel_ = std::move(k); }
  /// Up to date from the neighbour_search stage on, for modules that declared uses_neighbours().
  NeighbourList neighbours;

  /// Named scalars modules publish each step (a grip's reaction force, a tool's position);
  /// history outputs write them as columns.
  std::map<std::string, double> monitors;

  /// Triangle-mesh bodies ([Bodies]), found by name by the contact modules.
  BodyRegistry bodies;

  /// Set by an output (hdf5_checkpoint) when a checkpoint is due: the run writes the whole state
  /// to this file at the end of the step, after every output, and clears it.
  std::filesystem::path checkpoint_request;
  /// Set by output/hdf5_checkpoint to a file stem ("out/checkpoint"): the run then keeps the state
  /// before each step, and when a step fails writes it as <stem>-<step>.h5 before it stops.
  std::filesystem::path failure_checkpoint;

  /// Where modules report progress (the terminal in `adaptsph run`).
  std::ostream& log() const { return *log_; }
  void set_log(std::ostream& out) { log_ = &out; }

 private:
  ProblemSettings settings_;
  DeckVariables variables_;
  std::ostream* log_ = &std::cout;
  std::shared_ptr<const Kernel> kernel_;
};

}  // namespace adaptsph
