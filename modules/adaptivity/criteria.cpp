// refinement_criterion modules: which particles ask to be split (paper Sect. 3.1). The refinement
// driver combines them (any/all), restricts them to groups and applies the level and size limits.
#include "adaptivity.hpp"

#include <adaptsph/parallel.hpp>
#include <adaptsph/refinement.hpp>
#include <adaptsph/simulation.hpp>

#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace adaptsph::adaptivity {
namespace {

// Fewer neighbours inside the support than `threshold`: the particle is losing contact with the
// body (a neck, a crack tip), the situation that ends in numerical fracture.
class CoordinationNumber : public RefinementCriterion {
 public:
  explicit CoordinationNumber(const ModuleArgs& a) : threshold_(a.params.integer("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    x_ = d.reads<Vector>("position");
    h_ = d.reads<Scalar>("h");
    d.uses_neighbours();
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const std::vector<int> count = coordination_numbers(sim, x_.in(sim.particles), h_.in(sim.particles));
    for (std::size_t i = 0; i < count.size(); ++i)
      if (count[i] < threshold_) wants[i] = 1;
  }

 private:
  long long threshold_;
  FieldReader<Vector> x_;
  FieldReader<Scalar> h_;
};

// Fewer neighbours than a fraction of the particle's own reference count, the count it had when the
// criterion first saw it (at the start, or after the split or merge that made it): the
// coordination number "decreases" (paper Sect. 4.1) wherever the particle sits, at a free edge
// as inside, so one number serves a whole body.
class CoordinationNumberDrop : public RefinementCriterion {
 public:
  explicit CoordinationNumberDrop(const ModuleArgs& a) : fraction_(a.params.real("fraction")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    x_ = d.reads<Vector>("position");
    h_ = d.reads<Scalar>("h");
    d.uses_neighbours();
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const std::vector<int> count = coordination_numbers(sim, x_.in(sim.particles), h_.in(sim.particles));
    const auto& id = sim.particles.id;
    for (std::size_t i = 0; i < count.size(); ++i) {
      auto [it, first_seen] = reference_.try_emplace(id[i], count[i]);
      if (!first_seen && count[i] < fraction_ * it->second) wants[i] = 1;
    }
    // More references than particles: some ids have retired (split parents, merged children).
    // Forget them, so the map stays as large as the body and a parent's id that a family merge
    // gives back starts from the merged particle's own count.
    if (reference_.size() > id.size()) {
      const std::unordered_set<std::int64_t> alive(id.begin(), id.end());
      std::erase_if(reference_, [&](const auto& entry) { return !alive.contains(entry.first); });
    }
  }

 private:
  double fraction_;
  mutable std::unordered_map<std::int64_t, int> reference_;  // keyed by particle id
  FieldReader<Vector> x_;
  FieldReader<Scalar> h_;
};

class VonMisesAbove : public RefinementCriterion {
 public:
  explicit VonMisesAbove(const ModuleArgs& a) : threshold_(a.params.real("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    von_mises_ = d.reads<Scalar>("von_mises");
  }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const double* vm = von_mises_.in(sim.particles);
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      if (vm[i] > threshold_) wants[i] = 1;
  }

 private:
  double threshold_;
  FieldReader<Scalar> von_mises_;
};

// The field or component a criterion reads: its field is known from the name for the declaration,
// the component once the fields exist.
struct CriterionField {
  std::string name, field;
  FieldComponent resolved;
  FieldReader<AnyKind> values;  ///< the whole field, whatever its kind
  BlockErrors errors;

  explicit CriterionField(const ModuleArgs& a)
      : name(a.params.string("field")), field(component_field(name, a.dimension)), errors(a.params) {}
  void declare(ModuleDeclaration& d) { values = d.reads<AnyKind>(field); }
  void resolve(const Simulation& sim) {
    try {
      resolved = find_component(sim.particles, name);
    } catch (const std::invalid_argument& e) {
      throw errors.param_error("field", e.what());
    }
  }
  int stride(const Simulation& sim) const { return values.components(sim.particles); }
};

// A field above a threshold: the plastic strain where the material flows, the temperature. The
// threshold grows by `per_level` with each refinement level, so that children, which inherit the
// field, are split again only where it has grown further.
class FieldAbove : public RefinementCriterion {
 public:
  explicit FieldAbove(const ModuleArgs& a)
      : field_(a),
        threshold_(a.params.real("threshold")),
        per_level_(a.params.real("per_level")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    field_.declare(d);
  }
  void setup(Simulation& sim) override { field_.resolve(sim); }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const double* f = field_.values.in(sim.particles);
    const int stride = field_.stride(sim), offset = field_.resolved.component;
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      if (f[i * stride + offset] > threshold_ * std::pow(per_level_, sim.particles.level[i])) wants[i] = 1;
  }

