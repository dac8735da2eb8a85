// A randomised hunt for states that refinement and coarsening corrupt. Each sequence builds a 2D or
// 3D scene of two materials in three groups (steel with Johnson-Cook strength, heating and damage;
// aluminium with von Mises), a fixed and a pulled grip, a spinning initial velocity, artificial
// viscosity and a contact floor, then runs it with refinement and coarsening on random marks
// every step (every pattern, every strategy, random levels, waits and damage limits). The marks
// come from test criteria seeded per sequence and step, so every sequence is reproducible.
//
// Checked along the run, by an observer of the real pipeline:
//   after the neighbour search: the list holds every pair closer than support * max(h_i, h_j)
//     (brute force), in both directions;
//   after integration: every imposed particle (by id, as at the start) moves exactly as imposed;
//   across refinement + coarsening: mass, mass per group, linear momentum and total energy
//     (kinetic + internal) to round-off; angular momentum within what eq. 33 admits
//     (tolerance * sum m_j h_j of the merged particles) plus round-off; the imposed particles are
//     all there, untouched; damage never decreases (surviving particles keep theirs, neither the
//     mass-weighted total nor the mass at D >= 0.05, 0.5, 1 falls); every field finite; every
//     particle merged by eq. 32 has at least as many interaction partners (support * max(h_i, h_j))
//     as the fewest any particle of the initial lattice had. (A restored parent gets its own h
//     back, as a particle of the original lattice; among merged neighbours it has fewer partners
//     than a lattice corner, as any particle at a front between coarse and fine has: not checked.)
// A merge across groups would move mass between groups, so the per-group mass catches it.
//
// ADAPTSPH_INVARIANT_SEQUENCES sets the number of sequences (default: a few seconds' worth);
// ADAPTSPH_INVARIANT_SEED the first seed.
#include "session.hpp"

#include <adaptsph/coarsening.hpp>
#include <adaptsph/refinement.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace adaptsph;
using adaptsph::testing::Session;

namespace {

// Marks each particle with probability `fraction`, from a generator seeded by (seed, step).
template <class Base, Stage stage>
class RandomMarks : public Base {
 public:
  explicit RandomMarks(const ModuleArgs& a)
      : fraction_(a.params.real("fraction")), seed_(static_cast<std::uint64_t>(a.params.integer("seed"))) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(stage);
    d.reads<Vector>("position");
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    std::mt19937_64 rng(seed_ * 1000003u + static_cast<std::uint64_t>(sim.step));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& w : wants) w = u(rng) < fraction_;
  }

 private:
  double fraction_;
  std::uint64_t seed_;
};

Registrar test_criteria() {
  Registrar r;
  for (const char* category : {"refinement_criterion", "coarsening_criterion"}) {
    Schema s(category, "test_random", "marks particles at random, reproducibly");
    s.real("fraction", dim::none, "probability of a mark").at_least(0).at_most(1);
    s.integer("seed", "generator seed");
    if (std::string(category) == "refinement_criterion")
      r.add<RandomMarks<RefinementCriterion, Stage::refinement>>(std::move(s));
    else
      r.add<RandomMarks<CoarseningCriterion, Stage::coarsening>>(std::move(s));
  }
  return r;
}

struct Sequence {
  int dim = 2;
  std::string pattern, strategy;
  double refine_fraction = 0, coarsen_fraction = 0, max_damage = 0, tolerance = 1e-3;
  int max_level = 1, min_steps = 5, min_level = -1, steps = 30;
  unsigned seed = 0;

  std::string describe() const {
    std::ostringstream s;
    s << dim << "D seed " << seed << ": " << pattern << ", strategy " << strategy << ", refine " << refine_fraction
      << ", coarsen " << coarsen_fraction << ", max_level " << max_level << ", min_steps " << min_steps
      << ", min_level " << min_level << ", max_damage " << max_damage << ", tolerance " << tolerance << " m/s";
    return s.str();
  }
};

