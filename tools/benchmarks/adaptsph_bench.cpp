// adaptsph-bench: end-to-end throughput of the framework on two fixed scenes (block-2d.deck and
// block-3d.deck beside this file, compiled in), or on any deck given with --deck. Each run goes
// through the framework API exactly as `adaptsph run` does (parse, Plan::build, run) for a fixed
// number of steps, and reports
//   - particle-steps per second over the time steps (set-up and the first force evaluation
//     excluded), and per core: divided by the OpenMP thread count;
//   - the scheduler's wall time per stage and module (of the median repeat);
//   - where the step time goes: the SPH pair loops (continuity, momentum), the other modules, and
//     the framework outside the modules (time step choice, finiteness check, field resets, dispatch);
//   - peak memory, getrusage(RUSAGE_SELF).ru_maxrss. With --scene all each scene runs in a child
//     process of its own, so each peak belongs to one scene.
//
//   adaptsph-bench [--scene 2d|3d|all] [--steps N] [--threads N] [--repeat N] [--deck FILE] [--baseline BENCH]
//                  [--output DIR] [Block/sub/key=value ...]
#include "bench_decks.hpp"

#include <adaptsph/deck.hpp>
#include <adaptsph/diagnostics.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>

#include <omp.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

const char* kUsage = R"(usage: adaptsph-bench [options] [Block/sub/key=value ...]

Runs fixed scenes through the framework (Plan::build + run) for a fixed number of steps and prints
particle-steps per second (and per core), the stage profile and the peak memory.

options:
  --scene 2d|3d|all   the built-in scenes (default all): 2d, an elastic-plastic block of 100 000
                      particles; 3d, the same block in 3D, 100 000 particles
  --deck FILE         benchmark this deck instead of a built-in scene
  --steps N           time steps per run (default: the deck's Problem/max_steps)
  --threads N         OpenMP threads (default: OMP_NUM_THREADS or all cores)
  --repeat N          runs per scene; the median is reported (default 3)
  --output DIR        keep each run's output (timing.csv) in DIR/<scene> (default: a temporary
                      directory, removed afterwards)
  --module-path DIR   extra module directory or library
  --baseline BENCH    another build's adaptsph-bench: run it and this one in turn, one run each
                      per repeat (interleaved, so both see the same machine load), and print
                      both medians and their ratio, this build over the baseline
  -h, --help          this text

Overrides change the scene as in 'adaptsph run', e.g. Geometry/block/spacing=0.2mm.
)";

struct Options {
  std::string scene = "all";
  std::string deck_file;
  long long steps = 0;  // 0: the deck's
  int threads = 0;      // 0: OpenMP's default
  int repeat = 3;
  std::string output;
  std::string summary_file;  // internal: a child appends its result line here
  std::string baseline;      // another build's adaptsph-bench to compare with
  std::vector<std::string> module_paths;
  std::vector<std::string> overrides;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "adaptsph-bench: " << what << "\n\n" << kUsage;
  std::exit(1);
}

long long parse_count(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  long long n = std::strtoll(v.c_str(), &end, 10);
  if (errno || end == v.c_str() || *end || n < 1) usage_error(opt + " needs a positive integer, not '" + v + "'");
  return n;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) return a.substr(eq + 1);
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    std::string name = a.rfind("--", 0) == 0 ? a.substr(0, a.find('=')) : a;
    if (name == "-h" || name == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (name == "--scene") {
      o.scene = value();
      if (o.scene != "2d" && o.scene != "3d" && o.scene != "all") usage_error("--scene is 2d, 3d or all");
    } else if (name == "--deck") {
      o.deck_file = value();
    } else if (name == "--steps") {
      o.steps = parse_count(name, value());
    } else if (name == "--threads") {
      o.threads = static_cast<int>(parse_count(name, value()));
    } else if (name == "--repeat") {
      o.repeat = static_cast<int>(parse_count(name, value()));
    } else if (name == "--output") {
      o.output = value();
    } else if (name == "--module-path" || name == "-M") {
      o.module_paths.push_back(value());
    } else if (name == "--summary-file") {
      o.summary_file = value();
    } else if (name == "--baseline") {
      o.baseline = value();
    } else if (a.rfind("-", 0) == 0) {
      usage_error("unknown option '" + a + "'");
    } else {
      o.overrides.push_back(a);
    }
  }
  return o;
}

