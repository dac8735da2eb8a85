// Checkpoint and restart through the executable, as a user runs them (issue 17, items 1, 2, 3 and 5):
//   - Continuation: 2N steps against N steps, a checkpoint, a restart and N more: every history.csv,
//     .vtp and .pvd byte for byte, and the final checkpoints' datasets (particles, bodies, monitors,
//     the modules' state) value for value, with one and with two threads;
//   - SafeRestart: a later end time and an added output continue history.csv without a gap or a
//     repeated row;
//   - BadCheckpoint: missing, truncated, foreign, text, another deck's, another build's: exit 1, a
//     message that says which, the output directory untouched; --force where it applies;
//   - Signal: SIGTERM stops the run with exit 143 and a checkpoint it continues from bit for bit.
// Each run gets its own directory under the temporary directory, removed when the test passes.
#include "../support/shell.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace adaptsph::testing;
namespace fs = std::filesystem;

namespace {

const std::string kDecks = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/";
// Every run has a checkpoint output (by steps only: wall-clock checkpoints would make the runs
// differ) and a vtk output that writes the first and the final state.
const std::string kOutputs =
    "Outputs/ck/type=hdf5_checkpoint Outputs/ck/wall_interval=0 Outputs/zz/type=vtk Outputs/zz/interval=1s";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string checkpoint_name(long long step) {
  char name[32];
  std::snprintf(name, sizeof name, "ck-%09lld.h5", step);
  return name;
}

// A fresh directory for this test, removed when it passes.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("adaptsph-test-" + std::to_string(::getpid()) + "-restart-" + info->test_suite_name() + "-" +
             info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ~Scratch() {
    if (!::testing::Test::HasFailure()) fs::remove_all(root_);
    else std::printf("[ kept     ] %s\n", root_.c_str());
  }
  fs::path operator/(const std::string& name) const { return root_ / name; }

 private:
  fs::path root_;
};

struct RunResult {
  int status = -1;
  std::string log;
};

// The build tree's module index and no user modules, as for every test (ADAPTSPH_TEST_ENV).
const std::string kTestEnv =
    "ADAPTSPH_MODULE_PATH= ADAPTSPH_CACHE_DIR=" + shell_quote(ADAPTSPH_TEST_CACHE_DIR) + " ";

