// condition/gravity: a uniform body force per unit mass, added to the acceleration each step.
#include "conditions.hpp"

#include <adaptsph/groups.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

namespace adaptsph::conditions {
namespace {

class Gravity : public Module {
 public:
  explicit Gravity(const ModuleArgs& a)
      : g_(a.params.vector("acceleration")), groups_(a.params.names("groups")), where_(a.params.where("groups")) {}

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    acceleration_ = d.writes<Vector>("acceleration");
  }
  void setup(Simulation& sim) override { groups_.resolve(sim.particles, where_); }
  void run(Stage, Simulation& sim) override {
    Particles& p = sim.particles;
    double* a = acceleration_.in(p);
    const int dim = p.dimension();
    const std::size_t n = p.size();
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups_.contains(p.group[i])) continue;
      for (int d = 0; d < dim; ++d) a[i * dim + d] += g_[d];
    }
  }

 private:
  std::vector<double> g_;
  GroupSelection groups_;
  SourceLocation where_;
  FieldWriter<Vector> acceleration_;
};

}  // namespace

void register_gravity(Registrar& r) {
  Schema s("condition", "gravity", "Uniform gravitational acceleration g (the body force of eq. 1).");
  s.vector("acceleration", dim::acceleration, "the acceleration vector g, e.g. '0 -9.81 m/s^2'");
  add_groups_param(s, "that feel gravity");
  r.add<Gravity>(std::move(s));
}

}  // namespace adaptsph::conditions