Sequence draw(unsigned seed) {
  std::mt19937 rng(seed);
  auto pick = [&](auto const& options) { return options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)]; };
  Sequence q;
  q.seed = seed;
  q.dim = seed % 3 == 2 ? 3 : 2;  // 3D costs more: one sequence in three
  // Admissible for Wendland C4 (docs/refinement-patterns.md): type, dispersion, ratio, centre.
  const std::vector<std::string> patterns2 = {"cubical 0.3333 0.85 false", "cubical 0.5 0.85 true",
                                              "hexagonal 0.6667 0.95 false", "hexagonal 0.6667 0.95 true",
                                              "triangular 0.6667 0.95 false", "triangular 0.6667 0.95 true"};
  const std::vector<std::string> patterns3 = {"cubical 0.3333 0.85 false", "cubical 0.5 0.85 true",
                                              "tetrahedral 0.5 0.85 false", "octahedral 0.5 0.85 false"};
  q.pattern = pick(q.dim == 2 ? patterns2 : patterns3);
  q.strategy = pick(std::vector<std::string>{"neighbour", "family", "area"});
  q.refine_fraction = pick(std::vector<double>{0.01, 0.03, 0.1});
  q.coarsen_fraction = pick(std::vector<double>{0.2, 0.5, 0.9});
  q.max_level = pick(std::vector<int>{1, 2, 3});
  q.min_steps = pick(std::vector<int>{0, 2, 5});
  q.min_level = pick(std::vector<int>{-1, 0});
  q.max_damage = pick(std::vector<double>{0.0, 0.2, 1.0});
  q.tolerance = pick(std::vector<double>{1e-3, 1e3});
  q.steps = q.dim == 2 ? 24 : 8;
  return q;
}

std::string deck(const Sequence& q) {
  std::istringstream pat(q.pattern);
  std::string type, eps, alpha, centre;
  pat >> type >> eps >> alpha >> centre;
  const bool d3 = q.dim == 3;
  const std::string z0 = d3 ? ", 0" : "", depth = d3 ? ", 4 mm" : "";
  std::ostringstream s;
  s << "v0 = 3 m/s\nw = 200 1/s\nyc = 2 mm\nxc = 6 mm\n[Problem]\n  dimension = " << q.dim << "\n  end_time = 1 s\n  max_steps = " << q.steps << "\n[]\n"
    << "[SPH]\n  viscosity_alpha = 1\n  viscosity_beta = 2\n[]\n"
    << "[Kernel]\n  type = wendland_c4\n[]\n[Geometry]\n";
  auto box = [&](const std::string& name, const std::string& origin, const std::string& size, const char* rho) {
    s << "  [" << name << "]\n    type = box\n    origin = '" << origin << "'\n    size = '" << size
      << "'\n    spacing = 1 mm\n    density = " << rho << "\n    smoothing_length_factor = 1.5\n  []\n";
  };
  box("grip", "0, 0" + z0, "1 mm, 4 mm" + depth, "7800 kg/m^3");
  box("steel", "1 mm, 0" + z0, (d3 ? "5 mm" : "7 mm") + std::string(", 4 mm") + depth, "7800 kg/m^3");
  box("aluminium", (d3 ? "6 mm" : "8 mm") + std::string(", 0") + z0, "4 mm, 4 mm" + depth, "2700 kg/m^3");
  const std::string pull_x = d3 ? "0.009" : "0.011";
  s << "[]\n[Materials]\n"
    << "  [steel]\n    density = 7800 kg/m^3\n    youngs_modulus = 200 GPa\n    poisson_ratio = 0.3\n"
       "    groups = 'grip steel'\n    [EOS]\n      type = mie_gruneisen\n    []\n"
       "    [Strength]\n      type = johnson_cook\n      A = 2 MPa\n      B = 5 MPa\n      n = 0.3\n"
       "      melting_temperature = 1700 K\n      specific_heat = 470 J/(kg*K)\n    []\n"
       "    [Damage]\n      type = johnson_cook\n      D1 = 0.002\n    []\n  []\n"
    << "  [aluminium]\n    density = 2700 kg/m^3\n    youngs_modulus = 70 GPa\n    poisson_ratio = 0.33\n"
       "    groups = aluminium\n    [EOS]\n      type = mie_gruneisen\n    []\n"
       "    [Strength]\n      type = von_mises\n      yield_stress = 2 MPa\n    []\n  []\n[]\n";
  s << "[Conditions]\n  [spin]\n    type = initial_velocity\n    velocity = 'v0 - w * (y - yc), w * (x - xc)"
    << (d3 ? ", 1 m/s" : "") << "'\n  []\n"
    << "  [hold]\n    type = fixed\n    groups = grip\n  []\n"
    << "  [pull]\n    type = prescribed_velocity\n    region = 'x > " << pull_x << "'\n    velocity = '2 m/s, 0"
    << (d3 ? ", 0" : "") << "'\n  []\n[]\n";
  // A floor just inside the contact range of the bottom row.
  s << "[Bodies]\n  [floor]\n    type = plane\n    point = '6 mm, 0.3 mm" << (d3 ? ", 2 mm" : "") << "'\n    normal = '0 1"
    << (d3 ? " 0" : "") << "'\n    length = 30 mm\n    divisions = 4\n  []\n[]\n"
    << "[Contact]\n  [floor]\n    type = penalty_mesh\n    bodies = floor\n    psi = 5 N\n    range = 0.25 mm\n  []\n[]\n";
  s << "[Refinement]\n  max_level = " << q.max_level << "\n  [Criteria]\n    [random]\n      type = test_random\n"
    << "      fraction = " << q.refine_fraction << "\n      seed = " << q.seed << "\n    []\n  []\n"
    << "  [Pattern]\n    type = " << type << "\n    dispersion = " << eps << "\n    smoothing_length_ratio = " << alpha
    << "\n    centre = " << centre << "\n  []\n[]\n";
  s << "[Coarsening]\n  min_level = " << q.min_level << "\n  min_steps_since_refinement = " << q.min_steps
    << "\n  max_damage = " << q.max_damage << "\n  angular_momentum_tolerance = " << q.tolerance << " m/s\n"
    << "  [Criteria]\n    [random]\n      type = test_random\n      fraction = " << q.coarsen_fraction
    << "\n      seed = " << q.seed + 7777 << "\n    []\n  []\n  [Strategy]\n    type = " << q.strategy << "\n  []\n[]\n";
  s << "[Integrator]\n  type = leapfrog\n[]\n";
  return s.str();
}

