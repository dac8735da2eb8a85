#pragma once
// From a parsed deck to a validated, wired simulation: the deck's block layout, validation of
// every block against its schema (all errors at once), module construction, and the run loop.
#include <adaptsph/kernel.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/scheduler.hpp>
#include <adaptsph/simulation.hpp>

#include <deque>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace adaptsph {

/// How the deck's blocks map to modules: "[Outputs/<any>]" holds one output module, etc.
struct ADAPTSPH_API BlockRule {
  enum class Kind {
    settings,    ///< a framework block with its own schema ([Problem], [Plugins])
    module,      ///< one module of `category`, chosen by `type = name`
    collection,  ///< each sub-block is one module of `category`
    group,       ///< holds other blocks only
  };
  std::string pattern;  ///< block path; "*" matches one name
  Kind kind;
  std::string category;
  std::string doc;
};
ADAPTSPH_API const std::vector<BlockRule>& deck_layout();
/// The schemas of the framework's own blocks ([Problem], [Plugins]).
ADAPTSPH_API const Schema& framework_schema(const std::string& block);

struct ADAPTSPH_API ModuleInstance {
  std::string block_path;
  std::string category;
  std::string type;
  Params params;
  ModulePtr module;
  ModuleDeclaration declaration;
  std::string label() const { return category + "/" + type + " [" + block_path + "]"; }
};

/// A deck that passed validation, with its modules built and its pipeline checked.
class ADAPTSPH_API Plan {
 public:
  /// Validates the whole deck; throws InputError listing every problem found.
  /// `loader` gets the deck's [Plugins] paths and loads the libraries the deck needs.
  static std::unique_ptr<Plan> build(const Deck& deck, Registry& registry, ModuleLoader& loader);

  ProblemSettings settings;
  DeckVariables variables;
  std::vector<ModuleInstance> modules;  ///< geometry first, then conditions, then in deck order
  /// What the framework adds, in this order: the neighbour search (decks with materials, modules
  /// that use neighbours, or adaptivity), continuity and momentum (decks with [Materials]), the
  /// refinement and coarsening drivers (decks with [Refinement], [Coarsening]). Set up after the
  /// deck's modules.
  std::vector<std::unique_ptr<Module>> framework_modules;
  const KernelModule* kernel = nullptr;  ///< the [Kernel] module, if any
  double neighbour_skin = 0.1;
  bool neighbour_patch = true;  ///< [SPH] neighbour_patch: NeighbourList::Settings::patch
  Scheduler scheduler;
  /// The parameters of the framework's own blocks ([SPH], [Refinement], [Coarsening], materials).
  const std::deque<Params>& framework_block_params() const { return block_params_; }

 private:
  friend class PlanBuilder;
  std::deque<Params> block_params_;  ///< framework blocks' parameters, referenced by modules
};

struct RunSummary {
  int stopped_by_signal = 0;  ///< the signal that ended the run early (request_stop), 0 if none
  long long steps = 0;
  double time = 0.0;
  std::size_t particles = 0;
  double wall_seconds = 0.0;
};

/// The largest step the modules allow on a state, and which module limits it ("the SPH scheme
/// (CFL)" for the framework's own). dt is infinite when no module sets a limit.
struct TimeStepLimit {
  double dt;
  std::string limiter;
  bool by_sph_scheme = false;
};
ADAPTSPH_API TimeStepLimit time_step_limit(const Plan& plan, const Simulation& sim);

/// Called after each stage of each step (the state as the next stage will see it), for tests and
/// tools that check invariants along a run; it may not change the particle set.
using StageObserver = std::function<void(Stage, const Simulation&)>;

/// Runs a plan to its end time. Throws RunError when the state becomes non-finite or the step
/// cannot be chosen; every module's finish() runs first, so what was written stays readable.
class Checkpoint;

/// What a run starts from besides the plan.
struct RunOptions {
  /// Continue from this checkpoint (its settings already checked, check_restart) instead of the
  /// deck's initial state.
  const Checkpoint* restart = nullptr;
  /// The deck as read (includes expanded, overrides listed), kept in the checkpoints written.
  std::string deck_text;
};

ADAPTSPH_API RunSummary run(Plan& plan, std::ostream& log, const StageObserver& observer = {},
                            const RunOptions& options = {});

/// Why `checkpoint` cannot continue `plan`: the settings that changed and may not (the
/// dimension, a material's parameters, the kernel: every setting but the end time, the step limit
/// and [Outputs]), and another build; empty when it can. `force` keeps only
/// what makes reading the state impossible.
ADAPTSPH_API std::vector<std::string> check_restart(const Plan& plan, const Checkpoint& checkpoint, bool force);

/// Asks a running run() to stop after the current step as if its end time were reached (outputs
/// and a last checkpoint written): what SIGINT and SIGTERM do in `adaptsph run`. Async-signal-safe.
ADAPTSPH_API void request_stop(int signal);
/// The signal that asked for the stop, 0 if none.
ADAPTSPH_API int stop_requested();

}  // namespace adaptsph
