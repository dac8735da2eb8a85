#include "coarsening_driver.hpp"

#include <adaptsph/dimension.hpp>
#include <adaptsph/groups.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace adaptsph {

CoarseningCriterion::~CoarseningCriterion() = default;
CoarseningStrategy::~CoarseningStrategy() = default;

namespace {

// Eq. 32, m W(0, h) = S, by Newton-Raphson on u = ln h, where f(u) = m W(0, e^u) - S is convex and
// decreasing, so the iteration converges monotonically from any start. Returns 0 when S = 0 (no
// root: the constituents lie beyond each other's support from the centre) or when it does not
// converge within `iterations`.
double merged_smoothing_length(const Kernel& kernel, double m, double S, double h0, double tolerance, int iterations) {
  if (!(S > 0.0)) return 0.0;
  const int d = kernel.dimension();
  double h = h0;
  for (int k = 0; k < iterations; ++k) {
    const double w0 = m * kernel.value(0.0, h);
    const double f = w0 - S, df_du = -d * w0;  // d/du of m W(0, e^u) = -d m W(0, h)
    const double h_next = h * std::exp(-f / df_du);
    if (std::abs(h_next - h) <= tolerance * h) return h_next;
    h = h_next;
  }
  return 0.0;
}

// The smoothing length a merged particle needs to keep its constituents' neighbour count: their
// mass-weighted mean ratio of h to spacing, with the spacing taken as volume^(1/d) (m_i / rho_i,
// or m_i where there is no density: only the ratio counts).
double smoothing_length_floor(const std::vector<std::size_t>& set, const double* m, const double* h,
                              const double* rho, int dim) {
  double ratio = 0.0, volume = 0.0, mass = 0.0;
  for (std::size_t i : set) {
    const double vi = rho ? m[i] / rho[i] : m[i];
    ratio += m[i] * h[i] / std::pow(vi, 1.0 / dim);
    volume += vi;
    mass += m[i];
  }
  return ratio / mass * std::pow(volume, 1.0 / dim);
}

// One call of merge_particles: first each set is checked and its merged particle computed
// (accept), then the accepted ones are appended and their constituents removed (write).
class Merger {
 public:
  Merger(Particles& p, const Kernel& kernel, const MergeOptions& options)
      : p_(p),
        kernel_(kernel),
        options_(options),
        dim_(p.dimension()),
        x_(p.field("position").data.data()),
        v_(p.field("velocity").data.data()),
        m_(p.field("mass").data.data()),
        h_(p.field("h").data.data()),
        rho_(p.has_field("density") ? p.field("density").data.data() : nullptr) {}

  struct Merged {
    const std::vector<std::size_t>* set;
    double m = 0.0, h = 0.0, rho = 0.0;
    double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    double spread = 0.0;  ///< 1/2 sum_i m_i |v_i - v|^2, the kinetic energy eq. 31 takes out
    const Particles::Retired* family = nullptr;
    std::int64_t family_id = -1;
  };

  // Eqs. 30-31 for the set; false (and counted in the report) when eq. 32 or eq. 33 refuses it.
  bool accept(const std::vector<std::size_t>& set, Merged& g) {
    for (std::size_t i : set)
      if (i >= p_.size() || p_.group[i] != p_.group[set.front()])
        throw std::invalid_argument("merge_particles: a set holds particles of different groups (or an index out of "
                                    "range); merges stay inside one group, and so inside one material");
    g.set = &set;
    double volume = 0.0;
    for (std::size_t i : set) {
      g.m += m_[i];
      if (rho_) volume += m_[i] / rho_[i];
      for (int c = 0; c < dim_; ++c) {
        g.x[c] += m_[i] * x_[i * dim_ + c];
        g.v[c] += m_[i] * v_[i * dim_ + c];
      }
    }
    for (int c = 0; c < dim_; ++c) {
      g.x[c] /= g.m;
      g.v[c] /= g.m;
    }
    g.rho = rho_ ? g.m / volume : 0.0;
    if (!choose_smoothing_length(g)) {
      ++report.refused_smoothing_length;
      return false;
    }
    if (!keeps_angular_momentum(g)) {
      ++report.refused_angular_momentum;
      return false;
    }
    double before = 0.0, after = 0.0;
    for (std::size_t i : set)
      for (int c = 0; c < dim_; ++c) before += 0.5 * m_[i] * v_[i * dim_ + c] * v_[i * dim_ + c];
    for (int c = 0; c < dim_; ++c) after += 0.5 * g.m * g.v[c] * g.v[c];
    report.kinetic_energy_change += after - before;
    report.velocity_spread_energy += g.spread;
    return true;
  }

