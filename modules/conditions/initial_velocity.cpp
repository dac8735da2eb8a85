// condition/initial_velocity: sets the velocity at t = 0 from an expression of x, y, z.
#include "conditions.hpp"

#include <adaptsph/groups.hpp>
#include <adaptsph/simulation.hpp>

namespace adaptsph::conditions {
namespace {

class InitialVelocity : public Module {
 public:
  explicit InitialVelocity(const ModuleArgs& a)
      : v_(a.params.vector_function("velocity")), groups_(a.params.names("groups")), where_(a.params.where("groups")) {}

  void declare(ModuleDeclaration& d) override { velocity_ = d.initialises<Vector>("velocity"); }

  void setup(Simulation& sim) override {
    Particles& p = sim.particles;
    groups_.resolve(p, where_);
    double* v = velocity_.in(p);
    const int dim = p.dimension();
    for (std::size_t i = 0; i < p.size(); ++i) {  // serial: expressions are not thread-safe
      if (!groups_.contains(p.group[i])) continue;
      auto val = v_(p.point(i), sim.time);
      for (int d = 0; d < dim; ++d) v[i * dim + d] = val[d];
    }
  }

 private:
  VectorExpression v_;
  GroupSelection groups_;
  SourceLocation where_;
  FieldWriter<Vector> velocity_;
};

}  // namespace

void register_initial_velocity(Registrar& r) {
  Schema s("condition", "initial_velocity",
           "Initial velocity field v(x, y, z) at t = 0, e.g. the linear field of a tensile specimen.");
  s.vector_function("velocity", dim::velocity, "one expression per component, comma-separated: 'v0 * x / L, 0'");
  add_groups_param(s, "that get this velocity");
  r.add<InitialVelocity>(std::move(s));
}

}  // namespace adaptsph::conditions
