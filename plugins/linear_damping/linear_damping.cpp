// condition/linear_damping: a drag force per unit mass proportional to the velocity,
//   a += -c v,
// so that, acting alone, every particle's speed decays as v0 exp(-c t).
#include <adaptsph/groups.hpp>
#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>

namespace {

using namespace adaptsph;

class LinearDamping : public Module {
 public:
  // The parameters arrive validated and in SI units: `coefficient` is in 1/s and > 0.
  explicit LinearDamping(const ModuleArgs& a)
      : c_(a.params.real("coefficient")), groups_(a.params.names("groups")), where_(a.params.where("groups")) {}

  // Runs at the acceleration stage, after the framework has zeroed the acceleration. The handles
  // are how run() reaches the fields it declared.
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    velocity_ = d.reads<Vector>("velocity");
    acceleration_ = d.writes<Vector>("acceleration");
  }

  // The groups exist now: check the names the deck gave.
  void setup(Simulation& sim) override { groups_.resolve(sim.particles, where_); }

  void run(Stage, Simulation& sim) override {
    Particles& p = sim.particles;
    const double* v = velocity_.in(p);  // dim values per particle
    double* a = acceleration_.in(p);
    const int dim = p.dimension();
    const std::size_t n = p.size();
#pragma omp parallel for
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      for (int d = 0; d < dim; ++d) a[i * dim + d] -= c_ * v[i * dim + d];
    }
  }

  // Explicit integration of a' = -c a is stable for dt < 2/c; ask for well inside that.
  double stable_time_step(const Simulation&) const override { return 0.5 / c_; }

 private:
  double c_;
  GroupSelection groups_;
  SourceLocation where_;
  FieldReader<Vector> velocity_;
  FieldWriter<Vector> acceleration_;
};

void register_linear_damping(Registrar& r) {
  Schema s("condition", "linear_damping",
           "Linear (viscous) damping: adds -c v to the acceleration, so a free particle's speed decays as "
           "v0 exp(-c t).");
  s.real("coefficient", dim::frequency, "damping rate c, e.g. '2 1/s'").above(0);
  add_groups_param(s, "that are damped");
  r.add<LinearDamping>(std::move(s));
}

}  // namespace

ADAPTSPH_PLUGIN(register_linear_damping)
