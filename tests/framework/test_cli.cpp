// The adaptsph command line, run the way a user runs it.
#include "../support/shell.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using Result = adaptsph::testing::ShellResult;
using adaptsph::testing::shell_quote;

// A shell command line, with its exit status and what it wrote to stdout and stderr.
Result sh_raw(const std::string& command) { return adaptsph::testing::run_shell(command + " 2>&1"); }

Result sh(const std::string& args) { return sh_raw(shell_quote(ADAPTSPH_EXE) + " " + args); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("adaptsph-cli-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small, fast deck (free particles under gravity) for the command-line behaviour.
const std::string kSimpleDeck = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/verification/thrown-block.deck";

}  // namespace

TEST(Cli, ListShowsEveryModuleWithItsCategory) {
  Result r = sh("list");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* line : {"geometry:", "condition:", "integrator:", "output:"})
    EXPECT_NE(r.output.find(line), std::string::npos) << r.output;
  for (const char* name : {"box", "gravity", "initial_velocity", "leapfrog", "vtk"})
    EXPECT_NE(r.output.find(std::string("  ") + name + " "), std::string::npos) << name << "\n" << r.output;
  Result only = sh("list output");
  EXPECT_EQ(only.status, 0);
  EXPECT_EQ(only.output.find("geometry:"), std::string::npos) << only.output;
  Result bad = sh("list outputs");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("did you mean 'output'"), std::string::npos) << bad.output;
}

TEST(Cli, DescribeShowsEveryParameter) {
  Result r = sh("describe box");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* p : {"origin", "size", "spacing", "density", "smoothing_length_factor", "real (density, kg/m^3)",
                        "default: required", "default: 1.2"})
    EXPECT_NE(r.output.find(p), std::string::npos) << p << "\n" << r.output;
  EXPECT_EQ(sh("describe geometry/box").output, r.output);
  Result miss = sh("describe bxo");
  EXPECT_EQ(miss.status, 1);
  EXPECT_NE(miss.output.find("did you mean 'box'"), std::string::npos) << miss.output;
}

TEST(Cli, CheckAcceptsTheQuickstartDeck) {
  Result r = sh("check " + kSimpleDeck);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos);
}

TEST(Cli, OverridesChangeTheRunWithoutEditingTheDeck) {
  fs::path out = temp_dir("override");
  Result r = sh("run " + kSimpleDeck + " Problem/output_directory=" + out.string() +
                " Problem/end_time=0.1s Outputs/particles/interval=50ms");
  ASSERT_EQ(r.status, 0) << r.output;
  std::string pvd = read(out / "particles.pvd");
  // t = 0, 0.05, 0.1: three files.
  const std::regex dataset("<DataSet ");
  std::ptrdiff_t frames = std::distance(std::sregex_iterator(pvd.begin(), pvd.end(), dataset), std::sregex_iterator());
  EXPECT_EQ(frames, 3) << pvd;
  EXPECT_TRUE(fs::exists(out / "particles_000002.vtp"));
  EXPECT_TRUE(fs::exists(out / "timing.csv"));
  EXPECT_NE(r.output.find("Wall time per stage and module"), std::string::npos);
  EXPECT_NE(r.output.find("condition/gravity [Conditions/gravity]"), std::string::npos) << r.output;
  fs::remove_all(out);
}

// Into a pipe, `run` writes plain progress lines: the first before the first step, the last at the
// end time (test_progress.cpp has the throttling).
TEST(Cli, RunIntoAPipeShowsProgressLines) {
  fs::path out = temp_dir("progress");
  Result r = sh("run " + kSimpleDeck + " Problem/output_directory=" + out.string() +
                " Problem/end_time=0.1s Outputs/particles/interval=50ms");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nstep 0, t = 0 s (0.0 %), 500 particles\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nstep 100, t = 0.1 s (100.0 %), dt = 0.001 s, 500 particles\n"), std::string::npos)
      << r.output;
  EXPECT_LT(r.output.find("step 0,"), r.output.find("Finished: 100 steps")) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << "no terminal redraws in a pipe";
  EXPECT_EQ(r.output.find("children"), std::string::npos) << "the deck does not adapt";
  fs::remove_all(out);
}

