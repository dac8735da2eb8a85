// integrator/leapfrog: kick-drift-kick leapfrog (velocity Verlet), symplectic and second order.
//   predict:     v += a dt/2;  x += v dt
//   (forces at the new positions)
//   integration: v += a dt/2
#include <adaptsph/plugin.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <limits>

namespace adaptsph {
namespace {

class Leapfrog : public Module {
 public:
  explicit Leapfrog(const ModuleArgs& a)
      : dt_(a.params.has("dt") ? a.params.real("dt") : std::numeric_limits<double>::infinity()) {}

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::predict);
    velocity_ = d.updates<Vector>("velocity");
    acceleration_ = d.reads<Vector>("acceleration");
    position_ = d.writes<Vector>("position");
    d.runs_at(Stage::integration);
    acceleration_ = d.reads<Vector>("acceleration");
    velocity_ = d.writes<Vector>("velocity");
  }

  double stable_time_step(const Simulation&) const override { return dt_; }

  void run(Stage stage, Simulation& sim) override {
    Particles& p = sim.particles;
    const std::size_t n = p.size() * p.dimension();
    double* x = position_.in(p);
    double* v = velocity_.in(p);
    const double* a = acceleration_.in(p);
    const double half = 0.5 * sim.dt;
    const double dt = sim.dt;
    if (stage == Stage::predict) {
#pragma omp parallel for if (n >= kMinParallelLoop)
      for (std::size_t k = 0; k < n; ++k) {
        v[k] += half * a[k];
        x[k] += dt * v[k];
      }
    } else {
#pragma omp parallel for if (n >= kMinParallelLoop)
      for (std::size_t k = 0; k < n; ++k) v[k] += half * a[k];
    }
  }

 private:
  double dt_;
  FieldWriter<Vector> position_, velocity_;
  FieldReader<Vector> acceleration_;
};

void register_integrators(Registrar& r) {
  Schema s("integrator", "leapfrog",
           "Kick-drift-kick leapfrog (velocity Verlet): symplectic, second order, one force evaluation per step.");
  s.real("dt", dim::time, "fixed time step; without it the step is the smallest the other modules allow")
      .optional()
      .above(0);
  r.add<Leapfrog>(std::move(s));
}

}  // namespace
}  // namespace adaptsph

ADAPTSPH_PLUGIN(adaptsph::register_integrators)
