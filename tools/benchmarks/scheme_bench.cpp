// The SPH force loop and the cost of the module boundary.
//
// Force loop: continuity (stage density) and momentum (stage acceleration) of the framework's SPH
// scheme, one evaluation each, on a lattice of about 1e5 particles (2D: 316^2, 3D: 46^3; spacing
// 1 mm, h = 1.2 spacing, Wendland C2, ~20 / ~75 neighbour candidates). The plan is built from deck
// text (kernel, box, von Mises aluminium, artificial viscosity, a spin-plus-stretch velocity
// field) and its stages are driven as run() does; dt = 0 while timing so the state stays put.
// items_per_second is particles per second (one particle through the loop).
//
// Material models and contact on the 3D lattice: BM_Strength times the strength stage alone for
// von Mises and Johnson-Cook (every particle yielding), BM_Contact the contact stage alone against
// a plane mesh of 10^4 triangles; compare with BM_Forces/3D.
//
// Module boundary (ARCHITECTURE decision 4: modules are called once per stage over the whole
// particle set): BM_Dispatch_Scheduler runs the 13 stages of one step through Scheduler::run_stage
// over N trivial modules (a virtual run() that bumps a counter, plus the scheduler's timing), and
// BM_Dispatch_Direct does the same work by direct calls; the difference per module call is the
// boundary's cost. BM_Step_* do one whole step of the real modules, through the scheduler and
// through a hard-wired sequence of run() calls, on the spinning-body deck's plate (800 particles)
// and on the 2D lattice.
//   bench_scheme --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <adaptsph/coarsening.hpp>
#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/refinement.hpp>
#include <adaptsph/setup.hpp>

#include <Eigen/Eigenvalues>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace adaptsph;

namespace {

/// A plan with its simulation set up as run() sets it up, forces evaluated once.
struct Scene {
  Registry registry;  // outlives the modules its libraries made
  ModuleLoader loader{registry};
  std::unique_ptr<Plan> plan;
  std::unique_ptr<Simulation> sim;

  Module& continuity() { return *plan->framework_modules.at(1); }
  Module& momentum() { return *plan->framework_modules.at(2); }

