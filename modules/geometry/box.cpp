// geometry/box: a rectangle (2D) or box (3D) filled with particles on a square/cubic or a
// hexagonal (2D) / face-centred cubic (3D) lattice, optionally with a region removed (holes,
// notches).
#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

namespace adaptsph {

void register_region_group(Registrar& r);  // region_group.cpp

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

class Box : public Module {
 public:
  explicit Box(const ModuleArgs& a)
      : name_(a.block_name),
        path_(a.block_path),
        origin_(a.params.vector("origin")),
        size_(a.params.vector("size")),
        spacing_(a.params.real("spacing")),
        density_(a.params.real("density")),
        h_factor_(a.params.real("smoothing_length_factor")),
        hexagonal_(a.params.string("packing") == "hexagonal"),
        dim_(static_cast<int>(size_.size())) {
    // Distance between lattice planes along each axis. Square/cubic: the spacing. Hexagonal:
    // rows of particles `spacing` apart along x, rows spacing*sqrt(3)/2 apart along y, and in 3D
    // close-packed layers spacing*sqrt(2/3) apart along z, stacked ABC (face-centred cubic).
    for (int d = 0; d < dim_; ++d) {
      double step = spacing_;
      if (hexagonal_ && d == 1) step = spacing_ * std::sqrt(3.0) / 2.0;
      if (hexagonal_ && d == 2) step = spacing_ * std::sqrt(2.0 / 3.0);
      step_[d] = step;
      double n = std::round(size_[d] / step);
      if (n < 1 || n > 1e7)
        throw InputError(a.params.where("size"), "[" + a.block_path + "] 'size' component " + std::to_string(d + 1) +
                                                     " gives " + std::to_string(static_cast<long long>(n)) +
                                                     " lattice " + (hexagonal_ && d > 0 ? "rows" : "cells") +
                                                     " at this spacing; it must give between 1 and 1e7");
      count_.push_back(static_cast<long long>(n));
    }
    long long total = 1;
    for (auto c : count_) total *= c;
    if (total > 200'000'000)
      throw InputError(a.params.where("spacing"), "[" + a.block_path + "] the box would hold " + std::to_string(total) +
                                                      " particles; increase 'spacing'");
    total_ = total;

    if (a.params.has("remove")) {
      remove_.emplace(a.params.function("remove"));
      const SourceLocation& where = a.params.where("remove");
      if (remove_->uses_time())
        throw InputError(where, "[" + a.block_path + "] 'remove' is evaluated once, before the run; it cannot use t");
      // Evaluated here, so `adaptsph check` already reports a region that removes everything.
      keep_.assign(static_cast<std::size_t>(total_), 1);
      for (long long k = 0; k < total_; ++k) {
        std::array<double, 3> x = position(k);
        double r = (*remove_)(x, 0.0);
        if (!std::isfinite(r))
          throw InputError(where, "[" + a.block_path + "] 'remove' is not a finite number at x = " + number(x[0]) +
                                      ", y = " + number(x[1]) + (dim_ == 3 ? ", z = " + number(x[2]) : "") + " m");
        if (r != 0.0) keep_[static_cast<std::size_t>(k)] = 0;
      }
      for (char c : keep_) kept_ += c;
      if (kept_ == 0)
        throw InputError(where, "[" + a.block_path + "] 'remove' removes every one of the " + std::to_string(total_) +
                                    " particles of the box",
                         {"the region is where the expression is nonzero; check the comparison's direction and its "
                          "units (x, y, z are in m)"});
    } else {
      kept_ = total_;
    }
  }

  void declare(ModuleDeclaration& d) override {
    position_ = d.initialises<Vector>("position");
    mass_ = d.initialises<Scalar>("mass");
    h_ = d.initialises<Scalar>("h");
    density_field_ = d.initialises<Scalar>("density");
  }

  void setup(Simulation& sim) override {
    Particles& p = sim.particles;
    // The counts are rounded to whole cells (rows, layers); say so when the body differs from 'size'.
    for (int d = 0; d < dim_; ++d) {
      double filled = static_cast<double>(count_[d]) * step_[d];
      if (std::fabs(filled - size_[d]) > 1e-9 * size_[d])
        sim.log() << "geometry/box [" << path_ << "]: 'size' component " << d + 1 << " is " << number(size_[d])
                  << " m; the lattice fills " << number(filled) << " m (" << count_[d] << " x " << number(step_[d])
                  << " m)\n";
    }
    if (remove_)
      sim.log() << "geometry/box [" << path_ << "]: 'remove' took out " << total_ - kept_ << " of " << total_
                << " particles\n";

    std::size_t first = p.append(static_cast<std::size_t>(kept_));
    int group = p.group_index(name_);
    double* x = position_.in(p);
    double* m = mass_.in(p);
    double* h = h_.in(p);
    double* rho = density_field_.in(p);
    const std::size_t stride = static_cast<std::size_t>(p.dimension());
    double cell = 1.0;  // volume (area in 2D) per particle
    for (int d = 0; d < dim_; ++d) cell *= step_[d];
    const double mass = density_ * cell;
    std::size_t i = first;
    for (long long k = 0; k < total_; ++k) {
      if (!keep_.empty() && !keep_[static_cast<std::size_t>(k)]) continue;
      std::array<double, 3> q = position(k);
      for (int d = 0; d < dim_; ++d) x[i * stride + d] = q[d];
      m[i] = mass;
      h[i] = h_factor_ * spacing_;
      rho[i] = density_;
      p.group[i] = group;
      ++i;
    }
    keep_.clear();
    keep_.shrink_to_fit();
  }

