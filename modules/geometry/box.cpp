// geometry/box: a rectangle (2D) or box (3D) filled with particles on a square or cubic lattice.
#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>

#include <cmath>

namespace adaptsph {
namespace {

class Box : public Module {
 public:
  explicit Box(const ModuleArgs& a)
      : name_(a.block_name),
        origin_(a.params.vector("origin")),
        size_(a.params.vector("size")),
        spacing_(a.params.real("spacing")),
        density_(a.params.real("density")),
        h_factor_(a.params.real("smoothing_length_factor")) {
    for (std::size_t d = 0; d < size_.size(); ++d) {
      double n = std::round(size_[d] / spacing_);
      if (n < 1 || n > 1e7)
        throw InputError(a.params.where("size"), "[" + a.block_path + "] 'size' component " + std::to_string(d + 1) +
                                                     " gives " + std::to_string(static_cast<long long>(n)) +
                                                     " lattice cells at this spacing; it must give between 1 and 1e7");
      count_.push_back(static_cast<long long>(n));
    }
    long long total = 1;
    for (auto c : count_) total *= c;
    if (total > 200'000'000)
      throw InputError(a.params.where("spacing"), "[" + a.block_path + "] the box would hold " + std::to_string(total) +
                                                      " particles; increase 'spacing'");
  }

  void declare(ModuleDeclaration& d) const override { d.initialises({"position", "mass", "h", "density"}); }

  void setup(Simulation& sim) override {
    Particles& p = sim.particles;
    const int dim = p.dimension();
    long long total = 1;
    for (auto c : count_) total *= c;
    std::size_t first = p.append(static_cast<std::size_t>(total));
    int group = p.group_index(name_);
    auto& x = p.field("position");
    auto& m = p.field("mass").data;
    auto& h = p.field("h").data;
    auto& rho = p.field("density").data;
    const double mass = density_ * std::pow(spacing_, dim);
    for (long long k = 0; k < total; ++k) {
      std::size_t i = first + static_cast<std::size_t>(k);
      long long rest = k;
      for (int d = 0; d < dim; ++d) {
        long long idx = rest % count_[d];
        rest /= count_[d];
        x.at(i)[d] = origin_[d] + (static_cast<double>(idx) + 0.5) * spacing_;  // cell centres
      }
      m[i] = mass;
      h[i] = h_factor_ * spacing_;
      rho[i] = density_;
      p.group[i] = group;
    }
  }

 private:
  std::string name_;
  std::vector<double> origin_, size_;
  double spacing_, density_, h_factor_;
  std::vector<long long> count_;
};

void register_geometry(Registrar& r) {
  Schema s("geometry", "box",
           "A rectangle (2D) or box (3D) of particles on a square/cubic lattice, one particle per cell centre. "
           "Its particles form a group named after the block.");
  s.vector("origin", dim::length, "lower corner of the box");
  s.vector("size", dim::length, "edge lengths of the box").above(0);
  s.real("spacing", dim::length, "lattice spacing (particle distance)").above(0);
  s.real("density", dim::density, "initial mass density; particle mass = density * spacing^dimension").above(0);
  s.real("smoothing_length_factor", dim::none, "smoothing length h = factor * spacing").optional("1.2").above(0);
  r.add<Box>(std::move(s));
}

}  // namespace
}  // namespace adaptsph

ADAPTSPH_PLUGIN(adaptsph::register_geometry)