/// `adaptsph run DECK Problem/output_directory=OUT ARGS` with OMP_NUM_THREADS=threads and `env`
/// (NAME=value ...).
RunResult adaptsph(const std::string& deck, const fs::path& out, const std::string& args, int threads = 1,
                   const std::string& env = "") {
  const std::string cmd = kTestEnv + env + " OMP_NUM_THREADS=" + std::to_string(threads) + " " +
                          shell_quote(ADAPTSPH_EXE) + " run " + shell_quote(deck) +
                          " Problem/output_directory=" + shell_quote(out.string()) + " " + args + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  ShellResult sh = run_shell(cmd);
  std::printf("[ run      ] %s %s: %.1f s\n", fs::path(deck).filename().c_str(), args.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return {sh.status, std::move(sh.output)};
}

// --- HDF5 ---------------------------------------------------------------------------------------

// Every dataset of an HDF5 file by its path: its shape and its values' bytes (numbers in the
// file's own type, read as the native one; texts joined by NUL). Empty when the file cannot be read.
std::map<std::string, std::string> datasets(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::map<std::string, std::string> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    ADD_FAILURE() << "cannot open " << file;
    return out;
  }
  std::vector<std::string> names;
  H5Lvisit(
      f, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  for (const auto& name : names) {
    const hid_t o = H5Oopen(f, name.c_str(), H5P_DEFAULT);
    if (o < 0 || H5Iget_type(o) != H5I_DATASET) {
      if (o >= 0) H5Oclose(o);
      continue;
    }
    const hid_t type = H5Dget_type(o), space = H5Dget_space(o);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::string value = "shape";
    for (auto d : dims) value += " " + std::to_string(d);
    value += ": ";
    if (H5Tget_class(type) == H5T_STRING) {
      const hid_t text = H5Tcopy(H5T_C_S1);
      H5Tset_size(text, H5T_VARIABLE);
      H5Tset_cset(text, H5T_CSET_UTF8);
      std::vector<char*> strings(n, nullptr);
      if (n > 0 && H5Dread(o, text, H5S_ALL, H5S_ALL, H5P_DEFAULT, strings.data()) < 0) value += "(unreadable)";
      for (char* s : strings) {
        value += s ? s : "";
        value += '\0';
        H5free_memory(s);
      }
      H5Tclose(text);
    } else {
      const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
      std::string bytes(n * H5Tget_size(native), '\0');
      if (n > 0 && H5Dread(o, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0) value += "(unreadable)";
      value += bytes;
      H5Tclose(native);
    }
    out[name] = value;
    H5Sclose(space);
    H5Tclose(type);
    H5Oclose(o);
  }
  H5Fclose(f);
  return out;
}

// The datasets of two checkpoints that differ, or are in one only, leaving out what names the run
// rather than its state: the deck text and settings (the output directory, max_steps), and the
// checkpoint output's list of the files it wrote (the interrupted run wrote one more).
std::vector<std::string> checkpoint_differences(const fs::path& a, const fs::path& b) {
  static const std::set<std::string> kRunNames = {"deck", "settings/names", "settings/values",
                                                  "modules/Outputs/ck/files"};
  const auto da = datasets(a), db = datasets(b);
  std::vector<std::string> out;
  for (const auto& [name, value] : da) {
    if (kRunNames.count(name)) continue;
    auto it = db.find(name);
    if (it == db.end()) out.push_back(name + " (only in " + a.string() + ")");
    else if (it->second != value) out.push_back(name);
  }
  for (const auto& [name, value] : db)
    if (!kRunNames.count(name) && !da.count(name)) out.push_back(name + " (only in " + b.string() + ")");
  return out;
}

// Replaces a checkpoint's root dataset `name` with the scalar UTF-8 text `value`, as the
// checkpoint writes it.
void replace_text(const fs::path& file, const std::string& name, const std::string& value) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  ASSERT_GE(H5Ldelete(f, name.c_str(), H5P_DEFAULT), 0) << name;
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t set = H5Dcreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const char* data = value.c_str();
  EXPECT_GE(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data), 0);
  H5Dclose(set);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}

// --- Output directories -------------------------------------------------------------------------

// The files a run's outputs write (not timing.csv, whose wall times differ; not the checkpoints,
// compared by their datasets).
std::vector<std::string> output_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string(), ext = e.path().extension().string();
    if (name != "timing.csv" && (ext == ".csv" || ext == ".vtp" || ext == ".pvd" || ext == ".png")) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Every file in a directory, by name, with its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = read_file(e.path());
  return out;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  const auto files = output_files(a);
  EXPECT_EQ(files, output_files(b)) << a << " and " << b << " hold different files";
  EXPECT_NE(std::find(files.begin(), files.end(), "history.csv"), files.end());
  for (const auto& f : files) {
    if (!fs::exists(b / f)) continue;
    EXPECT_TRUE(read_file(a / f) == read_file(b / f)) << f << " differs: " << a << ", " << b;
  }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// --- 1. Bit-identical continuation -------------------------------------------------------------

struct Scene {
  std::string deck, args;
  long long n;  // the checkpoint's step; the runs go to 2n
};

void expect_continuation_identical(const Scene& s, int threads) {
  Scratch dir;
  const fs::path a = dir / "a", b = dir / "b";
  const std::string deck = kDecks + s.deck, args = kOutputs + " " + s.args + " Problem/max_steps=";
  const std::string twice = std::to_string(2 * s.n), once = std::to_string(s.n);
  RunResult whole = adaptsph(deck, a, args + twice, threads);
  ASSERT_EQ(whole.status, 0) << whole.log;
  RunResult first = adaptsph(deck, b, args + once, threads);
  ASSERT_EQ(first.status, 0) << first.log;
  ASSERT_TRUE(fs::exists(b / checkpoint_name(s.n))) << first.log;
  RunResult rest = adaptsph(deck, b, args + twice + " --restart " + shell_quote(b.string()), threads);
  ASSERT_EQ(rest.status, 0) << rest.log;
  EXPECT_NE(rest.log.find("Restarted '"), std::string::npos) << rest.log;
  EXPECT_NE(rest.log.find("at step " + once + ","), std::string::npos) << rest.log;
  EXPECT_NE(whole.log.find("Finished: " + twice + " steps"), std::string::npos) << whole.log;
  EXPECT_NE(rest.log.find("Finished: " + twice + " steps"), std::string::npos) << rest.log;

  expect_same_outputs(a, b);
  const fs::path last = checkpoint_name(2 * s.n);
  ASSERT_TRUE(fs::exists(a / last) && fs::exists(b / last));
  const auto a_sets = datasets(a / last);
  ASSERT_TRUE(a_sets.count("particles/fields/position")) << "no particle fields in " << a / last;
  const auto diff = checkpoint_differences(a / last, b / last);
  std::string listed;
  for (const auto& d : diff) listed += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << "the final checkpoints differ in:" << listed;
}

