// The scheduler: stage order, the start-up report of fields nobody provides, timing.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/scheduler.hpp>
#include <adaptsph/setup.hpp>
#include <adaptsph/simulation.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

// A module that records when it runs.
class Recorder : public Module {
 public:
  Recorder(std::string name, std::vector<std::string>& log, ModuleDeclaration decl)
      : name_(std::move(name)), log_(log), decl_(std::move(decl)) {}
  void declare(ModuleDeclaration& d) override { d = decl_; }
  void run(Stage s, Simulation&) override { log_.push_back(name_ + "@" + to_string(s)); }

 private:
  std::string name_;
  std::vector<std::string>& log_;
  ModuleDeclaration decl_;
};

Simulation make_sim() {
  ProblemSettings s;
  s.dimension = 2;
  return Simulation(s, DeckVariables{});
}

}  // namespace

TEST(Scheduler, RunsStagesInPipelineOrderWhateverTheDeckOrder) {
  std::vector<std::string> log;
  ModuleDeclaration out_decl, force_decl, eos_decl;
  out_decl.runs_at(Stage::output);
  force_decl.runs_at(Stage::acceleration).writes<Vector>("acceleration");
  eos_decl.runs_at(Stage::equation_of_state).writes<Scalar>("pressure");
  Recorder out("out", log, out_decl), force("force", log, force_decl), eos("eos", log, eos_decl);
  Scheduler sch;
  for (Module* m : {static_cast<Module*>(&out), static_cast<Module*>(&force), static_cast<Module*>(&eos)}) {
    ModuleDeclaration d;
    m->declare(d);
    sch.add(*m, d, "m");
  }
  Simulation sim = make_sim();
  for (const StageInfo& s : kStages) sch.run_stage(s.stage, sim);
  EXPECT_EQ(log, (std::vector<std::string>{"eos@equation_of_state", "force@acceleration", "out@output"}));
}

TEST(Scheduler, ReportsEveryFieldReadButNeverWritten) {
  std::vector<std::string> log;
  ModuleDeclaration strength, damage, fine;
  strength.runs_at(Stage::strength);
  strength.reads<Scalar>("density");
  strength.reads<Tensor>("stress");
  strength.writes<Scalar>("von_mises");
  damage.runs_at(Stage::damage);
  damage.reads<Scalar>("plastic_strain");
  damage.reads<Scalar>("von_mises");
  fine.initialises<Scalar>("density");
  Recorder a("a", log, strength), b("b", log, damage), c("c", log, fine);
  Scheduler sch;
  sch.add(a, strength, "strength/test [Materials/steel/Strength]");
  sch.add(b, damage, "damage/test [Materials/steel/Damage]");
  sch.add(c, fine, "geometry/test [Geometry/block]");
  Diagnostics d = sch.check_fields({"position"});
  ASSERT_EQ(d.error_count(), 2) << d.format();
  std::string msg = d.format();
  EXPECT_NE(msg.find("stage 'strength': strength/test [Materials/steel/Strength] reads particle field 'stress', but no "
                     "module writes it"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("stage 'damage': damage/test [Materials/steel/Damage] reads particle field 'plastic_strain'"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find("'von_mises'"), std::string::npos) << "von_mises is written by the strength module";
  EXPECT_EQ(msg.find("'density'"), std::string::npos) << "density is initialised by the geometry";
}

TEST(Scheduler, AllocatesOnlyDeclaredFields) {
  std::vector<std::string> log;
  ModuleDeclaration d;
  d.runs_at(Stage::acceleration).writes<Vector>("acceleration");
  d.defines({"my_field", FieldKind::vector, "a plugin's field"});
  Recorder r("r", log, d);
  Scheduler sch;
  sch.add(r, d, "r");
  std::vector<std::string> names;
  for (const auto& f : sch.fields()) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"acceleration", "my_field"}));
}

TEST(Scheduler, TimingCountsCallsAndWritesCsv) {
  std::vector<std::string> log;
  ModuleDeclaration d;
  d.runs_at(Stage::monitors);
  Recorder r("r", log, d);
  Scheduler sch;
  sch.add(r, d, "output/test [Outputs/x]");
  Simulation sim = make_sim();
  for (int i = 0; i < 7; ++i) sch.run_stage(Stage::monitors, sim);
  fs::path csv = fs::temp_directory_path() / ("adaptsph-timing-" + std::to_string(::getpid()) + ".csv");
  std::ostringstream table;
  sch.report_timing(table, csv);
  EXPECT_NE(table.str().find("output/test [Outputs/x]"), std::string::npos) << table.str();
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "stage,module,calls,seconds");
  EXPECT_EQ(row.rfind("monitors,\"output/test [Outputs/x]\",7,", 0), 0u) << row;
  fs::remove(csv);
}

// Through the real deck path: an integrator without any force provider.
TEST(Scheduler, DeckWithoutAccelerationProviderIsRefusedAtStartup) {
  const char* text = R"(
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
[Integrator]
  type = leapfrog
  dt = 0.1 ms
[]
)";
  Registry registry;
  ModuleLoader loader(registry);
  Deck deck = parse_deck_text(text, "nofield.deck");
  try {
    Plan::build(deck, registry, loader);
    FAIL() << "the missing acceleration provider must be reported";
  } catch (const InputError& e) {
    std::string msg = e.diagnostics().format();
    EXPECT_NE(msg.find("stage 'predict': integrator/leapfrog [Integrator] reads particle field 'acceleration'"),
              std::string::npos)
        << msg;
  }
}
