// coarsening_criterion and coarsening_strategy modules (paper Sect. 3.2). The coarsening driver
// combines the criteria, applies the safeguards (groups, imposed motion, steps since refinement,
// levels) and merges the sets the strategy returns.
#include "adaptivity.hpp"

#include <adaptsph/coarsening.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <map>
#include <unordered_map>

namespace adaptsph::adaptivity {
namespace {

// ---- criteria ----

class VonMisesBelow : public CoarseningCriterion {
 public:
  explicit VonMisesBelow(const ModuleArgs& a) : threshold_(a.params.real("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::coarsening);
    von_mises_ = d.reads<Scalar>("von_mises");
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const double* vm = von_mises_.in(sim.particles);
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      if (vm[i] < threshold_) wants[i] = 1;
  }

 private:
  double threshold_;
  FieldReader<Scalar> von_mises_;
};

class SpeedBelow : public CoarseningCriterion {
 public:
  explicit SpeedBelow(const ModuleArgs& a) : threshold_(a.params.real("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::coarsening);
    velocity_ = d.reads<Vector>("velocity");
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const Particles& p = sim.particles;
    const double* v = velocity_.in(p);
    const int dim = p.dimension();
    for (std::size_t i = 0; i < p.size(); ++i) {
      double s2 = 0.0;
      for (int d = 0; d < dim; ++d) s2 += v[i * dim + d] * v[i * dim + d];
      if (s2 < threshold_ * threshold_) wants[i] = 1;
    }
  }

 private:
  double threshold_;
  FieldReader<Vector> velocity_;
};

// More neighbours inside the support than `threshold`: the region is densely covered (refined
// particles that have been pushed together again).
class CoordinationNumberAbove : public CoarseningCriterion {
 public:
  explicit CoordinationNumberAbove(const ModuleArgs& a) : threshold_(a.params.integer("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::coarsening);
    x_ = d.reads<Vector>("position");
    h_ = d.reads<Scalar>("h");
    d.uses_neighbours();
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const std::vector<int> count = coordination_numbers(sim, x_.in(sim.particles), h_.in(sim.particles));
    for (std::size_t i = 0; i < count.size(); ++i)
      if (count[i] > threshold_) wants[i] = 1;
  }

 private:
  long long threshold_;
  FieldReader<Vector> x_;
  FieldReader<Scalar> h_;
};

// ---- strategies ----

std::size_t merge_size(const ModuleArgs& a) {
  return a.params.has("particles_per_merge") ? static_cast<std::size_t>(a.params.integer("particles_per_merge"))
                                             : (a.dimension == 2 ? 4 : 8);
}

double distance2(const double* x, int dim, std::size_t i, std::size_t j) {
  double r2 = 0.0;
  for (int d = 0; d < dim; ++d) r2 += (x[i * dim + d] - x[j * dim + d]) * (x[i * dim + d] - x[j * dim + d]);
  return r2;
}

// Greedy, in index order: each free marked particle takes its nearest free marked neighbours of
// its own group up to N - 1 (those of its own family first when `same_origin_first`). `used`
// marks the particles already in a set; `x` are the positions.
void nearest_neighbour_sets(const Simulation& sim, const double* x, const std::vector<char>& eligible, std::size_t N,
                            bool same_origin_first, std::vector<char>& used,
                            std::vector<std::vector<std::size_t>>& sets) {
  const Particles& p = sim.particles;
  const int dim = p.dimension();
  // (foreign family, distance^2, index): a foreign family sorts after every member of the own
  // one, and by distance among themselves.
  struct Candidate {
    bool foreign;
    double r2;
    std::uint32_t j;
    bool operator<(const Candidate& o) const {
      return foreign != o.foreign ? o.foreign : r2 != o.r2 ? r2 < o.r2 : j < o.j;
    }
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!eligible[i] || used[i]) continue;
    candidates.clear();
    for (std::uint32_t j : sim.neighbours.of(i)) {
      if (!eligible[j] || used[j] || p.group[j] != p.group[i]) continue;
      candidates.push_back({same_origin_first && p.origin[j] != p.origin[i], distance2(x, dim, i, j), j});
    }
    if (candidates.empty()) continue;
    const std::size_t take = std::min(N - 1, candidates.size());
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(take), candidates.end());
    std::vector<std::size_t> set = {i};
    for (std::size_t k = 0; k < take; ++k) set.push_back(candidates[k].j);
    for (std::size_t j : set) used[j] = 1;
    sets.push_back(std::move(set));
  }
}

class NeighbourStrategy : public CoarseningStrategy {
 public:
  explicit NeighbourStrategy(const ModuleArgs& a) : N_(merge_size(a)) {}
  void declare(ModuleDeclaration& d) override {
    d.uses_neighbours();
    x_ = d.reads<Vector>("position");  // in group(), which the coarsening driver calls
  }
  std::vector<std::vector<std::size_t>> group(const Simulation& sim, const std::vector<char>& eligible) const override {
    std::vector<std::vector<std::size_t>> sets;
    std::vector<char> used(eligible.size(), 0);
    nearest_neighbour_sets(sim, x_.in(sim.particles), eligible, N_, false, used, sets);
    return sets;
  }