const double kDamageLevels[] = {0.05, 0.5, 1.0};

struct Totals {
  long double mass = 0, energy = 0, energy_scale = 0, damage = 0, momentum_scale = 0, angular_scale = 0;
  long double damaged_mass[3] = {0, 0, 0};  ///< mass at D >= each of kDamageLevels
  long double momentum[3] = {0, 0, 0}, angular[3] = {0, 0, 0};
  std::map<int, long double> group_mass;
};

Totals totals(const Particles& p) {
  Totals t;
  const int D = p.dimension();
  const double* e = p.field("internal_energy").data.data();
  const double* dmg = p.field("damage").data.data();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long double m = p.field("mass").data[i];
    const double* x = p.field("position").at(i);
    const double* v = p.field("velocity").at(i);
    long double X[3] = {0, 0, 0}, V[3] = {0, 0, 0}, v2 = 0;
    for (int d = 0; d < D; ++d) {
      X[d] = x[d];
      V[d] = v[d];
      v2 += V[d] * V[d];
    }
    t.mass += m;
    t.group_mass[p.group[i]] += m;
    t.energy += m * (e[i] + 0.5L * v2);
    t.energy_scale += m * (std::abs(e[i]) + 0.5L * v2);
    t.damage += m * dmg[i];
    for (int k = 0; k < 3; ++k) t.damaged_mass[k] += dmg[i] >= kDamageLevels[k] ? m : 0;
    t.momentum_scale += m * std::sqrt(v2);
    t.angular_scale += m * std::sqrt(v2) * std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
    for (int d = 0; d < 3; ++d) t.momentum[d] += m * V[d];
    t.angular[0] += m * (X[1] * V[2] - X[2] * V[1]);
    t.angular[1] += m * (X[2] * V[0] - X[0] * V[2]);
    t.angular[2] += m * (X[0] * V[1] - X[1] * V[0]);
  }
  return t;
}