  // Appends the merged particles and removes their constituents.
  void write(const std::vector<Merged>& accepted) {
    if (accepted.empty()) return;
    const std::size_t first = p_.append(accepted.size());  // may move every array
    std::vector<char> remove(p_.size(), 0);
    // Fields with their own rule; every other one is the mass-weighted mean.
    const std::set<std::string> own = {"position", "velocity", "mass", "h", "density", "refined_at_step", "imposed", "damage"};
    std::vector<FieldArray*> averaged;
    for (const std::string& name : p_.field_names())
      if (!own.count(name)) averaged.push_back(&p_.field(name));
    double* px = p_.field("position").data.data();
    double* pv = p_.field("velocity").data.data();
    double* pm = p_.field("mass").data.data();
    double* ph = p_.field("h").data.data();
    double* prho = rho_ ? p_.field("density").data.data() : nullptr;
    double* energy = p_.has_field("internal_energy") ? p_.field("internal_energy").data.data() : nullptr;
    double* refined_at = p_.has_field("refined_at_step") ? p_.field("refined_at_step").data.data() : nullptr;
    double* damage = p_.has_field("damage") ? p_.field("damage").data.data() : nullptr;
    for (std::size_t k = 0; k < accepted.size(); ++k) {
      const Merged& g = accepted[k];
      const std::size_t j = first + k;
      std::copy_n(g.x, dim_, px + j * dim_);
      std::copy_n(g.v, dim_, pv + j * dim_);
      pm[j] = g.m;
      ph[j] = g.h;
      if (prho) prho[j] = g.rho;
      for (FieldArray* f : averaged) {
        double* out = f->at(j);
        for (std::size_t i : *g.set)
          for (int c = 0; c < f->components; ++c) out[c] += pm[i] * f->at(i)[c];
        for (int c = 0; c < f->components; ++c) out[c] /= g.m;
      }
      // The kinetic energy of the velocity spread becomes heat: total energy is kept.
      if (energy) energy[j] += g.spread / g.m;
      write_identity(g, j, refined_at, damage);
      for (std::size_t i : *g.set) remove[i] = 1;
      report.merged += g.set->size();
    }
    report.merges = accepted.size();
    p_.remove(remove);
  }

  MergeReport report;

 private:
  // A whole family of children (same origin and level, as many as were made) restores its
  // parent's h; any other set takes eq. 32's, raised to the floor. False when eq. 32 has no root.
  bool choose_smoothing_length(Merged& g) {
    const std::vector<std::size_t>& set = *g.set;
    const std::int64_t origin = p_.origin[set.front()];
    auto it = p_.retired.find(origin);
    if (it != p_.retired.end() && static_cast<std::size_t>(it->second.children) == set.size() &&
        std::all_of(set.begin(), set.end(),
                    [&](std::size_t i) { return p_.origin[i] == origin && p_.level[i] == p_.level[set.front()]; })) {
      g.family = &it->second;
      g.family_id = origin;
      g.h = it->second.h;
      return true;
    }
    double S = 0.0, mh = 0.0;
    for (std::size_t i : set) {
      S += m_[i] * kernel_.value(std::sqrt(squared_distance(g.x, x_ + i * dim_, dim_)), h_[i]);
      mh += m_[i] * h_[i];
    }
    // Start from the mean h scaled to the merged volume, m / m_mean = set size.
    const double h0 = mh / g.m * std::pow(static_cast<double>(set.size()), 1.0 / dim_);
    g.h = merged_smoothing_length(kernel_, g.m, S, h0, options_.newton_tolerance, options_.newton_iterations);
    if (g.h == 0.0) return false;
    // Eq. 32 matches the density at the new centre; with a peaked kernel that takes a smaller h
    // relative to the new spacing than the constituents had, and too few neighbours.
    const double floor = smoothing_length_floor(set, m_, h_, rho_, dim_);
    if (g.h < floor) {
      g.h = floor;
      ++report.smoothing_length_raised;
    }
    return true;
  }

