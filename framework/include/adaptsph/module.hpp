#pragma once
// The module interface. A module is called once per stage over the whole particle set, never
// per particle pair through a virtual call.
#include <adaptsph/field_handle.hpp>
#include <adaptsph/particles.hpp>
#include <adaptsph/schema.hpp>

#include <cstddef>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace adaptsph {

class Simulation;
class StateWriter;
class StateReader;

/// The stages of one time step, in the order they run (docs/architecture.md, "The time step").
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
  monitors,          ///< per-step scalars: sums, reactions, histories
  output,
};

/// Which part of a step a stage belongs to. The run loop runs the parts in this order; the
/// `forces` part also runs once before the first step, so the initial state has its rates.
enum class StepPart {
  kick_drift,  ///< predict
  forces,      ///< from the neighbour search to contact; fields flagged reset_each_step start at zero
  kick,        ///< integration
  adapt,       ///< refinement and coarsening, which change the particle set
  record,      ///< monitors and output
};

struct StageInfo {
  Stage stage;
  const char* name;
  StepPart part;
};

/// Every stage with its name and part, in running order: the one list the scheduler, the run
/// loop, the timing report and the documentation take the stages from.
inline constexpr StageInfo kStages[] = {
    {Stage::predict, "predict", StepPart::kick_drift},
    {Stage::neighbour_search, "neighbour_search", StepPart::forces},
    {Stage::density, "density", StepPart::forces},
    {Stage::equation_of_state, "equation_of_state", StepPart::forces},
    {Stage::strength, "strength", StepPart::forces},
    {Stage::damage, "damage", StepPart::forces},
    {Stage::acceleration, "acceleration", StepPart::forces},
    {Stage::contact, "contact", StepPart::forces},
    {Stage::integration, "integration", StepPart::kick},
    {Stage::refinement, "refinement", StepPart::adapt},
    {Stage::coarsening, "coarsening", StepPart::adapt},
    {Stage::monitors, "monitors", StepPart::record},
    {Stage::output, "output", StepPart::record},
};
constexpr bool stages_in_running_order() {
  for (std::size_t k = 0; k < std::size(kStages); ++k) {
    if (static_cast<std::size_t>(kStages[k].stage) != k) return false;
    if (k > 0 && kStages[k].part < kStages[k - 1].part) return false;
  }
  return static_cast<std::size_t>(Stage::output) + 1 == std::size(kStages);
}
static_assert(stages_in_running_order(), "kStages lists every Stage once, in enum order, parts in order");

ADAPTSPH_API const char* to_string(Stage s);

/// What a module tells the scheduler about itself: when it runs and which fields it touches.
/// Each field it names comes back as the handle the module then reaches the field through:
///
///   d.runs_at(Stage::equation_of_state);
///   rho_ = d.reads<Scalar>("density");      // FieldReader<Scalar>: const values
///   p_ = d.writes<Scalar>("pressure");      // FieldWriter<Scalar>: mutable values
///
/// The scheduler checks at start-up that every field read is provided and that each handle's
/// kind is the field's (standard or defines()d).
class ADAPTSPH_API ModuleDeclaration {
 public:
  struct StageUse {
    Stage stage;
    std::vector<std::string> reads, writes;
  };
  /// A field a handle was asked for with a kind, for the start-up check.
  struct TypedField {
    std::string field;
    FieldKind kind;
    bool if_present = false;  ///< from reads_if_present: absent is fine, a wrong kind is not
  };

  /// Starts the declaration of one stage; the reads, writes and updates that follow belong to it.
  ModuleDeclaration& runs_at(Stage s);

