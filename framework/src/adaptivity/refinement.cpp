#include "refinement_driver.hpp"

#include <adaptsph/dimension.hpp>
#include <adaptsph/groups.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace adaptsph {

RefinementCriterion::~RefinementCriterion() = default;

std::size_t split_particles(Particles& p, const std::vector<std::size_t>& parents, const SplitPattern& pattern,
                            const Kernel& kernel, const NeighbourList& neighbours, const SplitOptions& options) {
  if (parents.empty()) return 0;
  const int dim = p.dimension();
  const std::size_t n_old = p.size(), per_parent = pattern.offsets.size(), n_new = parents.size() * per_parent;
  if (neighbours.particle_count() != n_old)
    throw std::logic_error("split_particles: the neighbour list does not match the particles");
  const bool has_density = p.has_field("density");
  const bool interpolate_velocity = options.velocity == ChildVelocity::interpolate;

  // The fields reconstructed linearly (ChildStress::linear): the elastic state, which the strain
  // history wrote and which unloading must take back at each child's own position.
  std::vector<std::string> linear_names;
  if (options.stress == ChildStress::linear && has_density) {
    linear_names.push_back("density");
    for (const char* name : {"stress", "intact_stress"})
      if (p.has_field(name)) linear_names.push_back(name);
  }
  std::vector<const FieldArray*> linear;
  for (const std::string& name : linear_names) linear.push_back(&p.field(name));
  std::size_t width = 0;  // components of all linear fields together
  for (const FieldArray* f : linear) width += static_cast<std::size_t>(f->components);

  // Child positions, densities, the linear fields and (optionally) velocities are computed before
  // anything moves, from the parents' neighbourhoods as they are.
  const double* x = p.field("position").data.data();
  const double* v = p.field("velocity").data.data();
  const double* m = p.field("mass").data.data();
  const double* h = p.field("h").data.data();
  const double* rho = has_density ? p.field("density").data.data() : nullptr;
  std::vector<double> child_x(n_new * dim), child_rho(has_density ? n_new : 0), child_v(interpolate_velocity ? n_new * dim : 0);
  std::vector<double> child_linear(n_new * width);
  std::vector<char> reconstructed(parents.size(), 0);
  const std::size_t n_parents = parents.size();
#pragma omp parallel for schedule(static) if (n_parents * per_parent >= kMinParallelLoop)
  for (std::size_t k = 0; k < n_parents; ++k) {
    const std::size_t a = parents[k];
    auto nb = neighbours.of(a);
    // Gradients of the linear fields at the parent, corrected as the velocity gradient is
    // (Bonet & Lok): grad f = G M^-1 with G = sum_j V_j (f_j - f_a) (x) grad W and
    // M = sum_j V_j (x_j - x_a) (x) grad W, so a linear field gives its own gradient.
    Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(width), dim);
    if (width > 0) {
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dim, dim);
      for (std::uint32_t j : nb) {
        if (p.group[j] != p.group[a]) continue;  // the parent's own material
        double dx[3] = {0.0, 0.0, 0.0};
        for (int d = 0; d < dim; ++d) dx[d] = x[a * dim + d] - x[j * dim + d];
        const double F = kernel.gradient_over_r(std::sqrt(squared_distance(x + a * dim, x + j * dim, dim)), 0.5 * (h[a] + h[j]));
        if (F == 0.0) continue;
        const double w = m[j] / rho[j] * F;
        Eigen::Index row = 0;
        for (const FieldArray* f : linear)
          for (int c = 0; c < f->components; ++c, ++row) {
            const double df = f->data[j * f->components + c] - f->data[a * f->components + c];
            for (int b = 0; b < dim; ++b) gradient(row, b) += w * df * dx[b];
          }
        for (int r = 0; r < dim; ++r)
          for (int b = 0; b < dim; ++b) M(r, b) -= w * dx[r] * dx[b];
      }
      // The continuity module's test: too few neighbours for M to span every direction.
      if (std::fabs(M.determinant()) > 1e-3 * std::pow(M.norm() / std::sqrt(double(dim)), dim)) {
        gradient = (gradient * M.inverse()).eval();
        reconstructed[k] = 1;
      }
    }
    for (std::size_t c = 0; c < per_parent; ++c) {
      const std::size_t out = k * per_parent + c;
      double* xc = &child_x[out * dim];
      for (int d = 0; d < dim; ++d) xc[d] = x[a * dim + d] + h[a] * pattern.offsets[c][d];
      if (reconstructed[k]) {
        std::size_t row = 0;
        for (const FieldArray* f : linear)
          for (int cc = 0; cc < f->components; ++cc, ++row) {
            double value = f->data[a * f->components + cc];
            for (int d = 0; d < dim; ++d) value += gradient(static_cast<Eigen::Index>(row), d) * h[a] * pattern.offsets[c][d];
            child_linear[out * width + row] = value;
          }
        // A density gradient steep enough to give a child no positive density is no linear field.
        if (!(child_linear[out * width] > 0.0)) reconstructed[k] = 0;
      }
    }
    // The kernel-weighted density and velocity at each child, where they are used: a reconstructed
    // density replaces this one (the sums were a third of the split's time in 3D).
    const bool density_needed = has_density && !reconstructed[k];
    if (!density_needed && !interpolate_velocity) continue;
    for (std::size_t c = 0; c < per_parent; ++c) {
      const std::size_t out = k * per_parent + c;
      const double* xc = &child_x[out * dim];
      double mass_sum = 0.0, volume_sum = 0.0, mv[3] = {0.0, 0.0, 0.0};
      // Only the parent's own group, so its material: at an interface densities must not blend.
      auto add = [&](std::size_t j) {
        if (p.group[j] != p.group[a]) return;
        double w = kernel.value(std::sqrt(squared_distance(xc, x + j * dim, dim)), h[j]);
        if (w == 0.0) return;
        double vol = rho ? m[j] / rho[j] : 1.0;
        mass_sum += m[j] * w;
        volume_sum += vol * w;
        for (int d = 0; d < dim; ++d) mv[d] += vol * w * v[j * dim + d];
      };
      add(a);
      for (std::uint32_t j : nb) add(j);
      // The child lies inside its parent's support, so volume_sum > 0.
      if (has_density) child_rho[out] = mass_sum / volume_sum;
      if (interpolate_velocity)
        for (int d = 0; d < dim; ++d) child_v[out * dim + d] = mv[d] / volume_sum;
    }
  }

  const std::size_t first = p.append(n_new);
  for (const std::string& name : p.field_names()) {
    FieldArray& f = p.field(name);
    const int nc = f.components;
    for (std::size_t k = 0; k < parents.size(); ++k)
      for (std::size_t c = 0; c < per_parent; ++c)
        std::copy_n(f.data.data() + parents[k] * nc, nc, f.data.data() + (first + k * per_parent + c) * nc);
  }
  double* px = p.field("position").data.data();
  double* pv = p.field("velocity").data.data();
  double* pm = p.field("mass").data.data();
  double* ph = p.field("h").data.data();
  double* prho = has_density ? p.field("density").data.data() : nullptr;
  double* refined_at = p.has_field("refined_at_step") ? p.field("refined_at_step").data.data() : nullptr;
  std::vector<char> remove(p.size(), 0);
  for (std::size_t k = 0; k < parents.size(); ++k) {
    const std::size_t a = parents[k];
    for (std::size_t c = 0; c < per_parent; ++c) {
      const std::size_t out = k * per_parent + c, i = first + out;
      std::copy_n(&child_x[out * dim], dim, px + i * dim);
      if (interpolate_velocity) std::copy_n(&child_v[out * dim], dim, pv + i * dim);
      pm[i] = pattern.lambda[c] * pm[a];
      ph[i] = pattern.alpha * ph[a];
      if (prho) prho[i] = child_rho[out];
      if (reconstructed[k]) {  // after the density above, which it replaces
        std::size_t row = 0;
        for (const std::string& name : linear_names) {
          FieldArray& f = p.field(name);
          for (int c2 = 0; c2 < f.components; ++c2, ++row) f.data[i * f.components + c2] = child_linear[out * width + row];
        }
      }
      if (refined_at) refined_at[i] = static_cast<double>(options.step);
      p.level[i] = p.level[a] + 1;
      p.origin[i] = p.id[a];
      p.group[i] = p.group[a];
    }
    p.retired[p.id[a]] = {p.origin[a], ph[a], static_cast<std::int32_t>(per_parent)};
    remove[a] = 1;
  }
  p.remove(remove);
  return n_new;
}