// A run killed half-way has written its log so far: the output is flushed as it goes (into a
// pipe, stdout is otherwise buffered until the process exits, and a killed process never does).
TEST(Cli, AKilledRunHasWrittenItsLogSoFar) {
  fs::path out = temp_dir("killed");
  // About 1e8 steps: it runs until killed, 3 s in.
  Result r = sh_raw("timeout -s KILL 3 " + std::string(ADAPTSPH_EXE) + " run " + kSimpleDeck +
                    " Problem/output_directory=" + out.string() + " Problem/end_time=1e5s Outputs/particles/interval=1e5s");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Running 'thrown-block': 500 particles, 2D"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("step 0, t = 0 s (0.0 %), 500 particles"), std::string::npos) << r.output;
  fs::remove_all(out);
}

TEST(Cli, BadOverrideIsAnInputError) {
  Result r = sh("check " + kSimpleDeck + " Outputs/partcles/interval=1ms");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("<command line, override 1>:1:9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'particles'"), std::string::npos) << r.output;
}

// An override that sets a type adds the module block, and the blocks it sits in: the benchmark
// scene has no [Outputs] at all.
TEST(Cli, AnOverrideThatSetsATypeAddsTheBlock) {
  const std::string deck = std::string(ADAPTSPH_SOURCE_DIR) + "/tools/benchmarks/block-2d.deck";
  Result added = sh("check " + deck + " Geometry/block/spacing=1mm Outputs/h/type=history Outputs/h/every=10");
  EXPECT_EQ(added.status, 0) << added.output;
  // Another key first is still an error: the block is not there yet.
  Result early = sh("check " + deck + " Outputs/h/every=10 Outputs/h/type=history");
  EXPECT_EQ(early.status, 1) << early.output;
  EXPECT_NE(early.output.find("the deck has no block [Outputs]"), std::string::npos) << early.output;
  Result misspelt = sh("check " + deck + " Outptus/h/type=history");
  EXPECT_EQ(misspelt.status, 1) << misspelt.output;
  EXPECT_NE(misspelt.output.find("Outptus"), std::string::npos) << misspelt.output;
}

// With a checkpoint output, a run that goes unstable also leaves the state before the failing
// step (output/hdf5_checkpoint before_failure): a checkpoint of the last good step, from which a
// restart reaches the same failure at the same step.
TEST(Cli, UnstableRunLeavesTheStateBeforeTheFailingStep) {
  fs::path out = temp_dir("unstable-checkpoint");
  const std::string args = " Problem/output_directory=" + out.string() +
                           " \"Conditions/throw/velocity=1e307, 0\" Integrator/dt=1e3s Problem/end_time=1e5s"
                           " Outputs/ck/type=hdf5_checkpoint";
  Result r = sh("run " + kSimpleDeck + args);
  EXPECT_EQ(r.status, 2) << r.output;
  const fs::path checkpoint = out / "ck-000000000.h5";  // step 0 is the last good one
  EXPECT_NE(r.output.find("The state before the failing step: " + checkpoint.string()), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(checkpoint)) << r.output;
  Result again = sh("run " + kSimpleDeck + args + " --restart " + out.string());
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find("Restarted 'thrown-block' from " + checkpoint.string() + " at step 0"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("step 1, t = 1000 s: particle id 0 has a non-finite position"), std::string::npos)
      << again.output;
  fs::remove_all(out);
}

TEST(Cli, UnstableRunStopsWithDiagnosisAndKeepsOutput) {
  fs::path out = temp_dir("unstable");
  // A velocity near the largest double overflows the position within a few steps.
  Result r = sh("run " + kSimpleDeck + " Problem/output_directory=" + out.string() +
                " \"Conditions/throw/velocity=1e307, 0\" Integrator/dt=1e3s Problem/end_time=1e5s");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("non-finite position"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "particles.pvd")) << "what was written before the failure stays readable";
  EXPECT_NE(read(out / "particles.pvd").find("particles_000000.vtp"), std::string::npos);
  fs::remove_all(out);
}

TEST(Cli, UnknownCommandAndMissingDeck) {
  Result r = sh("chek deck");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("did you mean 'check'"), std::string::npos) << r.output;
  Result m = sh("check /nonexistent/deck.deck");
  EXPECT_EQ(m.status, 1);
  EXPECT_NE(m.output.find("cannot open deck file '/nonexistent/deck.deck'"), std::string::npos) << m.output;
}

