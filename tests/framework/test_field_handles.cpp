// Typed field handles: the kind each module asks for is checked at start-up, and a handle finds its
// field again after particles are appended or removed and on another Particles object.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/scheduler.hpp>
#include <adaptsph/setup.hpp>
#include <adaptsph/simulation.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace adaptsph;

namespace {

// ---- kinds at start-up, through the deck path ----

// Reads the field its `field` parameter names as the kind its `kind` parameter names.
class ReadsAs : public Module {
 public:
  explicit ReadsAs(const ModuleArgs& a) : field_(a.params.string("field")), kind_(a.params.string("kind")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    if (kind_ == "scalar") scalar_ = d.reads<Scalar>(field_);
    if (kind_ == "vector") vector_ = d.reads<Vector>(field_);
    if (kind_ == "tensor") tensor_ = d.reads<Tensor>(field_);
  }

 private:
  std::string field_, kind_;
  FieldReader<Scalar> scalar_;
  FieldReader<Vector> vector_;
  FieldReader<Tensor> tensor_;
};

// Introduces a scalar field of its own.
class HeatSource : public Module {
 public:
  explicit HeatSource(const ModuleArgs&) {}
  void declare(ModuleDeclaration& d) override {
    d.defines({"test_heat", FieldKind::scalar, "a test plugin's field"});
    d.runs_at(Stage::acceleration);
    heat_ = d.writes<Scalar>("test_heat");
  }

 private:
  FieldWriter<Scalar> heat_;
};

std::string deck_with(const std::string& conditions) {
  return R"(
[Problem]
  dimension = 2
  end_time = 1 ms
[]
[Geometry]
  [block]
    type = box
    origin = '0 0'
    size = '1 mm 1 mm'
    spacing = 0.5 mm
    density = 1000 kg/m^3
  []
[]
[Conditions]
  [gravity]
    type = gravity
    acceleration = '0 -9.81 m/s^2'
  []
)" + conditions + R"(
[]
[Integrator]
  type = leapfrog
  dt = 0.1 ms
[]
)";
}

// The start-up errors of a deck, "" when it builds.
std::string build_errors(const std::string& conditions) {
  Registry registry;
  Registrar test_modules;
  Schema reads("condition", "test_reads_as", "reads a field as a given kind");
  reads.string("field", "the field");
  reads.choice("kind", {"scalar", "vector", "tensor"}, "the kind it asks for");
  test_modules.add<ReadsAs>(std::move(reads));
  test_modules.add<HeatSource>(Schema("condition", "test_heat_source", "defines and writes test_heat"));
  registry.add("(test)", nullptr, std::move(test_modules));
  ModuleLoader loader(registry);
  try {
    Deck deck = parse_deck_text(deck_with(conditions), "kinds.deck");
    Plan::build(deck, registry, loader);
  } catch (const InputError& e) {
    return e.diagnostics().format();
  }
  return "";
}

std::string probe(const std::string& field, const std::string& kind) {
  return "  [probe]\n    type = test_reads_as\n    field = " + field + "\n    kind = " + kind + "\n  []\n";
}
const std::string kHeat = "  [heat]\n    type = test_heat_source\n  []\n";

}  // namespace