 private:
  std::size_t N_;
  FieldReader<Vector> x_;
};

// Whole families first (every child of one parent present and marked: merging them gives the
// parent back). A family whose children are all present but not all marked yet waits for the
// rest; only particles without a family that can still be completed (originals, children whose
// siblings were merged elsewhere) fall back to nearest neighbours, own family first.
class FamilyStrategy : public CoarseningStrategy {
 public:
  explicit FamilyStrategy(const ModuleArgs& a) : N_(merge_size(a)) {}
  void declare(ModuleDeclaration& d) override {
    d.uses_neighbours();
    x_ = d.reads<Vector>("position");  // in group(), which the coarsening driver calls
  }
  std::vector<std::vector<std::size_t>> group(const Simulation& sim, const std::vector<char>& eligible) const override {
    const Particles& p = sim.particles;
    std::unordered_map<std::int64_t, std::vector<std::size_t>> families;
    std::unordered_map<std::int64_t, std::size_t> present;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Children at any level: those of a merged particle are level 0.
      if (p.origin[i] == p.id[i] || !p.retired.count(p.origin[i])) continue;
      ++present[p.origin[i]];
      if (eligible[i]) families[p.origin[i]].push_back(i);
    }
    std::vector<std::vector<std::size_t>> sets;
    std::vector<char> used(eligible.size(), 0);
    for (auto& [origin, members] : families) {
      const auto children = static_cast<std::size_t>(p.retired.at(origin).children);
      if (present[origin] != children) continue;  // broken family: the fall-back takes it
      for (std::size_t i : members) used[i] = 1;   // complete or waiting: not for the fall-back
      if (members.size() == children) sets.push_back(std::move(members));
    }
    // Hash order is not reproducible; index order is.
    std::sort(sets.begin(), sets.end());
    nearest_neighbour_sets(sim, x_.in(p), eligible, N_, true, used, sets);
    return sets;
  }

 private:
  std::size_t N_;
  FieldReader<Vector> x_;
};

// Boxes of half-width box_size h around the marked particles; overlapping boxes link their
// particles into regions; each region's enclosing cuboid is divided into about n / N subregions,
// of equal size (static) or equal particle count (dynamic); each subregion's particles merge.
class AreaStrategy : public CoarseningStrategy {
 public:
  explicit AreaStrategy(const ModuleArgs& a)
      : N_(merge_size(a)), box_(a.params.real("box_size")), dynamic_(a.params.string("division") == "dynamic"),
        errors_(a.params) {}
  void declare(ModuleDeclaration& d) override {
    d.uses_neighbours();
    // in group(), which the coarsening driver calls
    x_ = d.reads<Vector>("position");
    h_ = d.reads<Scalar>("h");
  }

  // Overlapping boxes are at most 2 sqrt(d) box_size max(h) apart; the neighbour list holds every
  // pair closer than support max(h). A larger box would link particles the list cannot see.
  void setup(Simulation& sim) override {
    const double support = sim.kernel()->support(), limit = support / (2.0 * std::sqrt(sim.dimension()));
    if (box_ > limit)
      throw errors_.param_error("box_size",
                                std::to_string(box_) + " links particles farther apart than the kernel support (" +
                                    std::to_string(support) + " h) in " + std::to_string(sim.dimension()) + "D",
                                {"use box_size <= support / (2 sqrt(d)) = " + std::to_string(limit)});
  }