  void forces_through_scheduler() {
    for (const StageInfo& s : kStages)
      if (s.part == StepPart::forces) plan->scheduler.run_stage(s.stage, *sim);
  }
};

const std::string kVonMises = "   type = von_mises\n   yield_stress = 300 MPa\n";

/// The benchmark lattice; `strength` is the body of the material's [Strength] block, `extra`
/// further top-level blocks (bodies, contact).
std::string lattice_deck(int d, long long side, double spacing_mm, double artificial_stress,
                         const std::string& strength = kVonMises, const std::string& extra = "") {
  const double size = static_cast<double>(side) * spacing_mm;
  std::string sz = std::to_string(size) + " mm";
  std::string text = "W = " + sz + "\nomega = 2000 rad/s\nrate = 1e4 1/s\n";
  text += "[Problem]\n dimension = " + std::to_string(d) + "\n end_time = 1 s\n[]\n";
  text += "[Kernel]\n type = wendland_c2\n[]\n";
  text += "[SPH]\n viscosity_alpha = 1\n viscosity_beta = 2\n artificial_stress = " + std::to_string(artificial_stress) +
          "\n[]\n";
  text += "[Geometry]\n [block]\n  type = box\n  origin = '" + std::string(d == 2 ? "0 0" : "0 0 0") + "'\n  size = '" +
          (d == 2 ? sz + " " + sz : sz + " " + sz + " " + sz) + "'\n  spacing = " + std::to_string(spacing_mm) +
          " mm\n  density = 2700 kg/m^3\n []\n[]\n";
  text +=
      "[Materials]\n [aluminium]\n  density = 2700 kg/m^3\n  youngs_modulus = 70 GPa\n  poisson_ratio = 0.33\n"
      "  [EOS]\n   type = mie_gruneisen\n  []\n  [Strength]\n" + strength + "  []\n []\n[]\n";
  text += "[Conditions]\n [motion]\n  type = initial_velocity\n  velocity = '-omega * (y - W/2) - rate * (x - W/2), "
          "omega * (x - W/2) + rate * (y - W/2)" +
          std::string(d == 3 ? ", 0" : "") + "'\n []\n[]\n";
  text += "[Integrator]\n type = leapfrog\n[]\n" + extra;
  return text;
}

std::unique_ptr<Scene> make_scene(const Deck& deck) {
  auto s = std::make_unique<Scene>();
  s->plan = Plan::build(deck, s->registry, s->loader);
  Plan& plan = *s->plan;
  s->sim = std::make_unique<Simulation>(plan.settings, plan.variables);
  Simulation& sim = *s->sim;
  for (const auto& spec : plan.scheduler.fields()) sim.particles.add_field(spec);
  sim.set_kernel(std::make_shared<Kernel>(*plan.kernel, sim.dimension()));
  sim.neighbours = NeighbourList({plan.kernel->support(), plan.neighbour_skin});
  for (auto& m : plan.modules) m.module->setup(sim);
  for (auto& m : plan.framework_modules) m->setup(sim);
  // One evaluation with a small step, so stresses and rates are not all zero; then dt = 0 keeps
  // the state fixed while timing.
  sim.dt = 1e-9;
  s->forces_through_scheduler();
  sim.dt = 0.0;
  return s;
}

/// Cached: building 1e5 particles takes longer than a benchmark.
Scene& lattice(int d, double artificial_stress = 0.0) {
  static std::map<std::pair<int, double>, std::unique_ptr<Scene>> cache;
  auto& s = cache[{d, artificial_stress}];
  if (!s) {
    const long long side = d == 2 ? 316 : 46;
    s = make_scene(parse_deck_text(lattice_deck(d, side, 1.0, artificial_stress), "force-loop.deck"));
  }
  return *s;
}

/// Variants of the 3D lattice for the material models and contact, cached by name.
Scene& lattice_variant(const std::string& name, const std::string& strength, const std::string& extra = "") {
  static std::map<std::string, std::unique_ptr<Scene>> cache;
  auto& s = cache[name];
  if (!s) s = make_scene(parse_deck_text(lattice_deck(3, 46, 1.0, 0.0, strength, extra), name + ".deck"));
  return *s;
}

/// The spinning-body verification deck (800 particles), without its history output.
Scene& spinning_body() {
  static std::unique_ptr<Scene> s;
  if (!s) {
    Deck deck = parse_deck_file(ADAPTSPH_SOURCE_DIR "/decks/verification/spinning-body.deck");
    std::erase_if(deck.root.children, [](const DeckBlock& b) { return b.name == "Outputs"; });
    s = make_scene(deck);
  }
  return *s;
}

void report(benchmark::State& state, const Scene& s) {
  const auto n = static_cast<std::int64_t>(s.sim->particles.size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["particles"] = static_cast<double>(n);
  state.counters["neighbours"] = static_cast<double>(s.sim->neighbours.pair_count()) / static_cast<double>(n);
}

// ---- adaptivity, against BM_Forces on the same lattice ----

/// Splits every tenth particle of the lattice with the cubical pattern (equal masses) in one
/// call, as the refinement stage does. The lattice is copied back outside the timing, either into
/// the same particle set and list each time (`room`: their arrays have held the children before,
/// as a run's have after its first refinement, and the allocator keeps its memory) or into a new
/// one (the arrays must grow: fresh memory, whose page faults cost much on virtual machines).
/// `rebuild` adds what the stage does next, storing the particles in cell order, and the
/// neighbour-list rebuild the changed particle set forces at the next step.
/// The cubical pattern with equal masses, alpha = 0.85.
SplitPattern cubical(int d) {
  SplitPattern pattern;
  const int children = d == 2 ? 4 : 8;
  for (int k = 0; k < children; ++k) {
    Offset o{0.0, 0.0, 0.0};
    for (int c = 0; c < d; ++c) o[c] = (k >> c & 1) ? 0.25 : -0.25;
    pattern.offsets.push_back(o);
    pattern.lambda.push_back(1.0 / children);
  }
  pattern.alpha = 0.85;
  return pattern;
}

std::vector<std::size_t> every_tenth(std::size_t n) {
  std::vector<std::size_t> parents;
  for (std::size_t i = 0; i < n; i += 10) parents.push_back(i);
  return parents;
}

void BM_Refine10Percent(benchmark::State& state, int d, bool room, bool rebuild) {
  Scene& s = lattice(d);
  const SplitPattern pattern = cubical(d);
  const std::vector<std::size_t> parents = every_tenth(s.sim->particles.size());
  Particles kept;  // `room`: copied into, so its arrays keep their size from one split to the next
  NeighbourList kept_list;
  for (auto _ : state) {
    state.PauseTiming();
    Particles fresh;
    NeighbourList fresh_list;
    Particles& p = room ? kept : fresh;
    NeighbourList& nl = room ? kept_list : fresh_list;
    p = s.sim->particles;
    if (room) p.reserve(p.size() + parents.size() * pattern.offsets.size());
    nl = s.sim->neighbours;
    state.ResumeTiming();
    split_particles(p, parents, pattern, *s.sim->kernel(), nl, {});
    if (rebuild) {
      store_in_cell_order(p, nl);  // as the refinement and coarsening stages do
      nl.update(p);
    }
    benchmark::DoNotOptimize(p.size());
  }
  report(state, s);
  state.counters["parents"] = static_cast<double>(parents.size());
}

/// One force evaluation of the lattice after BM_Refine10Percent's split, stored in cell order with
/// its list rebuilt, as the next step has it: the rebuild's cost against the step it serves.
void BM_ForcesAfterRefine10Percent(benchmark::State& state, int d) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& s = cache[d];
  if (!s) {
    s = make_scene(parse_deck_text(lattice_deck(d, d == 2 ? 316 : 46, 1.0, 0.0), "force-loop-refined.deck"));
    Particles& p = s->sim->particles;
    split_particles(p, every_tenth(p.size()), cubical(d), *s->sim->kernel(), s->sim->neighbours, {});
    store_in_cell_order(p, s->sim->neighbours);
    s->sim->neighbours.update(p);
  }
  for (auto _ : state) s->forces_through_scheduler();
  report(state, *s);
}

/// Merges 10 % of the lattice in sets of N (2D: 2x2 blocks, 3D: 2x2x2) in one call, as the
/// coarsening stage does after its strategy has chosen them (eq. 32 by Newton, eq. 33 checked).
/// `rebuild` adds the neighbour-list rebuild the next step needs. `checked` keeps the default
/// angular-momentum tolerance: the lattice spins at 2000 rad/s, so it refuses merges (counted by
/// reason); otherwise every merge is accepted and the full work is timed.
void BM_Coarsen10Percent(benchmark::State& state, int d, bool rebuild, bool checked = false) {
  Scene& s = lattice(d);
  const long long side = d == 2 ? 316 : 46;
  const Particles& p0 = s.sim->particles;
  // Lattice index of (a, b, c) in the box generator's order: x slowest, as built.
  std::vector<std::vector<std::size_t>> sets;
  const std::size_t target = p0.size() / 10;
  std::map<std::vector<long long>, std::size_t> at;
  const double* x = p0.field("position").data.data();
  for (std::size_t i = 0; i < p0.size(); ++i) {
    std::vector<long long> key;
    for (int c = 0; c < d; ++c) key.push_back(std::llround(x[i * d + c] / 1e-3 - 0.5));
    at[key] = i;
  }
  for (long long a = 0; a + 1 < side && sets.size() * (d == 2 ? 4 : 8) < target; a += 2)
    for (long long b = 0; b + 1 < side && sets.size() * (d == 2 ? 4 : 8) < target; b += 2)
      for (long long c = 0; c + (d == 3 ? 1 : 0) < (d == 3 ? side : 1) && sets.size() * (d == 2 ? 4 : 8) < target; c += 2) {
        std::vector<std::size_t> set;
        for (int k = 0; k < (d == 2 ? 4 : 8); ++k) {
          std::vector<long long> key = {a + (k & 1), b + (k >> 1 & 1)};
          if (d == 3) key.push_back(c + (k >> 2 & 1));
          set.push_back(at.at(key));
        }
        sets.push_back(set);
      }
  MergeOptions options;
  if (!checked) options.angular_momentum_tolerance = 1e300;
  MergeReport last;
  Particles p;  // copied into, so its arrays keep their size from one merge to the next, as a run's do
  NeighbourList nl;
  for (auto _ : state) {
    state.PauseTiming();
    p = s.sim->particles;
    p.reserve(p.size() + sets.size());
    nl = s.sim->neighbours;
    state.ResumeTiming();
    last = merge_particles(p, sets, *s.sim->kernel(), options);
    if (rebuild) {
      store_in_cell_order(p, nl);  // as the refinement and coarsening stages do
      nl.update(p);
    }
    benchmark::DoNotOptimize(p.size());
  }
  report(state, s);
  state.counters["merged"] = static_cast<double>(last.merged);
  state.counters["refused_angular_momentum"] = static_cast<double>(last.refused_angular_momentum);
  state.counters["refused_smoothing_length"] = static_cast<double>(last.refused_smoothing_length);
}

// ---- material models and contact, against BM_Forces on the 3D lattice ----

// Yield stresses of 0.1 MPa put every particle on the yield surface after the set-up step (the
// stretching adds 0.5 MPa per ns), so the return mappings are timed, not only the elastic
// predictor; the counter `plastic` is the fraction of particles that flowed.
const std::string kVonMisesYielding = "   type = von_mises\n   yield_stress = 0.1 MPa\n";
const std::string kJohnsonCookYielding =
    "   type = johnson_cook\n   A = 0.1 MPa\n   B = 0.1 MPa\n   n = 0.3\n   C = 0.01\n   reference_strain_rate = 1 1/s\n"
    "   m = 1\n   room_temperature = 293 K\n   melting_temperature = 1800 K\n";
const std::string kJohnsonCookHeating = kJohnsonCookYielding + "   specific_heat = 900 J/(kg K)\n";

/// The strength stage alone (deviatoric stress update and return mapping), one step of 1 ns.
void BM_Strength(benchmark::State& state, const std::string& name, const std::string& strength) {
  Scene& s = lattice_variant(name, strength);
  for (auto _ : state) {
    s.sim->dt = 1e-9;
    s.plan->scheduler.run_stage(Stage::strength, *s.sim);
  }
  s.sim->dt = 0.0;
  report(state, s);
  const Particles& p = s.sim->particles;
  const double* ep = p.field("plastic_strain").data.data();
  state.counters["plastic"] = static_cast<double>(std::count_if(ep, ep + p.size(), [](double e) { return e > 0; })) /
                              static_cast<double>(p.size());
}

/// The contact stage alone: 46^3 = 97 336 particles on a plane mesh of 2 x 71^2 = 10 082
/// triangles at z = 0, range 0.6 mm, so the bottom layer (2 116 particles, 0.5 mm above it) is in
/// contact and the rest is culled by the BVH.
void BM_Contact(benchmark::State& state) {
  const std::string floor =
      "[Bodies]\n [floor]\n  type = plane\n  point = '23 mm, 23 mm, 0'\n  normal = '0 0 1'\n  length = 46 mm\n"
      "  divisions = 71\n []\n[]\n[Contact]\n [floor]\n  type = penalty_mesh\n  bodies = floor\n  psi = 100 N\n"
      "  range = 0.6 mm\n []\n[]\n";
  Scene& s = lattice_variant("contact", kVonMises, floor);
  for (auto _ : state) s.plan->scheduler.run_stage(Stage::contact, *s.sim);
  report(state, s);
  state.counters["contacts"] = s.sim->monitors.at("Contact/floor/contacts");
}

// ---- the force loop ----

void BM_Continuity(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  for (auto _ : state) s.continuity().run(Stage::density, *s.sim);
  report(state, s);
}

void BM_Momentum(benchmark::State& state, int d, double artificial_stress) {
  Scene& s = lattice(d, artificial_stress);
  for (auto _ : state) s.momentum().run(Stage::acceleration, *s.sim);
  report(state, s);
}

/// Continuity + momentum, one evaluation: the pair loops of one step.
void BM_ForceLoop(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  for (auto _ : state) {
    s.continuity().run(Stage::density, *s.sim);
    s.momentum().run(Stage::acceleration, *s.sim);
  }
  report(state, s);
}

/// The whole force evaluation of a step (neighbour update, continuity, EOS, strength, momentum).
void BM_Forces(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  for (auto _ : state) s.forces_through_scheduler();
  report(state, s);
}

/// Momentum's CFL time step (a serial loop over the particles), called once per step.
void BM_StableTimeStep(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  for (auto _ : state) benchmark::DoNotOptimize(s.momentum().stable_time_step(*s.sim));
  report(state, s);
}

/// The per-particle std::pow(m / rho, 1 / D) of momentum's outer loop, alone (serial).
void BM_SpacingPow(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  const Particles& p = s.sim->particles;
  const double* m = p.field("mass").data.data();
  const double* rho = p.field("density").data.data();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) sum += std::pow(m[i] / rho[i], 1.0 / d);
    benchmark::DoNotOptimize(sum);
  }
  report(state, s);
}

