#pragma once
// The adaptivity family: refinement patterns and criteria, coarsening criteria and strategies.
#include <adaptsph/registry.hpp>
#include <adaptsph/simulation.hpp>

#include <vector>

namespace adaptsph::adaptivity {

/// Each particle's coordination number: its neighbours inside its support, |x_i - x_j| < support h_i,
/// from the positions `x` and smoothing lengths `h` of sim.particles.
std::vector<int> coordination_numbers(const Simulation& sim, const double* x, const double* h);

/// A criterion that marks the particles inside a region, an expression of x, y, z and t that is
/// nonzero inside; the same for refinement and coarsening.
template <class Criterion, Stage stage>
class RegionCriterion : public Criterion {
 public:
  explicit RegionCriterion(const ModuleArgs& a) : region_(a.params.function("region")) {}
  void declare(ModuleDeclaration& d) override {
    d.runs_at(stage);
    x_ = d.reads<Vector>("position");
  }
  // Through the field handle: Particles::point looks the field up by name, per particle (3.7 % of
  // the 2D adaptive band's step).
  void evaluate(const Simulation& sim, std::vector<char>& wants) const override {
    const double* x = x_.in(sim.particles);
    const int D = sim.particles.dimension();
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      if (region_(point_at(x, D, i), sim.time) != 0.0) wants[i] = 1;
  }

 private:
  Expression region_;
  FieldReader<Vector> x_;
};

void register_patterns(Registrar& r);
void register_refinement_criteria(Registrar& r);
void register_coarsening(Registrar& r);

}  // namespace adaptsph::adaptivity