// Each command has its own options: a misspelt one is answered with the nearest option of that
// command, and one that belongs to another command says which.
TEST(Cli, UnknownOptionNamesTheNearestOptionOfThatCommand) {
  Result r = sh("pattern --kernel gaussian --pattern hexagonal --center --eps 0.6667 --alpha 0.95");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("unknown option '--center' for 'pattern'; did you mean '--centre'?"), std::string::npos)
      << r.output;
  Result path = sh("check " + kSimpleDeck + " --modul-path /tmp");
  EXPECT_EQ(path.status, 1) << path.output;
  EXPECT_NE(path.output.find("unknown option '--modul-path' for 'check'; did you mean '--module-path'?"),
            std::string::npos)
      << path.output;
  Result other = sh("list --kernel gaussian");
  EXPECT_EQ(other.status, 1) << other.output;
  EXPECT_NE(other.output.find("unknown option '--kernel' for 'list'"), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("'--kernel' is an option of 'pattern' and 'pattern-map'"), std::string::npos)
      << other.output;
  // No prefix guessing: --eps is not taken for pattern-map's --eps-range.
  Result prefix = sh("pattern-map --kernel gaussian --pattern cubical --eps 0.5 -o /dev/null");
  EXPECT_EQ(prefix.status, 1) << prefix.output;
  EXPECT_NE(prefix.output.find("unknown option '--eps' for 'pattern-map'"), std::string::npos) << prefix.output;
  EXPECT_NE(prefix.output.find("'--eps' is an option of 'pattern'"), std::string::npos) << prefix.output;
  Result nothing_near = sh("list --frobnicate");
  EXPECT_EQ(nothing_near.status, 1) << nothing_near.output;
  EXPECT_EQ(nothing_near.output.find("did you mean"), std::string::npos) << nothing_near.output;
  EXPECT_NE(nothing_near.output.find("options of 'list': --help, --version, --module-path"), std::string::npos)
      << nothing_near.output;
}

TEST(Cli, UnknownCommandNamesTheNearestCommand) {
  Result r = sh("pattern-mpa --kernel gaussian");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("unknown command 'pattern-mpa'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'pattern-map'?"), std::string::npos) << r.output;
  Result far = sh("simulate deck");
  EXPECT_EQ(far.status, 1) << far.output;
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
  Result early = sh("--kernel gaussian pattern");
  EXPECT_EQ(early.status, 1) << early.output;
  EXPECT_NE(early.output.find("the option '--kernel' comes before the command"), std::string::npos) << early.output;
}

TEST(Cli, EachCommandHasItsOwnHelp) {
  for (const char* args : {"help pattern", "pattern --help"}) {
    Result r = sh(args);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("options of 'pattern'"), std::string::npos) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("--alpha arg"), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("--eps-range"), std::string::npos) << "pattern-map's option\n" << r.output;
  }
  Result all = sh("help");
  EXPECT_EQ(all.status, 0) << all.output;
  for (const char* command : {"  run DECK", "  check DECK", "  list [CATEGORY]", "  describe NAME", "  docs [-o FILE]",
                              "  pattern --kernel K", "  pattern-map --kernel K", "  help [COMMAND]"})
    EXPECT_NE(all.output.find(command), std::string::npos) << command << "\n" << all.output;
}

TEST(Cli, DocsMatchTheCommittedReference) {
  fs::path out = temp_dir("docs") / "modules.md";
  Result r = sh("docs -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::string fresh = read(out);
  std::string committed = read(fs::path(ADAPTSPH_SOURCE_DIR) / "docs" / "modules.md");
  EXPECT_EQ(fresh, committed) << "docs/modules.md is out of date; regenerate it with:\n  build/bin/adaptsph docs -o "
                                 "docs/modules.md";
  fs::remove_all(out.parent_path());
}

// An error a module raises while the run is set up is reported like any deck error, with exit 1:
// the exception outlives the module library that threw it.
TEST(Cli, ModuleErrorDuringSetupIsAnInputError) {
  fs::path out = temp_dir("setup-error");
  Result r = sh("run " + kSimpleDeck + " Problem/output_directory=" + out.string() +
                " \"Outputs/particles/fields=velocity no_such_field\"");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("this scene has no particle field 'no_such_field'"), std::string::npos) << r.output;
  fs::remove_all(out);
}

// A block thrown up under gravity, its history with reductions over the block (the reductions and
// enable tests below).
constexpr const char* kThrownBlock = R"(on = true
[Problem]
  dimension = 2
  end_time = 0.1 s
[]
[Geometry]
  [block]
    type = box
    origin = '0 0'
    size = '4 mm 2 mm'
    spacing = 1 mm
    density = 1000 kg/m^3
  []