// Elastic-plastic: the strip yields before the checkpoint (step 1234 of 3135 at dx = 2 mm).
const Scene kPlastic{"verification/tension-plastic.deck", "dx=2mm Outputs/history/every=10", 1234};
// Refinement from step ~700, merges from ~1500: both go on across step 1700.
const Scene kAdaptive{"tensile-conservation/tensile-conservation.deck", "", 1700};
// The stream reaches the disc at ~4000 steps and leaves it after ~8000: step 5000 is mid-contact.
const Scene kContact{"contact/rigid-impact.deck", "", 5000};
// The clamped beam split whole twice (steps 1 and 2, clamp included): the clamp must hold the
// grandchildren after the restart too, whose parents it has not seen in this process.
const Scene kSplitClamp{"adaptivity/bent-beam-refined.deck",
                        "t_refine=0 zone=30mm Refinement/max_level=2 Refinement/refine_imposed=true", 5};

TEST(Continuation, ElasticPlasticOneThread) { expect_continuation_identical(kPlastic, 1); }
TEST(Continuation, ElasticPlasticTwoThreads) { expect_continuation_identical(kPlastic, 2); }
TEST(Continuation, RefiningAndCoarseningOneThread) { expect_continuation_identical(kAdaptive, 1); }
TEST(Continuation, RefiningAndCoarseningTwoThreads) { expect_continuation_identical(kAdaptive, 2); }
TEST(Continuation, RigidBodyContactOneThread) { expect_continuation_identical(kContact, 1); }
TEST(Continuation, RigidBodyContactTwoThreads) { expect_continuation_identical(kContact, 2); }
TEST(Continuation, SplitClampOneThread) { expect_continuation_identical(kSplitClamp, 1); }

// The neighbour list patched where refinement and coarsening replaced particles (the default) and
// rebuilt at every change give the same run bit for bit: a patch lists every pair a build does,
// perhaps a few more beyond the support, which every sum skips, and the rows keep index order.
void expect_patched_run_identical(int threads) {
  Scratch dir;
  const fs::path a = dir / "patched", b = dir / "rebuilt";
  const std::string deck = kDecks + kAdaptive.deck, args = kOutputs + " Problem/max_steps=2400";
  RunResult patched = adaptsph(deck, a, args, threads);
  ASSERT_EQ(patched.status, 0) << patched.log;
  RunResult rebuilt = adaptsph(deck, b, args + " SPH/neighbour_patch=false", threads);
  ASSERT_EQ(rebuilt.status, 0) << rebuilt.log;
  // The first run patched its list, the second never did.
  const std::size_t at = patched.log.rfind("neighbour list: ");
  ASSERT_NE(at, std::string::npos) << patched.log;
  EXPECT_NE(patched.log.find(" patches", at), std::string::npos) << patched.log.substr(at);
  auto line = [](const std::string& log) {
    const std::size_t from = log.rfind("neighbour list: ");
    return log.substr(from, log.find('\n', from) - from);
  };
  std::printf("[ measured ] %s (patched) against %s (rebuilt)\n", line(patched.log).c_str(), line(rebuilt.log).c_str());
  EXPECT_EQ(rebuilt.log.find(" patches", rebuilt.log.rfind("neighbour list: ")), std::string::npos);
  expect_same_outputs(a, b);
  const fs::path last = checkpoint_name(2400);
  ASSERT_TRUE(fs::exists(a / last) && fs::exists(b / last));
  const auto diff = checkpoint_differences(a / last, b / last);
  std::string listed;
  for (const auto& d : diff) listed += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << "the final checkpoints differ in:" << listed;
}
TEST(NeighbourPatch, SameRunAsRebuildingOneThread) { expect_patched_run_identical(1); }
TEST(NeighbourPatch, SameRunAsRebuildingTwoThreads) { expect_patched_run_identical(2); }