double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// Added to the plan's scheduler at the output stage, which run() calls once after the first
/// force evaluation and then at the end of every step: the time between its first and last call
/// is that of the steps alone.
class StepClock : public Module {
 public:
  using clock = std::chrono::steady_clock;
  void run(Stage, Simulation& sim) override {
    auto now = clock::now();
    if (calls_++ == 0) {
      // The module times so far (set-up's force evaluation), to subtract from the final ones.
      std::ostream null(nullptr);
      if (scheduler_) scheduler_->report_timing(null, setup_csv_);
      first_step_ = sim.step;
      builds_first_ = sim.neighbours.builds();
      patches_first_ = sim.neighbours.patches();
      build_seconds_first_ = build_seconds_at_forces_ = sim.neighbours.build_seconds();
      cpu_first_ = cpu_seconds();
      first_ = clock::now();
      snapshot_seconds_ = std::chrono::duration<double>(first_ - now).count();
      now = first_;
    } else {
      particle_steps_ += static_cast<double>(sim.particles.size());
      // Builds since this step's force evaluation began: asked for by refinement or coarsening.
      build_seconds_after_forces_ += sim.neighbours.build_seconds() - build_seconds_at_forces_;
    }
    last_ = now;
    cpu_last_ = cpu_seconds();
    steps_ = sim.step - first_step_;
    particles_ = sim.particles.size();
    neighbours_ = sim.neighbours.pair_count();
    list_builds_ = sim.neighbours.builds();
    list_patches_ = sim.neighbours.patches();
    build_seconds_ = sim.neighbours.build_seconds();
  }
  /// Called at the density stage, after the neighbour search stage of the step.
  void forces_begin(const Simulation& sim) {
    if (calls_ > 0) build_seconds_at_forces_ = sim.neighbours.build_seconds();
  }
  /// The list builds of the steps: how many, their seconds, and the seconds of those done after
  /// the force evaluation (inside refinement and coarsening, which changed the particle set).
  std::uint64_t step_builds() const { return list_builds_ - builds_first_; }
  std::uint64_t step_patches() const { return list_patches_ - patches_first_; }
  double step_build_seconds() const { return build_seconds_ - build_seconds_first_; }
  double build_seconds_after_forces() const { return build_seconds_after_forces_; }
  StepClock(const Scheduler* scheduler, fs::path setup_csv) : scheduler_(scheduler), setup_csv_(std::move(setup_csv)) {}
  /// User + system time of all threads.
  static double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  double cpu() const { return cpu_last_ - cpu_first_; }
  double seconds() const { return std::chrono::duration<double>(last_ - first_).count(); }
  clock::time_point first() const { return first_; }

  long long calls_ = 0, steps_ = 0, first_step_ = 0;
  double particle_steps_ = 0.0;
  double snapshot_seconds_ = 0.0;  ///< the first call's CSV, outside the steps' wall time
  std::size_t particles_ = 0, neighbours_ = 0;
  std::uint64_t list_builds_ = 0, builds_first_ = 0, list_patches_ = 0, patches_first_ = 0;
  double build_seconds_ = 0.0, build_seconds_first_ = 0.0, build_seconds_at_forces_ = 0.0,
         build_seconds_after_forces_ = 0.0;

 private:
  const Scheduler* scheduler_;
  fs::path setup_csv_;
  clock::time_point first_, last_;
  double cpu_first_ = 0.0, cpu_last_ = 0.0;
};

/// Tells the step clock where the force evaluation of a step begins (the density stage).
class ForcesProbe : public Module {
 public:
  explicit ForcesProbe(StepClock& clock) : clock_(clock) {}
  void run(Stage, Simulation& sim) override { clock_.forces_begin(sim); }

 private:
  StepClock& clock_;
};

struct RunResult {
  double rate = 0.0;         // particle-steps per second over the steps
  double step_seconds = 0.0; // wall time of the steps
  double cpu_seconds = 0.0;  // CPU time of the steps, all threads
  double clock_snapshot = 0.0;  // part of the step clock's own time that lies before the steps
  double setup_seconds = 0.0;
  long long steps = 0;
  std::size_t particles = 0;
  double neighbours = 0.0;   // candidates per particle at the end
  std::uint64_t list_builds = 0;
  std::uint64_t step_builds = 0;      // builds in the steps
  std::uint64_t step_patches = 0;     // patches in the steps (NeighbourList::patches)
  double build_seconds = 0.0;         // their wall time
  double build_seconds_adaptivity = 0.0;  // of which after the force evaluation (refinement, coarsening)
  int dimension = 0;
  // From timing.csv, less the set-up's share: seconds per module label over the steps alone.
  std::vector<std::pair<std::string, double>> module_seconds;
  std::string log;  // what run() printed, the timing report included
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.push_back(std::exchange(cur, {}));
    else cur += ch;
  }
  out.push_back(cur);
  return out;
}