[]
[Conditions]
  [throw]
    type = initial_velocity
    enable = ${on}
    velocity = '0, 2'
  []
  [gravity]
    type = gravity
    acceleration = '0 -9.81 m/s^2'
  []
[]
[Integrator]
  type = leapfrog
  dt = 1 ms
[]
[Outputs]
  [history]
    type = history
    interval = 50 ms
    reductions = 'mean:velocity_y:block sum:mass:block min:position_x:block max:position_x:block:position_x<2e-3 sum:mass:block:position_x>3e-3 sum:mass:block:velocity_y>5'
  []
[]
)";

// output/history with user-defined reductions over a group, checked against the ballistic
// solution (leapfrog is exact for uniform gravity): mean v_y = v0 - g t; filtered reductions
// keep only the lattice columns their condition selects (x = 0.5, 1.5, 2.5, 3.5 mm).
TEST(Cli, HistoryReductionsOverAGroup) {
  fs::path dir = temp_dir("reductions");
  std::ofstream(dir / "r.deck") << kThrownBlock;
  Result r = sh("run " + (dir / "r.deck").string() + " Problem/output_directory=" + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir / "out" / "history.csv");
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_NE(header.find(",mean:velocity_y:block,sum:mass:block,min:position_x:block,max:position_x:block:position_x<2e-3,"
                        "sum:mass:block:position_x>3e-3,sum:mass:block:velocity_y>5"),
            std::string::npos)
      << header;
  while (std::getline(in, line)) last = line;
  std::vector<double> cols;
  std::stringstream ss(last);
  for (std::string c; std::getline(ss, c, ',');) cols.push_back(std::stod(c));
  ASSERT_GE(cols.size(), 6u);
  const std::size_t n = cols.size();
  EXPECT_NEAR(cols[0], 0.1, 1e-12);
  EXPECT_NEAR(cols[n - 6], 2.0 - 9.81 * 0.1, 1e-12);
  EXPECT_NEAR(cols[n - 5], 8 * 1000 * 1e-6, 1e-15);
  EXPECT_NEAR(cols[n - 4], 0.0005, 1e-15);
  EXPECT_NEAR(cols[n - 3], 0.0015, 1e-15);       // the two columns left of x = 2 mm: the second one
  EXPECT_NEAR(cols[n - 2], 2 * 1000 * 1e-6, 1e-15);  // the last column, two particles
  EXPECT_EQ(cols[n - 1], 0.0);                       // nothing is that fast: a filter nobody passes gives 0
  Result bad = sh("check " + (dir / "r.deck").string() + " Problem/output_directory=" + (dir / "out").string());
  EXPECT_EQ(bad.status, 0) << bad.output;
  Result wrong = sh("run " + (dir / "r.deck").string() + " Problem/output_directory=" + (dir / "out").string() +
                    " Outputs/history/reductions=avg:velocity_y:block");
  EXPECT_EQ(wrong.status, 1) << wrong.output;
  EXPECT_NE(wrong.output.find("unknown operation 'avg'"), std::string::npos) << wrong.output;
  Result bad_filter = sh("check " + (dir / "r.deck").string() + " Outputs/history/reductions=max:position_x:block:mass=1");
  EXPECT_EQ(bad_filter.status, 1) << bad_filter.output;
  EXPECT_NE(bad_filter.output.find("the filter 'mass=1' is not field>value or field<value"), std::string::npos)
      << bad_filter.output;
  Result bad_field = sh("run " + (dir / "r.deck").string() + " Problem/output_directory=" + (dir / "out").string() +
                         " 'Outputs/history/reductions=max:position_x:block:strain>1'");  // quoted: > is a shell redirection
  EXPECT_EQ(bad_field.status, 1) << bad_field.output;
  EXPECT_NE(bad_field.output.find("this scene has no particle field or component 'strain'"), std::string::npos) << bad_field.output;
  fs::remove_all(dir);
}