double norm_diff(const long double* a, const long double* b) {
  long double s = 0;
  for (int k = 0; k < 3; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return static_cast<double>(std::sqrt(s));
}

double dist2(const Particles& p, std::size_t i, std::size_t j) {
  double r2 = 0;
  for (int d = 0; d < p.dimension(); ++d) {
    const double dx = p.field("position").at(i)[d] - p.field("position").at(j)[d];
    r2 += dx * dx;
  }
  return r2;
}

// Interaction partners of i: |x_i - x_j| < support * max(h_i, h_j), the pairs the SPH sums see (a
// small particle among large ones is inside their supports even where they are outside its own).
int coordination(const Particles& p, std::size_t i, double support) {
  const double* h = p.field("h").data.data();
  int n = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double reach = support * std::max(h[i], h[j]) * (1 - 1e-9);
    if (j != i && dist2(p, i, j) < reach * reach) ++n;
  }
  return n;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

struct Findings {
  std::size_t steps = 0, children = 0, merges = 0, balanced_steps = 0, families_restored = 0;
  // Fewest interaction partners of any particle after a step, against the initial lattice's corner.
  int fewest[2] = {1 << 30, 1 << 30}, corner[2] = {0, 0};  // 2D, 3D
};

// Runs one sequence; every violated invariant is a test failure naming the sequence and step.
void run_sequence(const Sequence& q, Findings& found) {
  SCOPED_TRACE(q.describe());
  Session session(deck(q), test_criteria());
  const double support = session.plan().kernel->support();
  std::map<std::int64_t, std::array<double, 3>> imposed_velocity;  // by id: what the conditions impose
  std::map<std::int64_t, double> damage_before;
  std::set<std::int64_t> ids_before;
  Totals before;
  int fewest_neighbours = -1;
  std::size_t failures = 0;
  auto fail = [&](const Simulation& sim, const std::string& what) {
    if (++failures <= 5) ADD_FAILURE() << "step " << sim.step << ": " << what;
  };

  session.run([&](Stage stage, const Simulation& sim) {
    const Particles& p = sim.particles;
    const int D = p.dimension();
    if (stage == Stage::neighbour_search) {
      if (fewest_neighbours < 0) {
        fewest_neighbours = 1 << 30;
        for (std::size_t i = 0; i < p.size(); ++i) fewest_neighbours = std::min(fewest_neighbours, coordination(p, i, support));
      }
      const double* h = p.field("h").data.data();
      std::size_t missing = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::set<std::uint32_t> listed(sim.neighbours.of(i).begin(), sim.neighbours.of(i).end());
        for (std::size_t j = 0; j < p.size(); ++j) {
          const double reach = support * std::max(h[i], h[j]);
          if (j != i && dist2(p, i, j) < reach * reach && !listed.count(static_cast<std::uint32_t>(j))) ++missing;
        }
      }
      if (missing) fail(sim, std::to_string(missing) + " neighbour pairs missing from the list");
      return;
    }
    if (stage == Stage::integration) {
      const double* imposed = p.field("imposed").data.data();
      if (imposed_velocity.empty())
        for (std::size_t i = 0; i < p.size(); ++i)
          if (imposed[i] != 0.0) {
            const bool pulled = p.point(i)[0] > 5e-3;
            imposed_velocity[p.id[i]] = {pulled ? 2.0 : 0.0, 0.0, 0.0};
          }
      std::size_t seen = 0, wrong = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        auto it = imposed_velocity.find(p.id[i]);
        if (it == imposed_velocity.end()) continue;
        ++seen;
        for (int d = 0; d < D; ++d) wrong += p.field("velocity").at(i)[d] != it->second[d];
      }
      if (seen != imposed_velocity.size()) fail(sim, "imposed particles missing");
      if (wrong) fail(sim, std::to_string(wrong) + " velocity components of imposed particles not as imposed");
      before = totals(p);
      damage_before.clear();
      ids_before.clear();
      for (std::size_t i = 0; i < p.size(); ++i) {
        damage_before[p.id[i]] = p.field("damage").data[i];
        ids_before.insert(p.id[i]);
      }
      return;
    }
    if (stage != Stage::coarsening) return;
    ++found.steps;
    const Totals after = totals(p);
    const double children = sim.monitors.at("refinement/children"), merges = sim.monitors.at("coarsening/merges");
    found.children += static_cast<std::size_t>(children);
    found.merges += static_cast<std::size_t>(merges);
    found.families_restored += static_cast<std::size_t>(sim.monitors.at("coarsening/families_restored"));
    // Net zero: as many made as merged away (children minus their parents equals merged minus merges).
    if (children > 0 && merges > 0 && p.size() == ids_before.size()) ++found.balanced_steps;

    const double tiny = 1e-13;
    if (std::abs(static_cast<double>((after.mass - before.mass) / before.mass)) > tiny) fail(sim, "mass changed");
    for (const auto& [g, m] : before.group_mass)
      if (std::abs(static_cast<double>((after.group_mass.count(g) ? after.group_mass.at(g) : 0) - m) / m) > tiny)
        fail(sim, "the mass of group " + p.group_names().at(g) + " changed: a merge crossed groups");
    if (norm_diff(after.momentum, before.momentum) > tiny * static_cast<double>(before.momentum_scale))
      fail(sim, "linear momentum changed by " + sci(norm_diff(after.momentum, before.momentum)));
    if (std::abs(static_cast<double>(after.energy - before.energy)) > 1e-12 * static_cast<double>(before.energy_scale))
      fail(sim, "total energy changed by " + sci(static_cast<double>((after.energy - before.energy) / before.energy_scale)) +
                    " (relative)");
    // Eq. 33 admits |dL| <= tolerance m_j h_j per merge. Merged particles: fresh ids with no parent,
    // and restored parents (an id from before this step that was not present); fresh ids with a
    // parent are this step's children.
    const std::int64_t newest_before = ids_before.empty() ? -1 : *ids_before.rbegin();
    long double admitted = 0;
    std::vector<std::size_t> merged_now;  // by eq. 32 (restored parents get their own h back exactly)
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (ids_before.count(p.id[i])) continue;
      const bool fresh = p.id[i] > newest_before;
      if (fresh && p.origin[i] != p.id[i]) continue;
      if (fresh) merged_now.push_back(i);
      admitted += q.tolerance * p.field("mass").data[i] * p.field("h").data[i];
    }
    if (norm_diff(after.angular, before.angular) > static_cast<double>(admitted) + 1e-12 * static_cast<double>(before.angular_scale))
      fail(sim, "angular momentum changed by " + sci(norm_diff(after.angular, before.angular)) +
                    ", more than eq. 33 admits (" + sci(static_cast<double>(admitted)) + ")");
    // Imposed particles: all there, never adapted.
    std::size_t imposed_present = 0;
    for (std::size_t i = 0; i < p.size(); ++i) imposed_present += imposed_velocity.count(p.id[i]);
    if (imposed_present != imposed_velocity.size()) fail(sim, "an imposed particle was adapted");
    // Damage never heals.
    for (std::size_t i = 0; i < p.size(); ++i) {
      auto it = damage_before.find(p.id[i]);
      if (it != damage_before.end() && ids_before.count(p.id[i]) && p.field("damage").data[i] < it->second)
        fail(sim, "particle " + std::to_string(p.id[i]) + " lost damage");
    }
    if (after.damage < before.damage * (1 - 1e-12L)) fail(sim, "the mass-weighted damage decreased");
    // Averaging would keep the mass-weighted total; it is the mass at each damage level that shows healing.
    for (int k = 0; k < 3; ++k)
      if (after.damaged_mass[k] < before.damaged_mass[k] * (1 - 1e-12L))
        fail(sim, "less mass is at D >= " + sci(kDamageLevels[k]) + " than before: a merge healed damage");
    // Every field finite.
    for (const std::string& name : p.field_names())
      for (double v : p.field(name).data)
        if (!std::isfinite(v)) {
          fail(sim, "field " + name + " is not finite");
          break;
        }
    // Not an invariant (see the header), measured at the end: the fewest partners of any particle.
    if (sim.step == q.steps)
      for (std::size_t i = 0; i < p.size(); ++i)
        found.fewest[D - 2] = std::min(found.fewest[D - 2], coordination(p, i, support));
    found.corner[D - 2] = fewest_neighbours;
    // Merged particles keep a kernel's worth of neighbours.
    for (std::size_t i : merged_now) {
      const int n = coordination(p, i, support);
      if (n < fewest_neighbours)
        fail(sim, "a merged particle (id " + std::to_string(p.id[i]) + ", level " + std::to_string(p.level[i]) + ") has " +
                      std::to_string(n) + " neighbours, fewer than the " + std::to_string(fewest_neighbours) +
                      " of the initial lattice's corner");
    }
  });
}

std::size_t env_count(const char* name, std::size_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? static_cast<std::size_t>(std::strtoull(v, nullptr, 10)) : fallback;
}

}  // namespace

TEST(AdaptivityInvariants, RandomRefineAndMergeSequencesKeepEveryInvariant) {
  const std::size_t sequences = env_count("ADAPTSPH_INVARIANT_SEQUENCES", 24);
  const auto first = static_cast<unsigned>(env_count("ADAPTSPH_INVARIANT_SEED", 1));
  Findings found;
  for (std::size_t k = 0; k < sequences; ++k) run_sequence(draw(first + static_cast<unsigned>(k)), found);
  std::printf("[measured] %zu sequences (seeds %u..%zu), %zu steps: %zu children made, %zu merges (%zu families "
              "restored), %zu steps with refinement and coarsening together leaving the count unchanged; fewest "
              "interaction partners of any particle at the end: %d in 2D, %d in 3D (initial lattice corner: %d, %d)\n",
              sequences, first, first + sequences - 1, found.steps, found.children, found.merges,
              found.families_restored, found.balanced_steps, found.fewest[0], found.fewest[1], found.corner[0],
              found.corner[1]);
  EXPECT_GT(found.children, 0u);
  EXPECT_GT(found.merges, 0u);
}