RunResult run_once(const Deck& base, const Options& o, const fs::path& out_dir) {
  Deck deck = base;
  std::vector<std::string> overrides = o.overrides;
  if (o.steps > 0) overrides.push_back("Problem/max_steps=" + std::to_string(o.steps));
  apply_overrides(deck, overrides);
  // Outputs are skipped: the benchmark measures the computation, not the file system.
  std::erase_if(deck.root.children, [](const DeckBlock& b) { return b.name == "Outputs"; });

  // The registry outlives everything its libraries made.
  Registry registry;
  ModuleLoader loader(registry);
  for (auto it = o.module_paths.rbegin(); it != o.module_paths.rend(); ++it) loader.add_path(*it);
  auto plan = Plan::build(deck, registry, loader);
  plan->settings.output_directory = out_dir;
  StepClock clock(&plan->scheduler, out_dir / "timing-setup.csv");
  ModuleDeclaration d;
  d.runs_at(Stage::output);
  plan->scheduler.add(clock, d, "adaptsph-bench/step clock");
  ForcesProbe probe(clock);
  ModuleDeclaration dp;
  dp.runs_at(Stage::density);
  plan->scheduler.add(probe, dp, "adaptsph-bench/forces probe");

  std::ostringstream log;
  auto start = StepClock::clock::now();
  RunSummary summary = run(*plan, log);

  RunResult r;
  r.log = log.str();
  r.dimension = plan->settings.dimension;
  r.steps = clock.steps_;
  r.particles = summary.particles;
  r.step_seconds = clock.seconds();
  r.cpu_seconds = clock.cpu();
  r.clock_snapshot = clock.snapshot_seconds_;
  r.setup_seconds = std::chrono::duration<double>(clock.first() - start).count();
  r.rate = r.step_seconds > 0 ? clock.particle_steps_ / r.step_seconds : 0.0;
  r.neighbours = clock.particles_ ? static_cast<double>(clock.neighbours_) / static_cast<double>(clock.particles_) : 0.0;
  r.list_builds = clock.list_builds_;
  r.step_builds = clock.step_builds();
  r.step_patches = clock.step_patches();
  r.build_seconds = clock.step_build_seconds();
  r.build_seconds_adaptivity = clock.build_seconds_after_forces();
  auto read_csv = [](const fs::path& file) {
    std::vector<std::pair<std::string, double>> rows;
    std::ifstream csv(file);
    std::string line;
    std::getline(csv, line);  // header
    while (std::getline(csv, line)) {
      auto f = split_csv(line);
      if (f.size() == 4) rows.push_back({f[0] + " " + f[1], std::atof(f[3].c_str())});
    }
    return rows;
  };
  r.module_seconds = read_csv(out_dir / "timing.csv");
  auto before = read_csv(out_dir / "timing-setup.csv");
  if (before.size() == r.module_seconds.size())
    for (std::size_t k = 0; k < before.size(); ++k) r.module_seconds[k].second -= before[k].second;
  return r;
}