  std::vector<std::vector<std::size_t>> group(const Simulation& sim, const std::vector<char>& eligible) const override {
    const Particles& p = sim.particles;
    const int dim = p.dimension();
    const double* x = x_.in(p);
    const double* h = h_.in(p);
    // Union-find over the marked particles of one group whose boxes overlap (setup checked that
    // such pairs are in the neighbour list).
    std::vector<std::size_t> parent(p.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!eligible[i]) continue;
      for (std::uint32_t j : sim.neighbours.of(i)) {
        if (j <= i || !eligible[j] || p.group[j] != p.group[i]) continue;
        bool overlap = true;
        for (int d = 0; d < dim; ++d) overlap = overlap && std::abs(x[i * dim + d] - x[j * dim + d]) < box_ * (h[i] + h[j]);
        if (overlap) parent[find(i)] = find(j);
      }
    }
    std::map<std::size_t, std::vector<std::size_t>> regions;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (eligible[i]) regions[find(i)].push_back(i);
    std::vector<std::vector<std::size_t>> sets;
    for (auto& [root, members] : regions) {
      if (members.size() < 2) continue;
      const std::size_t pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(static_cast<double>(members.size()) / static_cast<double>(N_))));
      if (dynamic_)
        bisect(p, x, members, pieces, sets);
      else
        grid(p, x, members, pieces, sets);
    }
    return sets;
  }

 private:
  // Equal particle counts: split along the longest extent so each side gets its share of pieces.
  void bisect(const Particles& p, const double* x, std::vector<std::size_t> members, std::size_t pieces,
              std::vector<std::vector<std::size_t>>& sets) const {
    if (pieces <= 1 || members.size() < 4) {
      if (members.size() >= 2) sets.push_back(std::move(members));
      return;
    }
    const int axis = longest_axis(p, x, members);
    const int dim = p.dimension();
    const std::size_t left_pieces = pieces / 2;
    const std::size_t cut = members.size() * left_pieces / pieces;
    std::nth_element(members.begin(), members.begin() + static_cast<std::ptrdiff_t>(cut), members.end(),
                     [&](std::size_t a, std::size_t b) { return x[a * dim + axis] < x[b * dim + axis]; });
    std::vector<std::size_t> right(members.begin() + static_cast<std::ptrdiff_t>(cut), members.end());
    members.resize(cut);
    bisect(p, x, std::move(members), left_pieces, sets);
    bisect(p, x, std::move(right), pieces - left_pieces, sets);
  }

  // Equal sizes: a grid over the cuboid with cells as near to cubes as the piece count allows.
  void grid(const Particles& p, const double* x, const std::vector<std::size_t>& members, std::size_t pieces,
            std::vector<std::vector<std::size_t>>& sets) const {
    const int dim = p.dimension();
    double lo[3], hi[3];
    bounds(p, x, members, lo, hi);
    double volume = 1.0;
    int active = 0;
    for (int d = 0; d < dim; ++d)
      if (hi[d] > lo[d]) {
        volume *= hi[d] - lo[d];
        ++active;
      }
    const double cell = active ? std::pow(volume / static_cast<double>(pieces), 1.0 / active) : 1.0;
    long long counts[3] = {1, 1, 1};
    for (int d = 0; d < dim; ++d)
      if (hi[d] > lo[d]) counts[d] = std::max(1LL, std::llround((hi[d] - lo[d]) / cell));
    std::map<long long, std::vector<std::size_t>> cells;
    for (std::size_t i : members) {
      long long key = 0;
      for (int d = 0; d < dim; ++d) {
        long long c = hi[d] > lo[d] ? static_cast<long long>((x[i * dim + d] - lo[d]) / (hi[d] - lo[d]) * counts[d]) : 0;
        key = key * counts[d] + std::min(c, counts[d] - 1);
      }
      cells[key].push_back(i);
    }
    for (auto& [key, c] : cells)
      if (c.size() >= 2) sets.push_back(std::move(c));
  }

  static void bounds(const Particles& p, const double* x, const std::vector<std::size_t>& members, double lo[3],
                     double hi[3]) {
    const int dim = p.dimension();
    for (int d = 0; d < 3; ++d) {
      lo[d] = 0.0;
      hi[d] = 0.0;
    }
    for (int d = 0; d < dim; ++d) {
      lo[d] = hi[d] = x[members.front() * dim + d];
      for (std::size_t i : members) {
        lo[d] = std::min(lo[d], x[i * dim + d]);
        hi[d] = std::max(hi[d], x[i * dim + d]);
      }
    }
  }
  static int longest_axis(const Particles& p, const double* x, const std::vector<std::size_t>& members) {
    double lo[3], hi[3];
    bounds(p, x, members, lo, hi);
    int axis = 0;
    for (int d = 1; d < p.dimension(); ++d)
      if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    return axis;
  }

  std::size_t N_;
  double box_;
  bool dynamic_;
  BlockErrors errors_;
  FieldReader<Vector> x_;
  FieldReader<Scalar> h_;
};