// --- 2. What a restart may change ----------------------------------------------------------------

// A contact remembers how deep a particle was when it first went past half the range behind the
// surface, and stops the run when it goes a tenth of the range deeper: a restart from any step
// before the stop stops at the same step, naming the same particle at the same depth. (Without
// that memory in the checkpoint, a restart judges the depth from its own first step and stops
// later.)
TEST(Continuation, GoingThroughAWallStopsAtTheSameStepAfterARestart) {
  Scratch dir;
  const std::string deck = kDecks + "extremes/rod-impact.deck";
  const std::string args =
      "v=1000m/s psi_scale=0.01 Outputs/ck/type=hdf5_checkpoint Outputs/ck/wall_interval=0 Outputs/ck/every=1 "
      "Outputs/ck/keep=1000";
  const RunResult whole = adaptsph(deck, dir / "whole", args);
  ASSERT_EQ(whole.status, 2) << whole.log;
  const std::regex stopped(R"(\[Contact/wall\] step ([0-9]+): particle id [0-9]+ is going through [^\n]*)");
  std::smatch stop;
  ASSERT_TRUE(std::regex_search(whole.log, stop, stopped)) << whole.log;
  const long long last = std::stoll(stop[1].str());
  ASSERT_GE(last, 4) << whole.log;
  // Newest first (a restart from step c writes the checkpoints from c on again), from the state
  // before the failing step, which the run wrote as a checkpoint of that step: the particles were
  // first seen deep in the step before it.
  for (long long c = last; c >= 1; --c) {
    const fs::path from = dir / "whole" / checkpoint_name(c);
    ASSERT_TRUE(fs::exists(from)) << from;
    const RunResult rest = adaptsph(deck, dir / "whole", args + " --restart " + shell_quote(from.string()));
    EXPECT_EQ(rest.status, 2) << "from step " << c << ":\n" << rest.log;
    EXPECT_NE(rest.log.find(stop[0].str()), std::string::npos) << "from step " << c << ", expected\n  " << stop[0].str()
                                                               << "\n" << rest.log;
  }
}