 private:
  // Position of lattice site k (x index fastest, then y, then z).
  std::array<double, 3> position(long long k) const {
    long long idx[3] = {0, 0, 0};
    long long rest = k;
    for (int d = 0; d < dim_; ++d) {
      idx[d] = rest % count_[d];
      rest /= count_[d];
    }
    std::array<double, 3> x{0.0, 0.0, 0.0};
    if (!hexagonal_) {
      for (int d = 0; d < dim_; ++d) x[d] = origin_[d] + (static_cast<double>(idx[d]) + 0.5) * spacing_;  // cell centres
      return x;
    }
    // Hexagonal layer: odd rows shifted by half a spacing (x offsets 1/4 and 3/4 of a spacing, so
    // the body is symmetric). 3D: layer B is layer A shifted by (s/2, s*sqrt(3)/6), layer C by
    // twice that (ABC stacking = fcc); the x shift is taken modulo s, the y shifts are centred.
    long long layer = dim_ == 3 ? idx[2] % 3 : 0;
    double fx = 0.5 * static_cast<double>(idx[1] % 2) + (layer == 1 ? 0.5 : 0.0);
    if (fx >= 1.0) fx -= 1.0;
    x[0] = origin_[0] + (static_cast<double>(idx[0]) + 0.25 + fx) * spacing_;
    // Layers A, B, C: y offsets -1/3, 0, +1/3 of a row distance (3D only).
    double fy = dim_ == 3 ? static_cast<double>(layer - 1) / 3.0 : 0.0;
    x[1] = origin_[1] + (static_cast<double>(idx[1]) + 0.5 + fy) * step_[1];
    if (dim_ == 3) x[2] = origin_[2] + (static_cast<double>(idx[2]) + 0.5) * step_[2];
    return x;
  }

  std::string name_, path_;
  std::vector<double> origin_, size_;
  double spacing_, density_, h_factor_;
  bool hexagonal_;
  int dim_;
  std::array<double, 3> step_{0.0, 0.0, 0.0};
  std::vector<long long> count_;
  long long total_ = 0, kept_ = 0;
  std::optional<Expression> remove_;
  std::vector<char> keep_;  ///< per lattice site, when 'remove' is set
  FieldWriter<Vector> position_;
  FieldWriter<Scalar> mass_, h_, density_field_;
};

void register_geometry(Registrar& r) {
  Schema s("geometry", "box",
           "A rectangle (2D) or box (3D) of particles on a lattice: square/cubic (one particle per cell centre) or "
           "hexagonal (2D: rows 'spacing' apart along x, offset by half a spacing, rows spacing*sqrt(3)/2 apart "
           "along y; 3D: such close-packed layers spacing*sqrt(2/3) apart along z, stacked ABC, i.e. a "
           "face-centred cubic lattice with nearest-neighbour distance 'spacing'). The number of cells (rows, "
           "layers) along each axis is size / lattice step rounded to the nearest whole number, so a size the "
           "step does not divide gives a slightly smaller or larger body (the run log says so). Holes and "
           "notches are cut with 'remove'. Its particles form a group named after the block.");
  s.vector("origin", dim::length, "lower corner of the box");
  s.vector("size", dim::length, "edge lengths of the box").above(0);
  s.real("spacing", dim::length, "lattice spacing (nearest-neighbour particle distance)").above(0);
  s.real("density", dim::density,
         "initial mass density; particle mass = density * volume per particle: spacing^dimension (square), "
         "spacing^2*sqrt(3)/2 (hexagonal 2D), spacing^3/sqrt(2) (hexagonal 3D)")
      .above(0);
  s.real("smoothing_length_factor", dim::none, "smoothing length h = factor * spacing").optional("1.2").above(0);
  s.choice("packing", {"square", "hexagonal"},
           "lattice: square (cubic in 3D) or hexagonal (face-centred cubic, ABC-stacked close-packed layers, in 3D)")
      .optional("square");
  s.function("remove", dim::none,
             "region cut out of the box (holes, notches): an expression of x, y, z (in m), evaluated once at each "
             "lattice site; particles where it is nonzero are not created. Combine shapes with || and &&, and use "
             "deck variables with units, e.g. circle: '(x - xc)^2 + (y - yc)^2 < r^2'; cylinder along z: the "
             "same in 3D; sphere: '(x - xc)^2 + (y - yc)^2 + (z - zc)^2 < r^2'; box: "
             "'x > x0 && x < x1 && y > y0 && y < y1'. Give lengths as deck variables (r = 2 mm): a unit written inside "
             "the expression is not accepted. Removing every particle is an error")
      .optional();
  r.add<Box>(std::move(s));
  register_region_group(r);
}

}  // namespace
}  // namespace adaptsph

ADAPTSPH_PLUGIN(adaptsph::register_geometry)