 private:
  CriterionField field_;
  double threshold_, per_level_;
};

// |grad f| above a threshold, with the SPH gradient grad f_i = sum_j V_j (f_j - f_i) grad W_ij.
class GradientAbove : public RefinementCriterion {
 public:
  explicit GradientAbove(const ModuleArgs& a)
      : field_(a), threshold_(a.params.real("threshold")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    field_.declare(d);
    x_ = d.reads<Vector>("position");
    m_ = d.reads<Scalar>("mass");
    rho_ = d.reads<Scalar>("density");
    h_ = d.reads<Scalar>("h");
    d.uses_neighbours();
  }
  void setup(Simulation& sim) override { field_.resolve(sim); }
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const Particles& p = sim.particles;
    const int dim = p.dimension();
    const double* f = field_.values.in(p);
    const int stride = field_.stride(sim), offset = field_.resolved.component;
    const double* x = x_.in(p);
    const double* m = m_.in(p);
    const double* rho = rho_.in(p);
    const double* h = h_.in(p);
    const Kernel& kernel = *sim.kernel();
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      double g[3] = {0.0, 0.0, 0.0};
      const double fi = f[i * stride + offset];
      for (std::uint32_t j : sim.neighbours.of(i)) {
        double dx[3] = {0.0, 0.0, 0.0}, r2 = 0.0;
        for (int d = 0; d < dim; ++d) {
          dx[d] = x[i * dim + d] - x[j * dim + d];
          r2 += dx[d] * dx[d];
        }
        const double factor = m[j] / rho[j] * (f[j * stride + offset] - fi) * kernel.gradient_over_r(std::sqrt(r2), h[i]);
        for (int d = 0; d < dim; ++d) g[d] += factor * dx[d];
      }
      if (g[0] * g[0] + g[1] * g[1] + g[2] * g[2] > threshold_ * threshold_) wants[i] = 1;
    }
  }

 private:
  CriterionField field_;
  double threshold_;
  FieldReader<Vector> x_;
  FieldReader<Scalar> m_, rho_, h_;
};

}  // namespace

std::vector<int> coordination_numbers(const Simulation& sim, const double* x, const double* h) {
  const Particles& p = sim.particles;
  const int dim = p.dimension();
  const double support = sim.kernel()->support();
  const std::size_t n = p.size();
  std::vector<int> count(n, 0);
#pragma omp parallel for schedule(static) if (n >= kMinParallelLoop)
  for (std::size_t i = 0; i < n; ++i) {
    const double r_max2 = (support * h[i]) * (support * h[i]);
    int c = 0;
    for (std::uint32_t j : sim.neighbours.of(i)) {
      double r2 = 0.0;
      for (int d = 0; d < dim; ++d) r2 += (x[i * dim + d] - x[j * dim + d]) * (x[i * dim + d] - x[j * dim + d]);
      c += r2 < r_max2;
    }
    count[i] = c;
  }
  return count;
}

void register_refinement_criteria(Registrar& r) {
  {
    Schema s("refinement_criterion", "coordination_number",
             "Refine particles with fewer than `threshold` neighbours inside their support (|x_i - x_j| < support "
             "h_i): the criterion that prevents numerical fracture in a neck (paper Sect. 4.1).");
    s.integer("threshold", "refine below this many neighbours (inside a square lattice with support 3 dx a particle has "
                           "24, inside a cubic one 92)")
        .at_least(1);
    r.add<CoordinationNumber>(std::move(s));
  }
  {
    Schema s("refinement_criterion", "coordination_number_drop",
             "Refine particles whose coordination number (neighbours inside the support) has fallen below `fraction` "
             "of their own reference count, the count when the criterion first saw them: at the start, or after the "
             "split or merge that made them. Unlike a fixed threshold it treats free edges and the interior alike.");
    s.real("fraction", dim::none, "refine below this fraction of the reference count, e.g. 0.9").above(0).at_most(1);
    r.add<CoordinationNumberDrop>(std::move(s));
  }
  {
    Schema s("refinement_criterion", "von_mises", "Refine particles whose von Mises stress exceeds `threshold`.");
    s.real("threshold", dim::pressure, "von Mises stress above which a particle is refined").above(0);
    r.add<VonMisesAbove>(std::move(s));
  }
  {
    Schema s("refinement_criterion", "region",
             "Refine particles inside a region, an expression of x, y, z and t that is nonzero inside: a plane "
             "the body moves through ('x > 0.1'), a moving half-space ('x > x0 + v * t'), a ball.");
    s.function("region", dim::none, "nonzero inside, e.g. 'x > 0.05' or '(x-a)^2 + y^2 < r^2'");
    r.add<RegionCriterion<RefinementCriterion, Stage::refinement>>(std::move(s));
  }
  {
    Schema s("refinement_criterion", "gradient",
             "Refine particles where the SPH gradient of a field, sum_j m_j/rho_j (f_j - f_i) grad W_ij, has a "
             "magnitude above `threshold`.");
    s.string("field", "a scalar field ('von_mises', 'plastic_strain', 'density') or a component ('velocity_x')");
    s.real("threshold", dim::none, "gradient magnitude, in SI units of the field per metre (Pa/m for a stress)")
        .above(0);
    r.add<GradientAbove>(std::move(s));
  }
  {
    Schema s("refinement_criterion", "field_above",
             "Refine particles where a scalar field or a component exceeds `threshold`: 'plastic_strain' where the "
             "material flows (a neck before it can come apart), 'temperature', 'damage'.");
    s.string("field", "a scalar field ('plastic_strain', 'temperature', 'damage') or a component ('velocity_x')");
    s.real("threshold", dim::none, "in SI units of the field, for particles of level 0");
    s.real("per_level", dim::none,
           "factor on the threshold per refinement level: a child of level k is split again above threshold * "
           "per_level^k (with max_level > 1)")
        .optional("1")
        .above(0);
    r.add<FieldAbove>(std::move(s));
  }
}

}  // namespace adaptsph::adaptivity