// Stopped by max_steps at step 1234 (its last history row, written at the end, is not on the
// every-10 schedule), restarted to a later end time with a picture output added: the history goes
// on from the checkpoint, every 10th step once, the end's extra row gone, the rows before kept as
// they were, and all of it as an uninterrupted run to that end time writes it.
TEST(SafeRestart, LaterEndTimeAndAnAddedOutput) {
  Scratch dir;
  const fs::path out = dir / "out", reference = dir / "reference";
  const std::string deck = kDecks + "verification/tension-plastic.deck";
  const std::string args = kOutputs + " dx=2mm Outputs/history/every=10";
  RunResult first = adaptsph(deck, out, args + " Problem/max_steps=1234");
  ASSERT_EQ(first.status, 0) << first.log;
  const auto before = lines(read_file(out / "history.csv"));
  ASSERT_GT(before.size(), 2u);
  ASSERT_EQ(before.back().find(",1234,"), before.back().find(',')) << before.back();
  RunResult rest = adaptsph(deck, out,
                            args + " 'Problem/end_time=0.35 ms' Outputs/pic/type=picture Outputs/pic/field=velocity"
                                   " Outputs/pic/interval=0.05ms --restart " + shell_quote(out.string()));
  ASSERT_EQ(rest.status, 0) << rest.log;
  RunResult whole = adaptsph(deck, reference, args + " 'Problem/end_time=0.35 ms'");
  ASSERT_EQ(whole.status, 0) << whole.log;

  const auto rows = lines(read_file(out / "history.csv"));
  ASSERT_GT(rows.size(), before.size());
  for (std::size_t k = 0; k + 1 < before.size(); ++k) EXPECT_EQ(rows[k], before[k]) << "row " << k << " changed";
  // time and step strictly increasing; every multiple of 10 once; the end time reached.
  ASSERT_EQ(rows[0].rfind("time,step,", 0), 0u) << rows[0];
  double last_time = -1;
  long long last_step = -1;
  std::vector<long long> tens;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    double t = 0;
    long long step = 0;
    ASSERT_EQ(std::sscanf(rows[k].c_str(), "%lf,%lld,", &t, &step), 2) << rows[k];
    EXPECT_GT(t, last_time) << "row " << k << ": " << rows[k];
    EXPECT_GT(step, last_step) << "row " << k << ": " << rows[k];
    EXPECT_NE(step, 1234) << "the first run's last row is still there";
    last_time = t;
    last_step = step;
    if (step % 10 == 0) tens.push_back(step);
  }
  for (std::size_t k = 0; k < tens.size(); ++k) EXPECT_EQ(tens[k], 10 * static_cast<long long>(k)) << "a gap";
  EXPECT_EQ(tens.back(), last_step / 10 * 10);
  EXPECT_NEAR(last_time, 0.35e-3, 1e-12);
  EXPECT_TRUE(read_file(out / "history.csv") == read_file(reference / "history.csv"))
      << "history.csv differs from the uninterrupted run's";

  // The added output drew the second half; the vtk series goes on in one .pvd, its file of the
  // first run's end replaced by the end's.
  int pictures = 0;
  for (const auto& e : fs::directory_iterator(out))
    pictures += std::regex_match(e.path().filename().string(), std::regex(R"(pic-[0-9]{4}\.png)"));
  EXPECT_GE(pictures, 5) << rest.log;  // 0.23 ms of 0.35 ms at 0.05 ms, and the end
  EXPECT_TRUE(fs::exists(out / "pic.png"));
  EXPECT_TRUE(read_file(out / "zz.pvd") == read_file(reference / "zz.pvd")) << read_file(out / "zz.pvd");
  EXPECT_TRUE(read_file(out / "zz_000001.vtp") == read_file(reference / "zz_000001.vtp"));
}

// The first run after a build indexes every module library (a fresh module index here), the
// restart finds the index made: both are the same build, and the restart goes on.
TEST(SafeRestart, FirstRunAfterABuild) {
  Scratch dir;
  const fs::path out = dir / "out", cache = dir / "cache";
  fs::create_directories(cache);
  const std::string deck = kDecks + "verification/tension-plastic.deck";
  const std::string env = "ADAPTSPH_CACHE_DIR=" + shell_quote(cache.string());
  const std::string args = kOutputs + " dx=2mm Outputs/history/every=10 Problem/max_steps=";
  RunResult first = adaptsph(deck, out, args + "100", 1, env);
  ASSERT_EQ(first.status, 0) << first.log;
  ASSERT_TRUE(fs::exists(cache / "module-index.txt"));
  RunResult rest = adaptsph(deck, out, args + "200 --restart " + shell_quote(out.string()), 1, env);
  EXPECT_EQ(rest.status, 0) << rest.log;
  EXPECT_NE(rest.log.find("Finished: 200 steps"), std::string::npos) << rest.log;
}

// A copy of a run's directory continued elsewhere (the output directory is a setting only --force
// changes): the checkpoints the restart lets go are its own, the original's stay.
TEST(SafeRestart, ForcedIntoAnotherDirectoryLeavesTheOriginalsCheckpoints) {
  Scratch dir;
  const fs::path original = dir / "original", copy = dir / "copy";
  const std::string deck = kDecks + "verification/tension-plastic.deck";
  const std::string args = kOutputs + " Outputs/ck/every=100 dx=2mm Problem/max_steps=";
  RunResult first = adaptsph(deck, original, args + "200");
  ASSERT_EQ(first.status, 0) << first.log;
  fs::copy(original, copy, fs::copy_options::recursive);
  const auto before = snapshot(original);
  RunResult refused = adaptsph(deck, copy, args + "400 --restart " + shell_quote(copy.string()));
  EXPECT_EQ(refused.status, 1) << refused.log;
  EXPECT_NE(refused.log.find("'Problem/output_directory' was " + original.string()), std::string::npos)
      << refused.log;
  RunResult rest = adaptsph(deck, copy, args + "400 --force --restart " + shell_quote(copy.string()));
  ASSERT_EQ(rest.status, 0) << rest.log;
  EXPECT_TRUE(snapshot(original) == before) << "the original directory changed";
  EXPECT_FALSE(fs::exists(copy / checkpoint_name(200)));  // keep = 2: 300 and 400 remain
  EXPECT_TRUE(fs::exists(copy / checkpoint_name(300)));
  EXPECT_TRUE(fs::exists(copy / checkpoint_name(400)));
}