  // Eq. 33: sum_i m_i (x_i - x) x (v_i - v), the angular momentum the merge loses; the same in
  // every frame, and so is the scale it is measured against, m h times a deck speed.
  bool keeps_angular_momentum(Merged& g) {
    double dL[3] = {0.0, 0.0, 0.0};
    for (std::size_t i : *g.set) {
      double r[3] = {0, 0, 0}, u[3] = {0, 0, 0};
      for (int c = 0; c < dim_; ++c) {
        r[c] = x_[i * dim_ + c] - g.x[c];
        u[c] = v_[i * dim_ + c] - g.v[c];
        g.spread += 0.5 * m_[i] * u[c] * u[c];
      }
      dL[0] += m_[i] * (r[1] * u[2] - r[2] * u[1]);
      dL[1] += m_[i] * (r[2] * u[0] - r[0] * u[2]);
      dL[2] += m_[i] * (r[0] * u[1] - r[1] * u[0]);
    }
    const double spin_speed = std::sqrt(dL[0] * dL[0] + dL[1] * dL[1] + dL[2] * dL[2]) / (g.m * g.h);
    if (spin_speed > options_.angular_momentum_tolerance) return false;
    report.max_angular_momentum_error = std::max(report.max_angular_momentum_error, spin_speed);
    return true;
  }

  // Level, group, id and family of merged particle j; refinement time and damage from its set.
  void write_identity(const Merged& g, std::size_t j, double* refined_at, double* damage) {
    std::int32_t level = p_.level[g.set->front()];
    double latest = -1.0;
    for (std::size_t i : *g.set) {
      level = std::min(level, p_.level[i]);
      if (refined_at) latest = std::max(latest, refined_at[i]);
      // Damage never heals: the merged particle is as damaged as its most damaged constituent.
      if (damage) damage[j] = std::max(damage[j], damage[i]);
    }
    if (refined_at) refined_at[j] = latest;
    p_.group[j] = p_.group[g.set->front()];
    p_.level[j] = level - 1;
    if (g.family) {
      p_.id[j] = g.family_id;
      p_.origin[j] = g.family->origin;
      p_.retired.erase(g.family_id);
      ++report.families_restored;
    } else {
      // A child merged outside its family: that family can never be restored.
      for (std::size_t i : *g.set) p_.retired.erase(p_.origin[i]);
    }
  }

  Particles& p_;
  const Kernel& kernel_;
  const MergeOptions& options_;
  const int dim_;
  const double *x_, *v_, *m_, *h_, *rho_;
};

}  // namespace

MergeReport merge_particles(Particles& p, const std::vector<std::vector<std::size_t>>& sets, const Kernel& kernel,
                            const MergeOptions& options) {
  if (sets.empty()) return {};
  Merger merger(p, kernel, options);
  std::vector<Merger::Merged> accepted;
  accepted.reserve(sets.size());
  for (const auto& set : sets) {
    Merger::Merged g;
    if (merger.accept(set, g)) accepted.push_back(g);
  }
  merger.write(accepted);
  return merger.report;
}

const Schema& coarsening_schema() {
  static const Schema s = [] {
    Schema s("framework", "Coarsening",
             "Adaptive coarsening (paper Sect. 3.2): particles the criteria mark are merged in sets the strategy "
             "chooses, each inside one group. Particles whose motion a condition imposes, and particles more damaged "
             "than max_damage, are never merged.");
    s.choice("combine", {"any", "all"}, "merge where any criterion asks, or only where all of them do").optional("any");
    add_groups_param(s, "that may be merged");
    s.integer("min_level", "no merge makes a particle of a lower level: -1 lets an original particle be merged once "
                           "(paper Table 1), 0 only gives back refined families")
        .optional("-1")
        .at_least(-20)
        .at_most(20);
    s.integer("min_steps_since_refinement", "children are not merged for this many steps after their split "
                                            "(paper Table 1: 5)")
        .optional("5")
        .at_least(0);
    s.real("angular_momentum_tolerance", dim::velocity,
           "eq. 33: refuse a merge that loses more angular momentum |dL| than m h times this speed (m, h: the merged "
           "particle's), i.e. a set spinning faster than this one smoothing length from its centre; the same in "
           "every frame")
        .optional("1e-3 m/s")
        .above(0);
    s.real("max_damage", dim::none,
           "particles more damaged than this are never merged (a crack stays a crack); 0 merges undamaged material "
           "only")
        .optional("0")
        .at_least(0)
        .at_most(1);
    s.real("newton_tolerance", dim::none, "relative tolerance on h of the Newton-Raphson solution of eq. 32")
        .optional("1e-6")
        .above(0)
        .below(1);
    s.integer("newton_iterations", "at most this many Newton-Raphson steps; a merge that does not converge is refused")
        .optional("20")
        .at_least(1);
    s.integer("every", "check the criteria every this many steps").optional("1").at_least(1);
    return s;
  }();
  return s;
}

