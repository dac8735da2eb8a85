// condition/fixed and condition/prescribed_velocity: particles whose motion is imposed (grips,
// clamps, moving tools). They run at the predict and integration stages, before the integrator,
// so the integrator's kicks add nothing and the drift uses the imposed velocity.
#include "conditions.hpp"

#include <adaptsph/groups.hpp>
#include <adaptsph/simulation.hpp>

#include <algorithm>

namespace adaptsph::conditions {
namespace {

class ImposedMotion : public Module {
 public:
  explicit ImposedMotion(const ModuleArgs& a) : selection_(a.params), block_(a.block_path), errors_(a.params) {
    if (a.params.has("velocity")) velocity_ = a.params.vector_function("velocity");
  }

  void declare(ModuleDeclaration& d) override {
    imposed_ = d.initialises<Scalar>("imposed");
    for (Stage s : {Stage::predict, Stage::integration}) {
      d.runs_at(s);
      v_ = d.writes<Vector>("velocity");
      a_ = d.writes<Vector>("acceleration");
    }
    // publish(), after the integration
    x_ = d.reads<Vector>("position");
    m_ = d.reads<Scalar>("mass");
  }

  void setup(Simulation& sim) override {
    selection_.resolve(sim.particles);
    if (selection_.size() == 0)
      throw errors_.block_error("selects no particles; check 'groups' and 'region'");
    start_ = centre(sim.particles);
    // Adaptivity leaves imposed particles alone unless [Refinement] refine_imposed is set; then
    // their children, which copy this flag, stay selected too (ParticleSelection follows them).
    double* imposed = imposed_.in(sim.particles);
    for (std::size_t i : selection_.indices(sim.particles)) imposed[i] = 1.0;
    impose(sim, sim.time);
    publish(sim);
  }

  void run(Stage stage, Simulation& sim) override {
    if (stage == Stage::integration) publish(sim);
    // Half a step ahead for the drift, the end of the step for the final velocity.
    impose(sim, stage == Stage::predict ? sim.time + 0.5 * sim.dt : sim.time + sim.dt);
  }

 private:
  void impose(Simulation& sim, double t) {
    Particles& p = sim.particles;
    double* v = v_.in(p);
    double* a = a_.in(p);
    const int dim = p.dimension();
    // A velocity that depends on t only (a grip) is evaluated once, not once per particle.
    bool uniform = std::none_of(velocity_.components.begin(), velocity_.components.end(),
                                [](const Expression& e) { return e.uses_space(); });
    std::array<double, 3> vel{0.0, 0.0, 0.0};
    if (uniform && !velocity_.components.empty()) vel = velocity_({0.0, 0.0, 0.0}, t);
    const double* x = x_.in(p);
    for (std::size_t i : selection_.indices(p)) {
      if (!uniform) vel = velocity_(point_at(x, dim, i), t);
      for (int d = 0; d < dim; ++d) {
        v[i * dim + d] = vel[d];
        a[i * dim + d] = 0.0;
      }
    }
  }

  // The force the rest of the body exerts on the imposed particles (before it is cancelled) and
  // their mean displacement: a grip's force and elongation.
  void publish(Simulation& sim) {
    Particles& p = sim.particles;
    const int dim = p.dimension();
    const char* axis[] = {"x", "y", "z"};
    std::vector<double> force(dim, 0.0);
    const double* a = a_.in(p);
    const double* m = m_.in(p);
    for (std::size_t i : selection_.indices(p))
      for (int d = 0; d < dim; ++d) force[d] += m[i] * a[i * dim + d];
    const std::vector<double> now = centre(p);
    for (int d = 0; d < dim; ++d) {
      sim.monitors[block_ + "/force_" + axis[d]] = force[d];
      sim.monitors[block_ + "/displacement_" + axis[d]] = now[d] - start_[d];
    }
  }

  // The centre of mass of the selected particles: a split (the children's masses and offsets
  // balance about their parent) leaves it where it was.
  std::vector<double> centre(const Particles& p) {
    const int dim = p.dimension();
    const double* x = x_.in(p);
    const double* m = m_.in(p);
    std::vector<double> c(dim, 0.0);
    double mass = 0.0;
    for (std::size_t i : selection_.indices(p)) {
      mass += m[i];
      for (int d = 0; d < dim; ++d) c[d] += m[i] * x[i * dim + d];
    }
    for (double& v : c) v = mass > 0.0 ? v / mass : 0.0;
    return c;
  }

  ParticleSelection selection_;
  std::string block_;
  BlockErrors errors_;
  std::vector<double> start_;
  VectorExpression velocity_;
  FieldWriter<Scalar> imposed_;
  FieldWriter<Vector> v_, a_;
  FieldReader<Vector> x_;
  FieldReader<Scalar> m_;
};

}  // namespace

void register_motion(Registrar& r) {
  {
    Schema s("condition", "fixed", "Particles held at rest (a clamp, a fixed grip).");
    add_selection_params(s, "that are fixed");
    r.add<ImposedMotion>(std::move(s));
  }
  {
    Schema s("condition", "prescribed_velocity",
             "Particles moving with a prescribed velocity v(x, y, z, t) (a moving grip, a punch).");
    s.vector_function("velocity", dim::velocity, "one expression per component, e.g. '0, v0 * min(t / t_ramp, 1)'");
    add_selection_params(s, "that move so");
    r.add<ImposedMotion>(std::move(s));
  }
}

}  // namespace adaptsph::conditions