/// The per-particle eigen-decomposition momentum does when artificial stress is on (serial).
template <int D>
void BM_EigenSolve(benchmark::State& state) {
  Scene& s = lattice(D);
  const Particles& p = s.sim->particles;
  const double* S = p.field("stress").data.data();
  const double* pr = p.field("pressure").data.data();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      Eigen::Matrix<double, D, D> m = Eigen::Matrix<double, D, D>::Identity() * -pr[i];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) m(a, b) += S[i * D * D + a * D + b];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> es(m);
      sum += es.eigenvalues()(0) + es.eigenvectors()(0, 0);
    }
    benchmark::DoNotOptimize(sum);
  }
  report(state, s);
}

/// The per-pair work of the artificial stress alone: std::pow(m_j / rho_j, 1 / D), two kernel
/// values and std::pow(W / W(spacing), n) for every listed pair (serial).
void BM_ArtificialStressPairPow(benchmark::State& state, int d) {
  Scene& s = lattice(d);
  const Particles& p = s.sim->particles;
  const Kernel& kernel = *s.sim->kernel();
  const NeighbourList& nl = s.sim->neighbours;
  const double* m = p.field("mass").data.data();
  const double* rho = p.field("density").data.data();
  const double* h = p.field("h").data.data();
  const double* x = p.field("position").data.data();
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double si = std::pow(m[i] / rho[i], 1.0 / d);
      for (std::uint32_t j : nl.of(i)) {
        double r2 = 0.0;
        for (int a = 0; a < d; ++a) r2 += (x[i * d + a] - x[j * d + a]) * (x[i * d + a] - x[j * d + a]);
        const double r = std::sqrt(r2), hij = 0.5 * (h[i] + h[j]);
        if (kernel.gradient_over_r(r, hij) == 0.0) continue;
        const double spacing = 0.5 * (si + std::pow(m[j] / rho[j], 1.0 / d));
        sum += std::pow(kernel.value(r, hij) / kernel.value(spacing, hij), 4.0);
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  report(state, s);
}

// ---- the module boundary ----

class Trivial : public Module {
 public:
  void run(Stage, Simulation&) override { benchmark::DoNotOptimize(++count); }
  long long count = 0;
};

struct Direct {
  void work() { benchmark::DoNotOptimize(++count); }
  long long count = 0;
};

/// One step's worth of run_stage calls (all 13 stages) over N trivial modules, spread round-robin
/// over the stages as the deck's modules would be.
void BM_Dispatch_Scheduler(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<Trivial> modules(n);
  Scheduler sched;
  for (std::size_t k = 0; k < n; ++k) {
    ModuleDeclaration d;
    d.runs_at(kStages[k % std::size(kStages)].stage);
    sched.add(modules[k], d, "trivial " + std::to_string(k));
  }
  Simulation sim(ProblemSettings{}, DeckVariables{});
  for (auto _ : state)
    for (const StageInfo& s : kStages) sched.run_stage(s.stage, sim);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));  // module calls
}