namespace {

class Coarsening : public Module {
 public:
  Coarsening(const Params& params, std::vector<const CoarseningCriterion*> criteria, const CoarseningStrategy& strategy)
      : params_(params), criteria_(std::move(criteria)), strategy_(strategy), groups_(params.names("groups")) {
    all_ = params.string("combine") == "all";
    min_level_ = static_cast<int>(params.integer("min_level"));
    min_steps_ = params.integer("min_steps_since_refinement");
    every_ = params.integer("every");
    options_.angular_momentum_tolerance = params.real("angular_momentum_tolerance");
    max_damage_ = params.real("max_damage");
    options_.newton_tolerance = params.real("newton_tolerance");
    options_.newton_iterations = static_cast<int>(params.integer("newton_iterations"));
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::coarsening);
    // merge_particles() reaches these, and every other field, by name.
    for (const char* f : {"position", "velocity"}) d.updates<Vector>(f);
    for (const char* f : {"mass", "h"}) d.updates<Scalar>(f);
    refined_at_ = d.writes<Scalar>("refined_at_step");
    imposed_ = d.reads_if_present<Scalar>("imposed");
    damage_ = d.reads_if_present<Scalar>("damage");
  }

  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, params_.where("groups"));
    publish(sim, {});
  }

  void save_state(StateWriter& w, const Simulation&) const override {
    const MergeReport& t = totals_;
    w.write("counts", std::vector<std::int64_t>{static_cast<std::int64_t>(t.merges), static_cast<std::int64_t>(t.merged),
                                                static_cast<std::int64_t>(t.families_restored),
                                                static_cast<std::int64_t>(t.refused_angular_momentum),
                                                static_cast<std::int64_t>(t.refused_smoothing_length),
                                                static_cast<std::int64_t>(t.smoothing_length_raised)});
    w.write("energies", std::vector<double>{t.max_angular_momentum_error, t.kinetic_energy_change, t.velocity_spread_energy});
  }
  void restore_state(const StateReader& r, Simulation&) override {
    const auto c = r.integers("counts");
    const auto e = r.reals("energies");
    if (c.size() != 6 || e.size() != 3) throw RunError("checkpoint: the coarsening totals have the wrong size");
    MergeReport& t = totals_;
    t.merges = static_cast<std::size_t>(c[0]);
    t.merged = static_cast<std::size_t>(c[1]);
    t.families_restored = static_cast<std::size_t>(c[2]);
    t.refused_angular_momentum = static_cast<std::size_t>(c[3]);
    t.refused_smoothing_length = static_cast<std::size_t>(c[4]);
    t.smoothing_length_raised = static_cast<std::size_t>(c[5]);
    t.max_angular_momentum_error = e[0];
    t.kinetic_energy_change = e[1];
    t.velocity_spread_energy = e[2];
  }

  void run(Stage, Simulation& sim) override {
    if (sim.step % every_ != 0) {
      publish(sim, {});
      return;
    }
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    // The neighbour list is the one of this step's force evaluation unless refinement has just
    // changed the particle set.
    sim.neighbours.update(p);
    std::vector<char> eligible(n, all_ ? 1 : 0), wants(n);
    for (const CoarseningCriterion* c : criteria_) {
      std::fill(wants.begin(), wants.end(), 0);
      c->evaluate(sim, wants);
      for (std::size_t i = 0; i < n; ++i) eligible[i] = all_ ? (eligible[i] && wants[i]) : (eligible[i] || wants[i]);
    }
    const double* imposed = imposed_.in(p);
    const double* refined_at = refined_at_.in(p);
    const double* damage = damage_.in(p);
    for (std::size_t i = 0; i < n; ++i) {
      if (!eligible[i]) continue;
      // Made by refinement at any level (children of merged particles are level 0): origin is the parent.
      const bool child = p.origin[i] != p.id[i];
      const bool recent =
          refined_at && child && static_cast<double>(sim.step) - refined_at[i] < static_cast<double>(min_steps_);
      const bool failing = damage && !(damage[i] <= max_damage_);
      if (!groups_.contains(p.group[i]) || (imposed && imposed[i] != 0.0) || recent || failing ||
          p.level[i] - 1 < min_level_)
        eligible[i] = 0;
    }
    auto sets = strategy_.group(sim, eligible);
    check(p, sets, eligible);
    options_.step = sim.step;
    const MergeReport report = merge_particles(p, sets, *sim.kernel(), options_);
    if (report.merges > 0) store_in_cell_order(p, sim.neighbours);  // the merged next to their neighbours
    publish(sim, report);
  }

 private:
  // A strategy is a plugin: hold it to its contract rather than corrupt the particles.
  void check(const Particles& p, const std::vector<std::vector<std::size_t>>& sets,
             const std::vector<char>& eligible) const {
    std::vector<char> used(eligible.size(), 0);
    for (const auto& set : sets) {
      if (set.size() < 2) throw RunError("coarsening strategy returned a set of fewer than 2 particles");
      for (std::size_t i : set) {
        if (i >= eligible.size() || !eligible[i] || used[i])
          throw RunError("coarsening strategy returned particle index " + std::to_string(i) +
                         (i >= eligible.size() ? ", out of range" : !eligible[i] ? ", which may not be merged" : " twice"));
        if (p.group[i] != p.group[set.front()])
          throw RunError("coarsening strategy returned a set that spans the groups '" + group_name(p, set.front()) +
                         "' and '" + group_name(p, i) + "'; merges stay inside one group");
        used[i] = 1;
      }
    }
  }

  static std::string group_name(const Particles& p, std::size_t i) {
    const auto g = static_cast<std::size_t>(p.group[i]);
    return g < p.group_names().size() ? p.group_names()[g] : "#" + std::to_string(g);
  }

  void publish(Simulation& sim, const MergeReport& r) {
    totals_.merges += r.merges;
    totals_.refused_angular_momentum += r.refused_angular_momentum;
    totals_.refused_smoothing_length += r.refused_smoothing_length;
    totals_.smoothing_length_raised += r.smoothing_length_raised;
    totals_.families_restored += r.families_restored;
    totals_.kinetic_energy_change += r.kinetic_energy_change;
    totals_.velocity_spread_energy += r.velocity_spread_energy;
    sim.monitors["coarsening/merges"] = static_cast<double>(r.merges);
    sim.monitors["coarsening/merged_particles"] = static_cast<double>(r.merged);
    sim.monitors["coarsening/families_restored"] = static_cast<double>(r.families_restored);
    sim.monitors["coarsening/max_angular_momentum_error"] = r.max_angular_momentum_error;
    sim.monitors["coarsening/kinetic_energy_change_total"] = totals_.kinetic_energy_change;
    sim.monitors["coarsening/velocity_spread_energy_total"] = totals_.velocity_spread_energy;
    sim.monitors["coarsening/merges_total"] = static_cast<double>(totals_.merges);
    sim.monitors["coarsening/families_restored_total"] = static_cast<double>(totals_.families_restored);
    sim.monitors["coarsening/refused_angular_momentum_total"] = static_cast<double>(totals_.refused_angular_momentum);
    sim.monitors["coarsening/refused_smoothing_length_total"] = static_cast<double>(totals_.refused_smoothing_length);
    sim.monitors["coarsening/smoothing_length_raised_total"] = static_cast<double>(totals_.smoothing_length_raised);
  }

  const Params& params_;
  std::vector<const CoarseningCriterion*> criteria_;
  const CoarseningStrategy& strategy_;
  GroupSelection groups_;
  bool all_ = false;
  int min_level_ = -1;
  long long min_steps_ = 5, every_ = 1;
  double max_damage_ = 0.0;
  MergeOptions options_;
  MergeReport totals_;
  FieldWriter<Scalar> refined_at_;
  FieldReader<Scalar> imposed_, damage_;
};

}  // namespace

std::unique_ptr<Module> make_coarsening(const Params& params, std::vector<const CoarseningCriterion*> criteria,
                                        const CoarseningStrategy& strategy) {
  return std::make_unique<Coarsening>(params, std::move(criteria), strategy);
}

}  // namespace adaptsph