// output/summary: the line at the end of the run, a reduction in the deck's unit against a
// reference (the ballistic solution: mean v_y = v0 - g t = 1.019 m/s at t = 0.1 s, printed in mm/s),
// after the timing table; its mistakes are input errors with their place in the deck.
TEST(Cli, SummaryLineAgainstAReference) {
  fs::path dir = temp_dir("summary");
  std::string deck = kThrownBlock;
  deck.insert(deck.find("[Outputs]\n") + 10, R"(  [rise]
    type = summary
    of = 'mean:velocity_y:block'
    label = 'mean rise speed'
    unit = mm/s
    reference = '1000 mm/s'
    reference_label = 'a guess'
  []
)");
  std::ofstream(dir / "s.deck") << deck;
  const std::string run = "run " + (dir / "s.deck").string() + " Problem/output_directory=" + (dir / "out").string();
  Result r = sh(run);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("mean rise speed: 1019 mm/s; reference 1000 mm/s (a guess), error +1.9 %\n"), std::string::npos)
      << r.output;
  EXPECT_LT(r.output.find("Wall time per stage"), r.output.find("mean rise speed")) << r.output;
  EXPECT_NE(r.output.find("Finished: 100 steps to t = 0.1 s in"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wall time; 8 particles\n"), std::string::npos) << r.output;  // no adaptivity: no counters

  Result unit = sh(run + " Outputs/rise/unit=furlong");
  EXPECT_EQ(unit.status, 1) << unit.output;
  EXPECT_NE(unit.output.find("<command line, override 2>:1:"), std::string::npos) << unit.output;  // where it was set
  EXPECT_NE(unit.output.find("'unit': 'furlong' is not a unit"), std::string::npos) << unit.output;
  Result dimension = sh(run + " 'Outputs/rise/reference=2 s'");
  EXPECT_EQ(dimension.status, 1) << dimension.output;
  EXPECT_NE(dimension.output.find("'reference': is a time, but 'unit' mm/s is a velocity"), std::string::npos)
      << dimension.output;
  Result group = sh(run + " Outputs/rise/of=max:velocity_y:blok");
  EXPECT_EQ(group.status, 1) << group.output;
  EXPECT_NE(group.output.find("[Outputs/rise] 'of': 'max:velocity_y:blok': there is no particle group 'blok'"),
            std::string::npos)
      << group.output;
  fs::remove_all(dir);
}

// A small steel block (50 particles) with the SPH scheme: Poisson's ratio nu sets the sound speed
// and so the CFL step, end time 10 ms.
std::string steel_block(double nu, const std::string& integrator = "  type = leapfrog\n") {
  return "nu = " + std::to_string(nu) + R"(
[Problem]
  dimension = 2
  end_time = 10 ms
[]
[Kernel]
  type = wendland_c4
[]
[Geometry]
  [block]
    type = box
    origin = '0 0'
    size = '10 mm 5 mm'
    spacing = 1 mm
    density = 7800 kg/m^3
  []
[]
[Materials]
  [steel]
    density = 7800 kg/m^3
    youngs_modulus = 200 GPa
    poisson_ratio = ${nu}
    [EOS]
      type = mie_gruneisen
    []
    [Strength]
      type = elastic
    []
  []
[]
[Integrator]
)" + integrator + "[]\n";
}