void BM_Dispatch_Direct(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<Direct> modules(n);
  for (auto _ : state)
    for (std::size_t k = 0; k < n; ++k) modules[k].work();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

/// One step of the real modules with dt = 0 (the state does not move), as run() drives it:
/// 13 run_stage calls, each scanning the task list and timing every module it runs.
void step_through_scheduler(Scene& s) {
  Scheduler& sched = s.plan->scheduler;
  Simulation& sim = *s.sim;
  sched.run_stage(Stage::predict, sim);
  s.forces_through_scheduler();
  for (const StageInfo& st : kStages)
    if (st.part > StepPart::forces) sched.run_stage(st.stage, sim);
}

/// The same step hard-wired: each module's run() called directly in stage order, no scheduler.
struct HardWired {
  std::vector<std::pair<Stage, Module*>> calls;
  explicit HardWired(Scene& s) {
    std::vector<std::pair<Stage, Module*>> all;
    for (auto& m : s.plan->modules)
      for (const auto& use : m.declaration.stages()) all.push_back({use.stage, m.module.get()});
    for (auto& m : s.plan->framework_modules) {
      ModuleDeclaration d;
      m->declare(d);
      for (const auto& use : d.stages()) all.push_back({use.stage, m.get()});
    }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    calls = std::move(all);
  }
  void step(Simulation& sim) const {
    for (const auto& [stage, m] : calls) m->run(stage, sim);
  }
};

void BM_Step_Scheduler(benchmark::State& state, Scene& (*scene)()) {
  Scene& s = scene();
  for (auto _ : state) step_through_scheduler(s);
  report(state, s);
}

void BM_Step_HardWired(benchmark::State& state, Scene& (*scene)()) {
  Scene& s = scene();
  HardWired h(s);
  for (auto _ : state) h.step(*s.sim);
  report(state, s);
}

Scene& lattice_2d() { return lattice(2); }

}  // namespace

