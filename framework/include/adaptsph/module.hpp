#pragma once
// The module interface. A module is called once per stage over the whole particle set, never
// per particle pair through a virtual call.
#include <adaptsph/particles.hpp>
#include <adaptsph/schema.hpp>

#include <limits>
#include <string>
#include <vector>

namespace adaptsph {

class Simulation;

/// The stages of one time step, in the order they run (ARCHITECTURE.md, "The time step").
enum class Stage {
  predict,           ///< first half of the integrator: half kick and drift
  neighbour_search,
  density,           ///< continuity, eq. 4
  equation_of_state, ///< eq. 6
  strength,          ///< eqs. 7-13
  damage,            ///< eqs. 14-16
  acceleration,      ///< eq. 3, body forces, artificial viscosity and stress
  contact,           ///< eq. 17
  integration,       ///< second half of the integrator, fixed and prescribed particles
  refinement,        ///< Sect. 3.1
  coarsening,        ///< Sect. 3.2
  diagnostics,
  output,
};
inline constexpr Stage kAllStages[] = {
    Stage::predict,  Stage::neighbour_search, Stage::density,     Stage::equation_of_state, Stage::strength,
    Stage::damage,   Stage::acceleration,     Stage::contact,     Stage::integration,       Stage::refinement,
    Stage::coarsening, Stage::diagnostics,    Stage::output};
ADAPTSPH_API const char* to_string(Stage s);

/// What a module tells the scheduler about itself: when it runs and which fields it touches.
class ADAPTSPH_API ModuleDeclaration {
 public:
  struct StageUse {
    Stage stage;
    std::vector<std::string> reads, writes;
  };

  /// Fields this module sets once at start-up (geometry, initial conditions).
  ModuleDeclaration& initialises(std::vector<std::string> fields);
  /// Starts the declaration of one stage; the reads/writes that follow belong to it.
  ModuleDeclaration& runs_at(Stage s);
  ModuleDeclaration& reads(std::vector<std::string> fields);
  ModuleDeclaration& writes(std::vector<std::string> fields);
  /// A field outside the standard catalogue that this module introduces.
  ModuleDeclaration& defines(FieldSpec spec);
  /// This module loops over neighbour pairs: the deck needs a [Kernel], and the neighbour
  /// list is brought up to date before the density stage.
  ModuleDeclaration& uses_neighbours() { neighbours_ = true; return *this; }
  bool needs_neighbours() const { return neighbours_; }

  const std::vector<StageUse>& stages() const { return stages_; }
  const std::vector<std::string>& initialised() const { return initialised_; }
  const std::vector<FieldSpec>& defined() const { return defined_; }

 private:
  std::vector<StageUse> stages_;
  std::vector<std::string> initialised_;
  std::vector<FieldSpec> defined_;
  bool neighbours_ = false;
};

/// Everything a factory needs to build a module from its deck block.
struct ADAPTSPH_API ModuleArgs {
  const Params& params;
  std::string block_path;  ///< "Outputs/vtk"
  std::string block_name;  ///< "vtk"
  int dimension;
  /// For modules inside [Materials/<name>]: the material block's parameters (density, moduli,
  /// groups), shared by its EOS, strength and damage models.
  const Params* material = nullptr;
};

class ADAPTSPH_API Module {
 public:
  virtual ~Module();
  /// Stages and fields; called once before anything runs.
  virtual void declare(ModuleDeclaration&) const {}
  /// Called once after all fields exist, in the order geometry, conditions, then the rest.
  virtual void setup(Simulation&) {}
  /// Called at each stage the module declared, every step.
  virtual void run(Stage, Simulation&) {}
  /// Called once after the last step (also when a run stops early).
  virtual void finish(Simulation&) {}
  /// The largest time step this module allows now; infinity when it sets no limit.
  virtual double stable_time_step(const Simulation&) const { return std::numeric_limits<double>::infinity(); }
};

}  // namespace adaptsph