TEST(FieldHandles, StandardFieldOfAnotherKindIsAnInputErrorNamingModuleAndField) {
  std::string msg = build_errors(probe("density", "vector"));
  EXPECT_NE(msg.find("condition/test_reads_as [Conditions/probe] declares particle field 'density' as a vector, but "
                     "it is a scalar field (a standard field)"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("declare it with <Scalar>"), std::string::npos) << msg;
  EXPECT_EQ(build_errors(probe("density", "scalar")), "");
  EXPECT_EQ(build_errors(probe("velocity", "vector")), "");
}

TEST(FieldHandles, DefinedFieldOfAnotherKindIsAnInputErrorNamingModuleFieldAndDefiner) {
  std::string msg = build_errors(kHeat + probe("test_heat", "tensor"));
  EXPECT_NE(msg.find("condition/test_reads_as [Conditions/probe] declares particle field 'test_heat' as a tensor, "
                     "but it is a scalar field (defined by condition/test_heat_source [Conditions/heat])"),
            std::string::npos)
      << msg;
  EXPECT_EQ(build_errors(kHeat + probe("test_heat", "scalar")), "");
}

// ---- kinds, through the scheduler alone ----

namespace {

class Idle : public Module {};

std::string check(const std::vector<std::pair<std::string, ModuleDeclaration>>& modules) {
  std::vector<Idle> idle(modules.size());
  Scheduler sch;
  for (std::size_t k = 0; k < modules.size(); ++k) sch.add(idle[k], modules[k].second, modules[k].first);
  return sch.check_fields({"position", "velocity", "mass", "h"}).format();
}

}  // namespace

TEST(FieldHandles, TypedFieldNothingDefinesIsAnErrorUnlessReadIfPresent) {
  ModuleDeclaration writer, optional;
  writer.runs_at(Stage::strength);
  writer.writes<Scalar>("no_such_field");
  std::string msg = check({{"strength/test [Materials/m/Strength]", writer}});
  EXPECT_NE(msg.find("strength/test [Materials/m/Strength] declares particle field 'no_such_field' as a scalar, but no "
                     "module defines it and it is not a standard field"),
            std::string::npos)
      << msg;
  optional.runs_at(Stage::output);
  optional.reads_if_present<Scalar>("no_such_field");
  EXPECT_EQ(check({{"output/test [Outputs/x]", optional}}), "");
}

TEST(FieldHandles, ReadIfPresentIsKindCheckedButNeitherRequiredNorAllocated) {
  ModuleDeclaration wrong, right;
  wrong.runs_at(Stage::output);
  wrong.reads_if_present<Vector>("von_mises");
  std::string msg = check({{"output/test [Outputs/x]", wrong}});
  EXPECT_NE(msg.find("output/test [Outputs/x] declares particle field 'von_mises' as a vector"), std::string::npos)
      << msg;
  right.runs_at(Stage::output);
  right.reads_if_present<Scalar>("von_mises");
  EXPECT_EQ(check({{"output/test [Outputs/x]", right}}), "") << "von_mises is read if present, not required";
  Idle m;
  Scheduler sch;
  sch.add(m, right, "output/test [Outputs/x]");
  EXPECT_TRUE(sch.fields().empty()) << "a field read if present is not allocated";
}

TEST(FieldHandles, DeclarationsRecordTheSameReadsAndWritesAsNames) {
  ModuleDeclaration d;
  d.runs_at(Stage::strength);
  d.reads<Tensor>("velocity_gradient");
  d.updates<Tensor>("stress");
  d.writes<Scalar>("von_mises");
  d.initialises<Scalar>("density");
  ASSERT_EQ(d.stages().size(), 1u);
  EXPECT_EQ(d.stages()[0].reads, (std::vector<std::string>{"velocity_gradient", "stress"}));
  EXPECT_EQ(d.stages()[0].writes, (std::vector<std::string>{"stress", "von_mises"}));
  EXPECT_EQ(d.initialised(), (std::vector<std::string>{"density"}));
  EXPECT_TRUE(d.reads_when_called().empty());
}

// A coarsening strategy reads outside any stage of its own: checked like a stage's reads.
TEST(FieldHandles, ReadsBeforeAnyStageAreReadsWhenCalledAndChecked) {
  ModuleDeclaration strategy;
  strategy.reads<Scalar>("plastic_strain");
  EXPECT_TRUE(strategy.stages().empty());
  EXPECT_EQ(strategy.reads_when_called(), (std::vector<std::string>{"plastic_strain"}));
  std::string msg = check({{"coarsening_strategy/test [Coarsening/Strategy]", strategy}});
  EXPECT_NE(msg.find("coarsening_strategy/test [Coarsening/Strategy] reads particle field 'plastic_strain', but no "
                     "module writes it"),
            std::string::npos)
      << msg;
  ModuleDeclaration writer;
  EXPECT_THROW(writer.writes<Scalar>("plastic_strain"), std::logic_error) << "a write belongs to a stage";
}

// ---- handles at run time ----

namespace {

// Adds its velocity to its acceleration, through handles only.
class AddVelocity : public Module {
 public:
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    v_ = d.reads<Vector>("velocity");
    a_ = d.writes<Vector>("acceleration");
  }
  void run(Stage, Simulation& sim) override { apply(sim.particles); }
  void apply(Particles& p) {
    const double* v = v_.in(p);
    double* a = a_.in(p);
    for (std::size_t k = 0; k < p.size() * static_cast<std::size_t>(p.dimension()); ++k) a[k] += v[k];
  }
  FieldReader<Vector> v_;
  FieldWriter<Vector> a_;
};

Particles moving(std::size_t n, double speed) {
  Particles p(2);
  p.add_field(*find_standard_field("acceleration"));
  p.append(n);
  double* v = p.field("velocity").data.data();
  for (std::size_t k = 0; k < 2 * n; ++k) v[k] = speed;
  return p;
}

}  // namespace