// --- 3. Bad checkpoints --------------------------------------------------------------------------

// A short run to restart from (200 steps) in `out`; a restart that must be refused is given
// `checkpoint` and must leave every file in `out` as it was.
class BadCheckpoint : public ::testing::Test {
 protected:
  const std::string deck_ = kDecks + "verification/tension-plastic.deck";
  const std::string args_ = kOutputs + " dx=2mm Outputs/history/every=10";
  Scratch dir_;
  fs::path out_ = dir_ / "out", elsewhere_ = dir_ / "elsewhere", checkpoint_ = out_ / checkpoint_name(200);

  void SetUp() override {
    RunResult r = adaptsph(deck_, out_, args_ + " Problem/max_steps=200");
    ASSERT_EQ(r.status, 0) << r.log;
    ASSERT_TRUE(fs::exists(checkpoint_)) << r.log;
    fs::create_directories(elsewhere_);
  }

  // A copy of the run's checkpoint outside the output directory.
  fs::path copy(const std::string& name) {
    fs::copy_file(checkpoint_, elsewhere_ / name);
    return elsewhere_ / name;
  }

  // The restart exits 1 with a message holding each of `words`, and nothing in `out` changed.
  RunResult expect_refused(const fs::path& checkpoint, const std::vector<std::string>& words,
                           const std::string& extra = "") {
    const auto before = snapshot(out_);
    EXPECT_TRUE(before.count("history.csv") && before.count("zz.pvd"));
    RunResult r = adaptsph(deck_, out_, args_ + " " + extra + " --restart " + shell_quote(checkpoint.string()));
    EXPECT_EQ(r.status, 1) << r.log;
    for (const auto& w : words) EXPECT_NE(r.log.find(w), std::string::npos) << "no '" << w << "' in:\n" << r.log;
    EXPECT_EQ(r.log.find("Restarted"), std::string::npos) << r.log;
    const auto after = snapshot(out_);
    EXPECT_EQ(before.size(), after.size()) << "files were added or removed in " << out_;
    for (const auto& [name, bytes] : before) {
      auto it = after.find(name);
      EXPECT_TRUE(it != after.end() && it->second == bytes) << name << " changed";
    }
    return r;
  }
};

TEST_F(BadCheckpoint, MissingFile) {
  expect_refused(elsewhere_ / "ck-000000100.h5", {"error: --restart", "ck-000000100.h5", "no such file"});
}

TEST_F(BadCheckpoint, DirectoryWithoutCheckpoints) {
  expect_refused(elsewhere_, {"error: --restart", "no checkpoint (.h5) in that directory"});
}

TEST_F(BadCheckpoint, Truncated) {
  const fs::path half = copy("half.h5");
  fs::resize_file(half, fs::file_size(half) / 2);
  expect_refused(half, {"error: --restart", "half.h5", "truncated"});
}

TEST_F(BadCheckpoint, ForeignHdf5File) {
  const fs::path foreign = elsewhere_ / "foreign.h5";
  const hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hsize_t n = 3;
  const double t[3] = {293, 294, 295};
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(f, "temperature", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t);
  H5Dclose(set);
  H5Sclose(space);
  H5Fclose(f);
  expect_refused(foreign, {"error: --restart", "foreign.h5", "an HDF5 file, but not an adaptsph checkpoint"});
}

TEST_F(BadCheckpoint, TextFileNamedH5) {
  const fs::path text = elsewhere_ / "x.h5";
  std::ofstream(text) << "time,step\n0,0\n";
  expect_refused(text, {"error: --restart", "x.h5", "not an HDF5 file"});
}