std::string sci(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

struct Scene {
  std::string name;
  Deck deck;
};

Scene load_scene(const Options& o, const std::string& scene) {
  if (!o.deck_file.empty()) {
    Deck deck = parse_deck_file(o.deck_file);
    if (deck.root.child("Outputs")) std::cout << o.deck_file << ": [Outputs] skipped\n";
    return {fs::path(o.deck_file).stem().string(), std::move(deck)};
  }
  const char* text = scene == "2d" ? bench::kBlock2D : bench::kBlock3D;
  std::string file = scene == "2d" ? "block-2d.deck" : "block-3d.deck";
  return {scene, parse_deck_text(text, file)};
}

int bench_scene(const Options& o, const std::string& scene_name) {
  Scene scene = load_scene(o, scene_name);
  const int threads = omp_get_max_threads();
  fs::path out_root;
  bool temporary = o.output.empty();
  if (temporary) {
    out_root = fs::temp_directory_path() / ("adaptsph-bench-" + std::to_string(getpid()));
  } else {
    out_root = o.output;
  }
  fs::path out_dir = out_root / scene.name;

  // The machine may be shared: note its load.
  std::ifstream loadavg("/proc/loadavg");
  std::string load1;
  if (loadavg >> load1) std::cout << "load average " << load1 << " on " << std::thread::hardware_concurrency() << " cores\n";
  std::vector<RunResult> runs;
  for (int k = 0; k < o.repeat; ++k) {
    runs.push_back(run_once(scene.deck, o, out_dir));
    const RunResult& r = runs.back();
    if (k == 0)
      std::cout << "scene " << scene.name << ": " << r.particles << " particles, " << r.dimension << "D, " << r.steps
                << " steps, " << threads << " thread" << (threads == 1 ? "" : "s") << ", " << std::fixed
                << std::setprecision(1) << r.neighbours << " neighbour candidates per particle" << std::defaultfloat
                << '\n';
    std::cout << "  run " << k + 1 << ": " << std::fixed << std::setprecision(3) << r.step_seconds << " s for "
              << r.steps << " steps (" << std::setprecision(2) << 1e3 * r.step_seconds / std::max(1LL, r.steps)
              << " ms/step, CPU " << std::setprecision(0) << 100 * r.cpu_seconds / r.step_seconds / threads
              << " % of " << threads << " core" << (threads == 1 ? "" : "s") << std::setprecision(2) << "; set-up "
              << r.setup_seconds << " s, " << r.list_builds << " neighbour list builds)"
              << std::defaultfloat << ": " << sci(r.rate) << " particle-steps/s, " << sci(r.rate / threads)
              << " per core, " << sci(r.rate * r.step_seconds / r.cpu_seconds) << " per CPU-second\n"
              << std::flush;
  }
  std::vector<std::size_t> order(runs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return runs[a].rate < runs[b].rate; });
  const RunResult& med = runs[order[order.size() / 2]];
  double median = runs.size() % 2 ? med.rate : 0.5 * (runs[order[order.size() / 2 - 1]].rate + med.rate);
  const double peak = peak_memory_mib();
  std::vector<double> per_cpu;
  for (const auto& r : runs) per_cpu.push_back(r.cpu_seconds > 0 ? r.rate * r.step_seconds / r.cpu_seconds : 0.0);
  std::sort(per_cpu.begin(), per_cpu.end());
  const double median_cpu = per_cpu.size() % 2 ? per_cpu[per_cpu.size() / 2]
                                               : 0.5 * (per_cpu[per_cpu.size() / 2 - 1] + per_cpu[per_cpu.size() / 2]);

  // The stage profile of the median run, as run() printed it.
  auto at = med.log.find("\nWall time per stage");
  auto end = med.log.find("Timing written to");
  std::cout << "\nstage profile of the median run (seconds over set-up and " << med.steps << " steps):"
            << med.log.substr(at == std::string::npos ? 0 : at + 1 + std::strlen("Wall time per stage and module:"),
                              end == std::string::npos ? std::string::npos : end - at - 1 - std::strlen("Wall time per stage and module:"));

  // Where a step goes: the modules' times over the steps alone (the set-up's share subtracted).
  double pair = 0.0, modules = 0.0, own = -med.clock_snapshot;  // own: the step clock's, in the steps
  for (const auto& [label, s] : med.module_seconds) {
    if (label.find(" adaptsph-bench/") != std::string::npos) {
      own += s;
      continue;
    }
    modules += s;
    if (label.find(" framework/continuity") != std::string::npos || label.find(" framework/momentum") != std::string::npos)
      pair += s;
  }
  const double steps = static_cast<double>(std::max(1LL, med.steps));
  const double wall = (med.step_seconds - std::max(0.0, own)) / steps, pair_step = pair / steps,
               mod_step = modules / steps;
  std::cout << std::fixed << std::setprecision(3) << "\nper step (median run; the bench's step clock, "
            << 1e6 * std::max(0.0, own) / steps << " us/step, left out): wall " << 1e3 * wall << " ms = pair loops "
            << 1e3 * pair_step << " ms (" << std::setprecision(1) << 100 * pair_step / wall << " %) + other modules "
            << std::setprecision(3) << 1e3 * (mod_step - pair_step) << " ms (" << std::setprecision(1)
            << 100 * (mod_step - pair_step) / wall << " %) + outside modules " << std::setprecision(3)
            << 1e3 * (wall - mod_step) << " ms (" << std::setprecision(1) << 100 * (wall - mod_step) / wall
            << " %); wall / pair loops = " << std::setprecision(3) << wall / pair_step << std::defaultfloat << '\n';
  // Adaptivity (the refinement and coarsening stages) and the list builds wherever they ran: those
  // after the force evaluation are inside the adaptivity stages.
  double adaptivity = 0.0;
  for (const auto& [label, sec] : med.module_seconds)
    if (label.rfind("refinement ", 0) == 0 || label.rfind("coarsening ", 0) == 0) adaptivity += sec;
  const double builds_step = med.build_seconds / steps, inside = med.build_seconds_adaptivity / steps;
  std::cout << std::fixed << std::setprecision(3) << "neighbour list builds: " << med.step_builds << " and "
            << med.step_patches << " patches in " << med.steps << " steps, " << 1e3 * builds_step << " ms/step ("
            << std::setprecision(1)
            << 100 * builds_step / wall << " %)";
  if (adaptivity > 0.0)
    std::cout << std::setprecision(3) << ", of which " << 1e3 * inside
              << " ms/step inside refinement and coarsening; adaptivity (the refinement and coarsening stages) "
              << 1e3 * adaptivity / steps << " ms/step (" << std::setprecision(1) << 100 * adaptivity / steps / wall
              << " %), " << std::setprecision(3) << 1e3 * (adaptivity / steps - inside) << " ms/step without those builds";
  std::cout << std::defaultfloat << '\n';
  std::cout << "\nscene " << scene.name << ", " << threads << " thread" << (threads == 1 ? "" : "s") << ", median of "
            << runs.size() << ": " << sci(median) << " particle-steps/s, " << sci(median / threads)
            << " particle-steps/s/core (" << sci(median_cpu) << " per CPU-second); peak memory " << std::fixed << std::setprecision(1) << peak << " MiB"
            << std::defaultfloat << "\n\n";

  if (!o.summary_file.empty()) {
    std::ofstream s(o.summary_file, std::ios::app);
    s << scene.name << ' ' << med.particles << ' ' << threads << ' ' << median << ' ' << median / threads << ' '
      << peak << ' ' << wall << ' ' << pair_step << ' ' << median_cpu << '\n';
  }
  std::error_code ec;
  if (temporary) fs::remove_all(out_root, ec);
  return 0;
}