  /// A field read at this stage. Before any runs_at(): a field read only when another module
  /// calls this one (a coarsening strategy, called by the coarsening driver).
  template <class Kind>
  FieldReader<Kind> reads(std::string field) {
    use(field, kind_of<Kind>(), Use::read);
    return FieldReader<Kind>(std::move(field), false);
  }
  /// A field written at this stage; the module may read what it writes.
  template <class Kind>
  FieldWriter<Kind> writes(std::string field) {
    use(field, kind_of<Kind>(), Use::write);
    return FieldWriter<Kind>(std::move(field));
  }
  /// A field read and written at this stage (the stress a strength model advances).
  template <class Kind>
  FieldWriter<Kind> updates(std::string field) {
    use(field, kind_of<Kind>(), Use::read_write);
    return FieldWriter<Kind>(std::move(field));
  }
  /// A field this module sets once at start-up (geometry, initial conditions).
  template <class Kind>
  FieldWriter<Kind> initialises(std::string field) {
    use(field, kind_of<Kind>(), Use::initialise);
    return FieldWriter<Kind>(std::move(field));
  }
  /// A field the module reads when some other module provides it and does without otherwise (the
  /// temperature, when the strength model tracks it): it is neither required nor allocated, and
  /// the handle gives nullptr where it is absent.
  template <class Kind>
  FieldReader<Kind> reads_if_present(std::string field) {
    if (auto k = kind_of<Kind>()) typed_.push_back({field, *k, true});
    return FieldReader<Kind>(std::move(field), true);
  }

  /// A field outside the standard catalogue that this module introduces.
  ModuleDeclaration& defines(FieldSpec spec);
  /// This module loops over neighbour pairs: the deck needs a [Kernel], and the neighbour
  /// list is brought up to date before the density stage.
  ModuleDeclaration& uses_neighbours() { neighbours_ = true; return *this; }
  bool needs_neighbours() const { return neighbours_; }

  /// A field a model of this module's own material must write (damage grows with the plastic
  /// strain of its material's strength model): Plan::build refuses a deck where none does, for a
  /// module inside [Materials/<name>]. `why` is what the module does with it, `fix` a note.
  struct MaterialNeed {
    std::string field, why, fix;
  };
  ModuleDeclaration& needs_from_material(std::string field, std::string why, std::string fix) {
    material_needs_.push_back({std::move(field), std::move(why), std::move(fix)});
    return *this;
  }
  const std::vector<MaterialNeed>& material_needs() const { return material_needs_; }

  const std::vector<StageUse>& stages() const { return stages_; }
  const std::vector<std::string>& initialised() const { return initialised_; }
  /// Fields read outside the module's own stages (reads() before runs_at()).
  const std::vector<std::string>& reads_when_called() const { return reads_when_called_; }
  const std::vector<FieldSpec>& defined() const { return defined_; }
  const std::vector<TypedField>& typed_fields() const { return typed_; }

 private:
  enum class Use { read, write, read_write, initialise };
  void use(const std::string& field, std::optional<FieldKind> kind, Use how);

  // Module ABI 1 declared fields by name, and its libraries link against these. They stay, out of
  // reach, so that such a library loads far enough for the loader to refuse it by its ABI version.
  ModuleDeclaration& initialises(std::vector<std::string>);
  ModuleDeclaration& reads(std::vector<std::string>);
  ModuleDeclaration& writes(std::vector<std::string>);

  std::vector<StageUse> stages_;
  std::vector<std::string> initialised_, reads_when_called_;
  std::vector<FieldSpec> defined_;
  std::vector<TypedField> typed_;
  std::vector<MaterialNeed> material_needs_;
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
  /// Stages and fields, keeping the field handles; called once before anything runs.
  virtual void declare(ModuleDeclaration&) {}
  /// Called once after all fields exist, in the order geometry, conditions, then the rest.
  virtual void setup(Simulation&) {}
  /// Called at each stage the module declared, every step.
  virtual void run(Stage, Simulation&) {}
  /// Called once when the run has reached its end or was asked to stop (request_stop), before
  /// finish(), with the state as the last step left it: where a last checkpoint is asked for.
  virtual void run_ends(Simulation&) {}
  /// Called once after the last step (also when a run stops early).
  virtual void finish(Simulation&) {}
  /// The largest time step this module allows now; infinity when it sets no limit.
  virtual double stable_time_step(const Simulation&) const { return std::numeric_limits<double>::infinity(); }
  /// What the module keeps between steps besides particle fields, for a checkpoint (adaptsph/state.hpp).
  virtual void save_state(StateWriter&, const Simulation&) const {}
  /// On restart, after setup and after the particles, time and monitors are the checkpoint's:
  /// takes back what save_state wrote, so the run continues as if it had not stopped.
  virtual void restore_state(const StateReader&, Simulation&) {}
};

}  // namespace adaptsph