TEST(FieldHandles, FollowTheDataWhenParticlesAreAppendedOrRemoved) {
  AddVelocity m;
  ModuleDeclaration d;
  m.declare(d);
  Particles p = moving(3, 1.0);
  m.apply(p);
  const double* before = p.field("acceleration").data.data();
  p.append(1000);  // reallocates every field
  ASSERT_NE(p.field("acceleration").data.data(), before);
  EXPECT_EQ(m.a_.in(p), p.field("acceleration").data.data());
  EXPECT_EQ(m.v_.in(p), p.field("velocity").data.data());
  m.apply(p);
  EXPECT_EQ(p.field("acceleration").data[0], 2.0);
  EXPECT_EQ(p.field("acceleration").data[2 * 1002 + 1], 0.0) << "appended particles are at rest";

  std::vector<char> drop(p.size(), 0);
  drop[0] = 1;
  p.remove(drop);
  p.field("velocity").data.assign(p.size() * 2, 5.0);
  p.field("acceleration").data.shrink_to_fit();  // the same size, new storage
  EXPECT_EQ(m.a_.in(p), p.field("acceleration").data.data());
  m.apply(p);
  EXPECT_EQ(p.field("acceleration").data[0], 7.0);  // the second particle of before: 2 + 5
  EXPECT_EQ(p.field("acceleration").data.back(), 5.0);
}

TEST(FieldHandles, OneModuleOnTwoParticleSetsWritesEachItsOwn) {
  AddVelocity m;
  ModuleDeclaration d;
  m.declare(d);
  Particles slow = moving(4, 1.0), fast = moving(4, 10.0);
  m.apply(slow);
  m.apply(fast);
  m.apply(slow);
  EXPECT_EQ(slow.field("acceleration").data, std::vector<double>(8, 2.0));
  EXPECT_EQ(fast.field("acceleration").data, std::vector<double>(8, 10.0));
  EXPECT_EQ(m.a_.in(fast), fast.field("acceleration").data.data());
}

// A Particles object that takes another's state (a copy or a move into it) has new field storage
// at the same address: the handle must not keep the storage it found before.
TEST(FieldHandles, FindTheFieldAgainAfterParticlesAreReassigned) {
  AddVelocity m;
  ModuleDeclaration d;
  m.declare(d);
  Particles p = moving(4, 1.0);
  m.apply(p);
  Particles q = p;  // q's state is p's
  q.field("velocity").data.assign(8, 3.0);
  p = std::move(q);
  EXPECT_EQ(m.a_.in(p), p.field("acceleration").data.data());
  m.apply(p);
  EXPECT_EQ(p.field("acceleration").data, std::vector<double>(8, 4.0));

  Particles r = p;
  r.field("velocity").data.assign(8, -4.0);
  p = r;
  EXPECT_EQ(m.v_.in(p), p.field("velocity").data.data());
  m.apply(p);
  EXPECT_EQ(p.field("acceleration").data, std::vector<double>(8, 0.0));
}

TEST(FieldHandles, ReadIfPresentGivesNullUntilTheFieldExists) {
  ModuleDeclaration d;
  d.runs_at(Stage::output);
  FieldReader<Scalar> e = d.reads_if_present<Scalar>("internal_energy");
  Particles p(3);
  p.append(2);
  EXPECT_EQ(e.in(p), nullptr);
  EXPECT_EQ(e.components(p), 0);
  p.add_field(*find_standard_field("internal_energy"));
  EXPECT_EQ(e.in(p), p.field("internal_energy").data.data());
  EXPECT_EQ(e.components(p), 1);
}

TEST(FieldHandles, ComponentsFollowTheKindAndDimension) {
  ModuleDeclaration d;
  d.runs_at(Stage::strength);
  auto stress = d.reads<Tensor>("stress");
  auto velocity = d.reads<Vector>("velocity");
  auto any = d.reads<AnyKind>("stress");
  EXPECT_EQ(d.typed_fields().size(), 2u) << "a field of any kind is not kind-checked";
  for (int dim : {2, 3}) {
    Particles p(dim);
    p.add_field(*find_standard_field("stress"));
    p.append(1);
    EXPECT_EQ(stress.components(p), dim * dim);
    EXPECT_EQ(any.components(p), dim * dim);
    EXPECT_EQ(velocity.components(p), dim);
  }
  FieldReader<Scalar> undeclared;
  EXPECT_FALSE(undeclared.declared());
  Particles p(2);
  EXPECT_THROW(undeclared.in(p), std::logic_error);
}
