// condition/damping: mass-proportional (viscous) damping, a drag per unit mass a += -c v, the
// material damping an explicit dynamic code offers for structures that would otherwise ring for
// ever (a clamped plate after an impact). For a vibration mode of angular frequency omega it is a
// damping ratio zeta = c / (2 omega); a rigid translation is damped too, so it suits bodies held
// in place. The work it takes out is published, so an energy balance can account for it.
#include "conditions.hpp"

#include <adaptsph/groups.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

namespace adaptsph::conditions {
namespace {

class Damping : public Module {
 public:
  explicit Damping(const ModuleArgs& a)
      : c_(a.params.real("coefficient")), block_(a.block_path), groups_(a.params.names("groups")),
        where_(a.params.where("groups")) {}

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    velocity_ = d.reads<Vector>("velocity");
    mass_ = d.reads<Scalar>("mass");
    acceleration_ = d.writes<Vector>("acceleration");
  }
  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, where_);
    publish(sim);
  }
  void save_state(StateWriter& w, const Simulation&) const override { w.write("dissipated_energy", dissipated_); }
  void restore_state(const StateReader& r, Simulation&) override { dissipated_ = r.real("dissipated_energy"); }

  void run(Stage, Simulation& sim) override {
    Particles& p = sim.particles;
    const double* v = velocity_.in(p);
    const double* m = mass_.in(p);
    double* a = acceleration_.in(p);
    const int dim = p.dimension();
    const std::size_t n = p.size();
    double power = 0.0;  // sum of m c |v|^2, the rate at which the drag takes energy out
#pragma omp parallel for reduction(+ : power) if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      double v2 = 0.0;
      for (int d = 0; d < dim; ++d) {
        a[i * dim + d] -= c_ * v[i * dim + d];
        v2 += v[i * dim + d] * v[i * dim + d];
      }
      power += m[i] * c_ * v2;
    }
    dissipated_ += power * sim.dt;
    publish(sim);
  }

  // The drag alone, v' = -c v, is stable in an explicit step for dt < 2 / c; ask for well inside it.
  double stable_time_step(const Simulation&) const override { return 0.5 / c_; }

 private:
  void publish(Simulation& sim) const { sim.monitors[block_ + "/dissipated_energy"] = dissipated_; }

  double c_;
  std::string block_;
  GroupSelection groups_;
  SourceLocation where_;
  double dissipated_ = 0.0;
  FieldReader<Vector> velocity_;
  FieldReader<Scalar> mass_;
  FieldWriter<Vector> acceleration_;
};

}  // namespace

void register_damping(Registrar& r) {
  Schema s("condition", "damping",
           "Mass-proportional (viscous) damping: adds -c v to the acceleration, a damping ratio c / (2 omega) for a "
           "vibration mode of angular frequency omega. Damps rigid motion too, so use it on held bodies. Publishes "
           "<block>/dissipated_energy, the work it has taken out. Limits the step to 0.5 / c.");
  s.real("coefficient", dim::frequency, "damping coefficient c, e.g. '800 1/s' (zeta = 0.1 at omega = 4000 rad/s)").above(0);
  add_groups_param(s, "that are damped");
  r.add<Damping>(std::move(s));
}

}  // namespace adaptsph::conditions