// A material parameter changed: refused naming the setting with both values; --force continues.
TEST_F(BadCheckpoint, AnotherDeck) {
  expect_refused(checkpoint_, {"error: --restart", "'Materials/steel/youngs_modulus' was 200000000000",
                               "is 210000000000 now", "--force"},
                 "E=210GPa");
  RunResult forced = adaptsph(deck_, out_, args_ + " E=210GPa Problem/max_steps=250 --force --restart " +
                                         shell_quote(checkpoint_.string()));
  EXPECT_EQ(forced.status, 0) << forced.log;
  EXPECT_NE(forced.log.find("Restarted '"), std::string::npos) << forced.log;
  EXPECT_NE(forced.log.find("Finished: 250 steps"), std::string::npos) << forced.log;
}

// The build fingerprint replaced: refused naming it; --force continues.
TEST_F(BadCheckpoint, AnotherBuild) {
  const fs::path other = copy(checkpoint_name(200));
  replace_text(other, "build", "adaptsph 0.0-elsewhere");
  expect_refused(other, {"error: --restart", "another build", "adaptsph 0.0-elsewhere"});
  RunResult forced =
      adaptsph(deck_, out_, args_ + " Problem/max_steps=250 --force --restart " + shell_quote(other.string()));
  EXPECT_EQ(forced.status, 0) << forced.log;
  EXPECT_NE(forced.log.find("Finished: 250 steps"), std::string::npos) << forced.log;
}

// --- 4. SIGTERM ----------------------------------------------------------------------------------

// The adaptive scene started through the shell, stopped by SIGTERM once its progress shows a step
// past the first: exit 143, "Stopping at step S", the checkpoint of step S; restarted from the
// directory it ends as an uninterrupted run does, byte for byte. The run is the scene's whole end
// time, about 5 000 steps and 2-3 s: the progress shows a line at each 5 % of it, at most one a
// second, so a run of about a second shows none before its last.
TEST(Signal, SigtermStopsWithACheckpointThatContinues) {
  Scratch dir;
  const fs::path whole = dir / "whole", stopped = dir / "stopped", log = dir / "stopped.log";
  const std::string deck = kDecks + "tensile-conservation/tensile-conservation.deck";
  const long long steps = 6000;
  const std::string args = kOutputs + " Problem/max_steps=" + std::to_string(steps);
  RunResult reference = adaptsph(deck, whole, args);
  ASSERT_EQ(reference.status, 0) << reference.log;

  const std::string cmd = kTestEnv + "exec " + shell_quote(ADAPTSPH_EXE) + " run " + shell_quote(deck) +
                          " Problem/output_directory=" + shell_quote(stopped.string()) + " " + args + " > " +
                          shell_quote(log.string()) + " 2>&1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("OMP_NUM_THREADS", "1", 1);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // A progress line "step K, t = ..." with K > 0: the run is under way.
  const std::regex progress(R"((^|\n)step ([1-9][0-9]*), t = )");
  const auto t0 = std::chrono::steady_clock::now();
  bool running = false;
  while (!running && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    running = std::regex_search(read_file(log), progress);
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) FAIL() << "the run ended before it was stopped:\n" << read_file(log);
  }
  ASSERT_TRUE(running) << "no progress line in 120 s:\n" << read_file(log);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  const std::string text = read_file(log);
  ASSERT_TRUE(WIFEXITED(st)) << "ended by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << ":\n" << text;
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGTERM) << text;

  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(Stopping at step ([0-9]+), t = .* signal 15 received)")))
      << text;
  const long long step = std::stoll(m[1]);
  std::printf("[ measured ] stopped at step %lld of at most %lld\n", step, steps);
  EXPECT_GT(step, 0);
  EXPECT_LT(step, steps);
  EXPECT_TRUE(fs::exists(stopped / checkpoint_name(step))) << text;

  RunResult rest = adaptsph(deck, stopped, args + " --restart " + shell_quote(stopped.string()));
  ASSERT_EQ(rest.status, 0) << rest.log;
  EXPECT_NE(rest.log.find("at step " + std::to_string(step) + ","), std::string::npos) << rest.log;
  EXPECT_TRUE(read_file(whole / "history.csv") == read_file(stopped / "history.csv")) << "history.csv differs";
  expect_same_outputs(whole, stopped);
}

}  // namespace