// Runs `exe` once with `args`, its result line appended to `summary` (--summary-file); its exit
// status, 3 if it could not start or did not exit.
int run_child(const std::string& exe, std::vector<std::string> args, const fs::path& summary) {
  args.insert(args.begin(), exe);
  args.push_back("--summary-file");
  args.push_back(summary.string());
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::cout << std::flush;
  pid_t pid = 0;
  if (int e = posix_spawn(&pid, exe.c_str(), nullptr, nullptr, cargs.data(), environ)) {
    std::cerr << "adaptsph-bench: cannot start " << exe << ": " << std::strerror(e) << '\n';
    return 3;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

// One result line of --summary-file.
struct SummaryRow {
  std::string scene;
  std::size_t particles = 0;
  int threads = 0;
  double rate = 0, per_core = 0, peak = 0, wall = 0, pair = 0, per_cpu = 0;
};

std::vector<SummaryRow> read_summary(const fs::path& path) {
  std::vector<SummaryRow> rows;
  std::ifstream in(path);
  SummaryRow r;
  while (in >> r.scene >> r.particles >> r.threads >> r.rate >> r.per_core >> r.peak >> r.wall >> r.pair >> r.per_cpu)
    rows.push_back(r);
  return rows;
}


double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// --scene all: one child process per scene, so each scene's peak memory is its own.
int bench_all(int argc, char** argv) {
  fs::path summary = fs::temp_directory_path() / ("adaptsph-bench-summary-" + std::to_string(getpid()));
  fs::remove(summary);
  int status_all = 0;
  for (const char* scene : {"2d", "3d"}) {
    std::vector<std::string> args(argv + 1, argv + argc);
    args.push_back("--scene");
    args.push_back(scene);
    if (int status = run_child("/proc/self/exe", args, summary)) status_all = status;
  }
  std::cout << "summary (medians)\n  " << std::left << std::setw(7) << "scene" << std::right << std::setw(10)
            << "particles" << std::setw(9) << "threads" << std::setw(18) << "particle-steps/s" << std::setw(11)
            << "per core" << std::setw(13) << "per CPU-s" << std::setw(11) << "ms/step" << std::setw(18) << "wall/pair loops" << std::setw(14)
            << "peak (MiB)" << '\n';
  for (const SummaryRow& r : read_summary(summary))
    std::cout << "  " << std::left << std::setw(7) << r.scene << std::right << std::setw(10) << r.particles << std::setw(9)
              << r.threads << std::setw(18) << sci(r.rate) << std::setw(11) << sci(r.per_core) << std::setw(13)
              << sci(r.per_cpu) << std::setw(11) << std::fixed << std::setprecision(2) << 1e3 * r.wall << std::setw(18)
              << std::setprecision(3) << r.wall / r.pair << std::setw(14) << std::setprecision(1) << r.peak
              << std::defaultfloat << '\n';
  fs::remove(summary);
  return status_all;
}

// --baseline: this build and another, one run of each per repeat, in turn, per scene; the ratio of
// their medians is what a change did, measured on the same machine at the same time.
int bench_against_baseline(int argc, char** argv, const Options& o) {
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  if (!fs::exists(o.baseline)) usage_error("--baseline: no file '" + o.baseline + "'");
  // The children get the arguments without --baseline and --repeat (each runs once) and --scene.
  std::vector<std::string> common;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string name = a.substr(0, a.find('='));
    const bool has_value = a.find('=') == std::string::npos;
    if (name == "--baseline" || name == "--repeat" || name == "--scene") {
      if (has_value) ++i;
      continue;
    }
    common.push_back(a);
  }
  common.push_back("--repeat");
  common.push_back("1");
  const std::vector<std::string> scenes =
      !o.deck_file.empty() ? std::vector<std::string>{"deck"}
                           : o.scene == "all" ? std::vector<std::string>{"2d", "3d"} : std::vector<std::string>{o.scene};
  const fs::path tmp = fs::temp_directory_path() / ("adaptsph-bench-baseline-" + std::to_string(getpid()));
  fs::create_directories(tmp);
  std::ostringstream table;
  table << "this build (" << self << ") against the baseline (" << o.baseline << "), medians of " << o.repeat
        << " interleaved runs:\n  " << std::left << std::setw(7) << "scene" << std::right << std::setw(20)
        << "this, particle-st/s" << std::setw(20) << "baseline" << std::setw(10) << "ratio" << std::setw(16)
        << "ms/step this" << std::setw(14) << "baseline" << '\n';
  int status = 0;
  for (const auto& scene : scenes) {
    std::vector<double> rate[2], wall[2];
    for (int r = 0; r < o.repeat; ++r)
      for (int k = 0; k < 2; ++k) {
        // The order alternates, so neither build always runs first after the other's warm-up.
        const int which = (r + k) % 2;
        const fs::path summary = tmp / (which == 0 ? "this" : "baseline");
        std::vector<std::string> args = common;
        if (scene != "deck") {
          args.push_back("--scene");
          args.push_back(scene);
        }
        if (run_child(which == 0 ? self : o.baseline, args, summary)) status = 2;
      }
    for (int which = 0; which < 2; ++which) {
      const fs::path summary = tmp / (which == 0 ? "this" : "baseline");
      for (const SummaryRow& row : read_summary(summary)) {
        rate[which].push_back(row.rate);
        wall[which].push_back(row.wall);
      }
      fs::remove(summary, ec);
    }
    const double a = median_of(rate[0]), b = median_of(rate[1]);
    table << "  " << std::left << std::setw(7) << scene << std::right << std::setw(20) << sci(a) << std::setw(20)
          << sci(b) << std::setw(10) << std::fixed << std::setprecision(3) << (b > 0 ? a / b : 0.0) << std::setw(16)
          << std::setprecision(2) << 1e3 * median_of(wall[0]) << std::setw(14) << 1e3 * median_of(wall[1])
          << std::defaultfloat << '\n';
  }
  fs::remove_all(tmp, ec);
  std::cout << '\n' << table.str();
  if (status) std::cerr << "adaptsph-bench: a run failed; its medians leave it out\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse(argc, argv);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  try {
    if (!o.baseline.empty()) return bench_against_baseline(argc, argv, o);
    if (o.scene == "all" && o.deck_file.empty()) return bench_all(argc, argv);
    return bench_scene(o, o.scene);
  } catch (const InputError& e) {
    std::cerr << e.diagnostics().format("nothing was run");
    return 1;
  } catch (const RunError& e) {
    std::cerr << "adaptsph-bench: the run stopped: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "adaptsph-bench: " << e.what() << '\n';
    return 3;
  }
}