BENCHMARK_CAPTURE(BM_Continuity, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Momentum, 2D, 2, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ForceLoop, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Forces, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Momentum, 2D_artificial_stress, 2, 0.3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_EigenSolve, 2)->Name("BM_EigenSolve/2D")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ArtificialStressPairPow, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_StableTimeStep, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SpacingPow, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 2D, 2, true, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 2D_arrays_grow, 2, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 2D_with_neighbour_rebuild, 2, true, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ForcesAfterRefine10Percent, 2D, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 2D, 2, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 2D_with_neighbour_rebuild, 2, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 2D_default_tolerance, 2, false, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Continuity, 3D, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Momentum, 3D, 3, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ForceLoop, 3D, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Forces, 3D, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 3D, 3, true, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 3D_arrays_grow, 3, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Refine10Percent, 3D_with_neighbour_rebuild, 3, true, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ForcesAfterRefine10Percent, 3D, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 3D, 3, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 3D_with_neighbour_rebuild, 3, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Coarsen10Percent, 3D_default_tolerance, 3, false, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_StableTimeStep, 3D, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Strength, 3D_von_mises_yielding, "von_mises", kVonMisesYielding)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Strength, 3D_johnson_cook_yielding, "johnson_cook", kJohnsonCookYielding)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Strength, 3D_johnson_cook_heating, "johnson_cook_heating", kJohnsonCookHeating)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Contact)->Name("BM_Contact/3D_plane_10082_triangles")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Dispatch_Scheduler)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Dispatch_Direct)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Step_Scheduler, spinning_body, spinning_body)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Step_HardWired, spinning_body, spinning_body)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Step_Scheduler, 2D, lattice_2d)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Step_HardWired, 2D, lattice_2d)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