const Schema& refinement_schema() {
  static const Schema s = [] {
    Schema s("framework", "Refinement",
             "Adaptive refinement (paper Sect. 3.1): particles the criteria mark are split by the pattern. "
             "Particles whose motion a condition imposes are not refined unless refine_imposed is set.");
    s.choice("combine", {"any", "all"}, "refine where any criterion asks, or only where all of them do")
        .optional("any");
    add_groups_param(s, "that may be refined");
    s.integer("max_level", "how many times a particle may be split (paper Table 1: 1)").optional("1").at_least(1).at_most(20);
    s.real("min_smoothing_length", dim::length, "no child gets a smaller h than this").optional("0").at_least(0);
    s.real("min_mass", dim::mass, "no child gets a smaller mass than this").optional("0").at_least(0);
    s.integer("every", "check the criteria every this many steps").optional("1").at_least(1);
    s.boolean("refine_imposed",
              "also split particles whose motion a condition imposes (a clamp, a grip) when the criteria mark them: "
              "their children keep the condition; a refined body then meets its support at its own resolution")
        .optional("false");
    s.choice("child_velocity", {"copy", "interpolate"},
             "copy the parent's velocity (conserves momentum, angular momentum and kinetic energy exactly; the "
             "paper's choice) or interpolate it at each child's position (does not conserve them)")
        .optional("copy");
    s.choice("child_stress", {"linear", "copy"},
             "how children get the parent's stress and density: reconstructed linearly at each child's position "
             "from the parent's neighbourhood (exact for a linear field; the family's mean is the parent's) or "
             "copied (stress) and Shepard-interpolated (density); a copy leaves a loaded, bent body with an "
             "eigenstrain it keeps after unloading")
        .optional("linear");
    return s;
  }();
  return s;
}