void add_merge_size(Schema& s) {
  s.integer("particles_per_merge", "N, particles merged into one (default: 4 in 2D, 8 in 3D, as the paper)")
      .optional()
      .at_least(2)
      .at_most(64);
}

}  // namespace

void register_coarsening(Registrar& r) {
  {
    Schema s("coarsening_criterion", "von_mises_below",
             "Merge particles whose von Mises stress is below `threshold` (the paper uses a tenth of the refinement "
             "threshold).");
    s.real("threshold", dim::pressure, "von Mises stress below which a particle may be merged").above(0);
    r.add<VonMisesBelow>(std::move(s));
  }
  {
    Schema s("coarsening_criterion", "speed_below", "Merge particles slower than `threshold`.");
    s.real("threshold", dim::velocity, "speed below which a particle may be merged").above(0);
    r.add<SpeedBelow>(std::move(s));
  }
  {
    Schema s("coarsening_criterion", "region",
             "Merge particles inside a region, an expression of x, y, z and t that is nonzero inside (a plane the body "
             "moves through, a moving half-space).");
    s.function("region", dim::none, "nonzero inside, e.g. 'x > 0.2'");
    r.add<RegionCriterion<CoarseningCriterion, Stage::coarsening>>(std::move(s));
  }
  {
    Schema s("coarsening_criterion", "coordination_number_above",
             "Merge particles with more than `threshold` neighbours inside their support.");
    s.integer("threshold", "merge above this many neighbours").at_least(1);
    r.add<CoordinationNumberAbove>(std::move(s));
  }
  {
    Schema s("coarsening_strategy", "neighbour",
             "Each marked particle, in index order, merges with its nearest marked neighbours up to N; no particle "
             "takes part in two merges in one step (2D and 3D).");
    add_merge_size(s);
    r.add<NeighbourStrategy>(std::move(s));
  }
  {
    Schema s("coarsening_strategy", "family",
             "Whole families first: when every child of one parent is present and marked they merge and give back the "
             "parent exactly (id, position, mass, h). The remaining marked particles merge with their nearest marked "
             "neighbours, those of their own family first (paper Sect. 3.2; 2D and 3D).");
    add_merge_size(s);
    r.add<FamilyStrategy>(std::move(s));
  }
  {
    Schema s("coarsening_strategy", "area",
             "Boxes around the marked particles; overlapping boxes form linked regions; each region's enclosing cuboid "
             "is divided into about n/N subregions whose particles merge (2D and 3D).");
    add_merge_size(s);
    s.real("box_size", dim::none, "half-width of the box around each marked particle, in units of its h")
        .optional("0.5")
        .above(0)
        .at_most(1);
    s.choice("division", {"static", "dynamic"},
             "static: subregions of equal size; dynamic: subregions of equal particle count")
        .optional("dynamic");
    r.add<AreaStrategy>(std::move(s));
  }
}

}  // namespace adaptsph::adaptivity