// `check` sets the deck up, evaluates the forces once and estimates the run from its first time
// step: nu = 0.3 gives about 1.3e5 steps, nu = 0.4999 a sound speed 35 times higher and a warning,
// before anyone waits for the run. The numbers are checked against the longitudinal sound speed
// c = sqrt((K + 4 G / 3) / rho) with K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)).
TEST(Cli, CheckWarnsWhenTheTimeStepMakesTheRunVeryLong) {
  fs::path dir = temp_dir("estimate");
  std::ofstream(dir / "normal.deck") << steel_block(0.3);
  std::ofstream(dir / "stiff.deck") << steel_block(0.4999);
  const std::string out = " Problem/output_directory=" + (dir / "out").string();
  auto number_after = [](const std::string& text, const std::string& label) {
    const std::size_t at = text.find(label);
    return at == std::string::npos ? std::nan("") : std::stod(text.substr(at + label.size()));
  };

  Result normal = sh("check " + (dir / "normal.deck").string() + out);
  EXPECT_EQ(normal.status, 0) << normal.output;
  EXPECT_NE(normal.output.find("normal.deck: ok ("), std::string::npos) << normal.output;
  EXPECT_NE(normal.output.find("estimate: 50 particles, first time step "), std::string::npos) << normal.output;
  EXPECT_NE(normal.output.find("(the SPH scheme (CFL))"), std::string::npos) << normal.output;
  const double steps = number_after(normal.output, "(the SPH scheme (CFL)), ");
  EXPECT_GT(steps, 5e4) << normal.output;
  EXPECT_LT(steps, 1e6) << normal.output;
  EXPECT_EQ(normal.output.find("warning"), std::string::npos) << normal.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << "check writes nothing into the deck's output directory";

  Result stiff = sh("check " + (dir / "stiff.deck").string() + out);
  EXPECT_EQ(stiff.status, 0) << "a warning, not an error\n" << stiff.output;
  EXPECT_NE(stiff.output.find("stiff.deck: ok ("), std::string::npos) << stiff.output;
  EXPECT_NE(stiff.output.find("warning: the run will be very long: about "), std::string::npos) << stiff.output;
  EXPECT_GT(number_after(stiff.output, "warning: the run will be very long: about "), 1e6) << stiff.output;
  EXPECT_NE(stiff.output.find("limited by the SPH scheme (CFL): the sound speed is up to "), std::string::npos)
      << stiff.output;
  const double E = 200e9, nu = 0.4999, rho = 7800;
  const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  EXPECT_NEAR(number_after(stiff.output, "the sound speed is up to "), std::sqrt((K + 4 * G / 3) / rho), 0.01 * 2.07e5)
      << stiff.output;
  EXPECT_NE(stiff.output.find("[Materials/steel/EOS]"), std::string::npos) << "names what sets c\n" << stiff.output;
  EXPECT_NE(stiff.output.find("Poisson's ratio near 0.5"), std::string::npos) << stiff.output;
  EXPECT_FALSE(fs::exists(dir / "out"));

  // A fixed step and a huge end time: the integrator is what limits.
  Result huge = sh("check " + kSimpleDeck + " Problem/end_time=1e4s" + out);
  EXPECT_EQ(huge.status, 0) << huge.output;
  EXPECT_NE(huge.output.find("about 1e+07 time steps and 5e+09 particle-steps"), std::string::npos) << huge.output;
  EXPECT_NE(huge.output.find("limited by integrator/leapfrog [Integrator]"), std::string::npos) << huge.output;
  Result capped = sh("check " + kSimpleDeck + " Problem/end_time=1e4s Problem/max_steps=1000" + out);
  EXPECT_EQ(capped.status, 0) << capped.output;
  EXPECT_NE(capped.output.find("1e+03 steps to Problem/max_steps"), std::string::npos) << capped.output;
  EXPECT_EQ(capped.output.find("warning"), std::string::npos) << capped.output;

  // Nothing limits the step (no SPH scheme, no dt): run() would stop at once, check says why.
  std::string without_dt = kThrownBlock;
  without_dt.erase(without_dt.find("  dt = 1 ms\n"), 12);
  std::ofstream(dir / "no-dt.deck") << without_dt;
  Result no_dt = sh("check " + (dir / "no-dt.deck").string() + out);
  EXPECT_EQ(no_dt.status, 0) << no_dt.output;
  EXPECT_NE(no_dt.output.find("warning: cannot estimate the run's length: no module limits the time step"),
            std::string::npos)
      << no_dt.output;
  fs::remove_all(dir);
}

// 'enable = false' leaves a module block out of the run: without the throw the block falls from
// rest; a value that is not a boolean is an error at the value.
TEST(Cli, EnableFalseLeavesABlockOut) {
  fs::path dir = temp_dir("enable");
  std::ofstream(dir / "e.deck") << kThrownBlock;
  auto last_velocity = [&](const std::string& args) {
    Result r = sh("run " + (dir / "e.deck").string() + " Problem/output_directory=" + (dir / "out").string() + " " + args);
    EXPECT_EQ(r.status, 0) << r.output;
    std::ifstream in(dir / "out" / "history.csv");
    std::string line, last;
    while (std::getline(in, line)) last = line;
    std::vector<double> cols;
    std::stringstream ss(last);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(std::stod(c));
    return cols.size() < 6 ? std::nan("") : cols[cols.size() - 6];  // mean:velocity_y:block
  };
  EXPECT_NEAR(last_velocity(""), 2.0 - 9.81 * 0.1, 1e-12);
  EXPECT_NEAR(last_velocity("on=false"), -9.81 * 0.1, 1e-12);
  EXPECT_NEAR(last_velocity("Conditions/throw/enable=no"), -9.81 * 0.1, 1e-12);
  Result bad = sh("check " + (dir / "e.deck").string() + " Conditions/throw/enable=maybe");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("[Conditions/throw] 'enable': 'maybe' is not a boolean"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}