namespace {

class Refinement : public Module {
 public:
  // The pattern is computed here, at plan time, so `adaptsph check` reports a pattern the kernel
  // cannot do (negative masses, a dispersion beyond the support).
  Refinement(const Params& params, std::vector<const RefinementCriterion*> criteria,
             const RefinementPatternModule& pattern, const KernelModule& kernel, const std::string& kernel_name,
             int dimension)
      : params_(params), criteria_(std::move(criteria)), groups_(params.names("groups")),
        pattern_(&pattern.pattern(kernel, kernel_name, dimension)) {
    all_ = params.string("combine") == "all";
    max_level_ = static_cast<int>(params.integer("max_level"));
    min_h_ = params.real("min_smoothing_length");
    min_mass_ = params.real("min_mass");
    every_ = params.integer("every");
    refine_imposed_ = params.boolean("refine_imposed");
    options_.velocity = params.string("child_velocity") == "copy" ? ChildVelocity::copy : ChildVelocity::interpolate;
    options_.stress = params.string("child_stress") == "linear" ? ChildStress::linear : ChildStress::copy;
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::refinement);
    // split_particles() reaches these, and every other field, by name.
    d.updates<Vector>("position");
    velocity_ = d.updates<Vector>("velocity");
    mass_ = d.updates<Scalar>("mass");
    h_ = d.updates<Scalar>("h");
    d.writes<Scalar>("refined_at_step");
    imposed_ = d.reads_if_present<Scalar>("imposed");
  }

  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, params_.where("groups"));
    sim.log() << "Refinement: " << pattern_->description << ", " << pattern_->offsets.size()
              << " children, density disturbance E = " << pattern_->disturbance << " m^2/h^" << sim.dimension()
              << '\n';
    publish(sim, 0);
  }

  void save_state(StateWriter& w, const Simulation&) const override {
    w.write("children_total", static_cast<std::int64_t>(total_children_));
    w.write("kinetic_energy_change_total", kinetic_energy_change_);
  }
  void restore_state(const StateReader& r, Simulation&) override {
    total_children_ = static_cast<std::size_t>(r.integer("children_total"));
    kinetic_energy_change_ = r.real("kinetic_energy_change_total");
  }

  void run(Stage, Simulation& sim) override {
    if (sim.step % every_ != 0) {
      publish(sim, 0);
      return;
    }
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    std::vector<char> combined(n, all_ ? 1 : 0), wants(n);
    for (const RefinementCriterion* c : criteria_) {
      std::fill(wants.begin(), wants.end(), 0);
      c->evaluate(sim, wants);
      for (std::size_t i = 0; i < n; ++i) combined[i] = all_ ? (combined[i] && wants[i]) : (combined[i] || wants[i]);
    }
    const double* m = mass_.in(p);
    const double* h = h_.in(p);
    const double* imposed = imposed_.in(p);
    const double min_lambda = *std::min_element(pattern_->lambda.begin(), pattern_->lambda.end());
    std::vector<std::size_t> parents;
    for (std::size_t i = 0; i < n; ++i) {
      if (!combined[i] || !groups_.contains(p.group[i]) || (!refine_imposed_ && imposed && imposed[i] != 0.0)) continue;
      if (p.level[i] >= max_level_ || pattern_->alpha * h[i] < min_h_ || min_lambda * m[i] < min_mass_) continue;
      parents.push_back(i);
    }
    // What the split does to the kinetic energy, measured: zero with copied velocities.
    const double before = kinetic_energy(p, parents);
    const std::size_t made = split_particles(p, parents, *pattern_, *sim.kernel(), sim.neighbours,
                                             {options_.velocity, sim.step, options_.stress});
    std::vector<std::size_t> children(made);
    for (std::size_t k = 0; k < made; ++k) children[k] = p.size() - made + k;  // appended last, kept last
    kinetic_energy_change_ += kinetic_energy(p, children) - before;
    if (made > 0) store_in_cell_order(p, sim.neighbours);  // the children next to their neighbours
    publish(sim, made);
  }

 private:
  double kinetic_energy(const Particles& p, const std::vector<std::size_t>& which) const {
    const int dim = p.dimension();
    const double* v = velocity_.in(p);
    const double* m = mass_.in(p);
    double e = 0.0;
    for (std::size_t i : which)
      for (int c = 0; c < dim; ++c) e += 0.5 * m[i] * v[i * dim + c] * v[i * dim + c];
    return e;
  }

  void publish(Simulation& sim, std::size_t children) {
    sim.monitors["refinement/children"] = static_cast<double>(children);
    if (children) total_children_ += children;
    sim.monitors["refinement/children_total"] = static_cast<double>(total_children_);
    sim.monitors["refinement/kinetic_energy_change_total"] = kinetic_energy_change_;
  }

  const Params& params_;
  std::vector<const RefinementCriterion*> criteria_;
  GroupSelection groups_;
  const SplitPattern* pattern_;
  bool all_ = false, refine_imposed_ = false;
  int max_level_ = 1;
  double min_h_ = 0.0, min_mass_ = 0.0;
  long long every_ = 1;
  SplitOptions options_;
  std::size_t total_children_ = 0;
  double kinetic_energy_change_ = 0.0;
  FieldWriter<Vector> velocity_;
  FieldWriter<Scalar> mass_, h_;
  FieldReader<Scalar> imposed_;
};

}  // namespace

std::unique_ptr<Module> make_refinement(const Params& params, std::vector<const RefinementCriterion*> criteria,
                                        const RefinementPatternModule& pattern, const KernelModule& kernel,
                                        const std::string& kernel_name, int dimension) {
  return std::make_unique<Refinement>(params, std::move(criteria), pattern, kernel, kernel_name, dimension);
}

}  // namespace adaptsph
