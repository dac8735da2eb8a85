// split_particles (framework/src/adaptivity/refinement.cpp): what refinement does to a body, checked against
// what the paper says is exact (Sect. 3.1). Children copy the parent's velocity, so mass, linear
// and angular momentum and kinetic energy are conserved to round-off when the pattern's mass
// centroid is the parent's position; the density of a uniform body is reproduced exactly by the
// Shepard-normalised interpolation; linear stress and density fields are reconstructed exactly at
// the children; ids stay unique; the neighbour list is rebuilt and complete.
// Patterns are built here from their definition (ARCHITECTURE.md, "Adaptivity conventions").
#include "../support/registry.hpp"

#include <adaptsph/module_loader.hpp>
#include <adaptsph/refinement.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>

using namespace adaptsph;

namespace {

using std::numbers::pi;

const KernelModule& kernel_module(int dimension) {
  static Registry* registry = &adaptsph::testing::loaded_registry({{"kernel", "wendland_c4"}});
  static const Params none;
  static ModulePtr k2 = registry->create(*registry->find("kernel", "wendland_c4"), ModuleArgs{none, "Kernel", "Kernel", 2});
  static ModulePtr k3 = registry->create(*registry->find("kernel", "wendland_c4"), ModuleArgs{none, "Kernel", "Kernel", 3});
  return dynamic_cast<const KernelModule&>(dimension == 2 ? *k2 : *k3);
}

// Cubical pattern of edge eps with equal masses; hexagonal (2D) with a centre child of fraction c.
SplitPattern cubical(int dim, double eps, double alpha) {
  SplitPattern s;
  const int n = dim == 2 ? 4 : 8;
  for (int k = 0; k < n; ++k) {
    Offset o{0.0, 0.0, 0.0};
    for (int d = 0; d < dim; ++d) o[d] = ((k >> d) & 1 ? 0.5 : -0.5) * eps;
    s.offsets.push_back(o);
    s.lambda.push_back(1.0 / n);
  }
  s.alpha = alpha;
  return s;
}
SplitPattern hexagonal_with_centre(double eps, double alpha, double centre_fraction) {
  SplitPattern s;
  s.offsets.push_back({0.0, 0.0, 0.0});
  s.lambda.push_back(centre_fraction);
  for (int k = 0; k < 6; ++k) {
    s.offsets.push_back({0.5 * eps * std::cos(pi / 3 * k), 0.5 * eps * std::sin(pi / 3 * k), 0.0});
    s.lambda.push_back((1.0 - centre_fraction) / 6.0);
  }
  s.alpha = alpha;
  return s;
}

// A lattice block with spacing dx, h = 1.5 dx, density rho0, moving with v = V + omega x (x - c).
Particles body(int dim, int n, double dx, double rho0) {
  Particles p(dim);
  p.add_field({"density", FieldKind::scalar, ""});
  p.add_field({"stress", FieldKind::tensor, ""});
  p.add_field({"plastic_strain", FieldKind::scalar, ""});
  const int nz = dim == 2 ? 1 : n;
  p.append(static_cast<std::size_t>(n) * n * nz);
  const double V[3] = {1.5, -0.7, 0.3}, omega[3] = {0.4, -0.9, 2.0}, c = 0.5 * n * dx;
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int e = 0; e < nz; ++e, ++i) {
        double x[3] = {(a + 0.5) * dx, (b + 0.5) * dx, dim == 3 ? (e + 0.5) * dx : 0.0};
        double r[3] = {x[0] - c, x[1] - c, dim == 3 ? x[2] - c : 0.0};
        // 2D: rotation about z only.
        double w[3] = {dim == 3 ? omega[0] : 0.0, dim == 3 ? omega[1] : 0.0, omega[2]};
        double v[3] = {V[0] + w[1] * r[2] - w[2] * r[1], V[1] + w[2] * r[0] - w[0] * r[2], V[2] + w[0] * r[1] - w[1] * r[0]};
        for (int d = 0; d < dim; ++d) {
          p.field("position").at(i)[d] = x[d];
          p.field("velocity").at(i)[d] = v[d];
        }
        p.field("mass").data[i] = rho0 * std::pow(dx, dim);
        p.field("h").data[i] = 1.5 * dx;
        p.field("density").data[i] = rho0;
        p.field("plastic_strain").data[i] = 0.01 * static_cast<double>(i);
        for (int c2 = 0; c2 < dim * dim; ++c2) p.field("stress").at(i)[c2] = 1e6 * (c2 + 1) + static_cast<double>(i);
      }
  return p;
}

// Summed in long double, so the totals' own round-off stays below what is being measured.
struct Totals {
  long double mass = 0, ke = 0;
  std::array<long double, 3> momentum{}, angular{};
};
Totals totals(const Particles& p) {
  Totals t;
  const int dim = p.dimension();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.field("mass").data[i];
    long double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      x[d] = p.field("position").at(i)[d];
      v[d] = p.field("velocity").at(i)[d];
    }
    t.mass += m;
    for (int d = 0; d < 3; ++d) {
      t.momentum[d] += m * v[d];
      t.ke += 0.5 * m * v[d] * v[d];
    }
    t.angular[0] += m * (x[1] * v[2] - x[2] * v[1]);
    t.angular[1] += m * (x[2] * v[0] - x[0] * v[2]);
    t.angular[2] += m * (x[0] * v[1] - x[1] * v[0]);
  }
  return t;
}
double norm(const std::array<long double, 3>& a) { return std::sqrt(static_cast<double>(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])); }
double diff(const std::array<long double, 3>& a, const std::array<long double, 3>& b) {
  return norm({a[0] - b[0], a[1] - b[1], a[2] - b[2]});
}

// Refines the particles in the half x > L/2 and checks every conserved quantity.
void check_conservation(int dim, const SplitPattern& pattern, ChildVelocity velocity, bool expect_exact) {
  const int n = dim == 2 ? 20 : 8;
  const double dx = 1e-3, rho0 = 7800.0;
  Particles p = body(dim, n, dx, rho0);
  Kernel kernel(kernel_module(dim), dim);
  NeighbourList nl({kernel.support(), 0.1});
  nl.build(p);
  std::vector<std::size_t> parents;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.field("position").at(i)[0] > 0.5 * n * dx) parents.push_back(i);
  const Totals before = totals(p);
  const std::size_t n_before = p.size();
  std::size_t made = split_particles(p, parents, pattern, kernel, nl, {velocity, 7, ChildStress::linear});
  EXPECT_EQ(made, parents.size() * pattern.offsets.size());
  EXPECT_EQ(p.size(), n_before - parents.size() + made);
  const Totals after = totals(p);
  const double mass_err = static_cast<double>(std::abs(after.mass - before.mass) / before.mass);
  const double mom_err = diff(after.momentum, before.momentum) / norm(before.momentum);
  const double ang_err = diff(after.angular, before.angular) / norm(before.angular);
  const double ke_err = static_cast<double>(std::abs(after.ke - before.ke) / before.ke);
  std::printf("[measured] %dD %zu children: relative change of mass %.2e, momentum %.2e, angular momentum %.2e, "
              "kinetic energy %.2e\n",
              dim, made, mass_err, mom_err, ang_err, ke_err);
  // Round-off of the children's masses and positions (lambda m, x + h o): a few ulps.
  const double round_off = 1e-14;
  EXPECT_LT(mass_err, round_off);
  if (expect_exact) {
    EXPECT_LT(mom_err, round_off);
    EXPECT_LT(ang_err, round_off);
    EXPECT_LT(ke_err, round_off);
  } else {
    // Interpolated velocities do not conserve: the Shepard interpolation of a rigid motion is
    // only first-order exact near the body's surface. The change is small but real.
    EXPECT_GT(std::max({mom_err, ang_err, ke_err}), round_off);
    EXPECT_LT(std::max({mom_err, ang_err, ke_err}), 1e-3);
  }
}

}  // namespace

TEST(Split, CubicalConservesMassMomentumAngularMomentumAndKineticEnergy2D) {
  check_conservation(2, cubical(2, 0.5, 0.85), ChildVelocity::copy, true);
}
TEST(Split, CubicalConservesMassMomentumAngularMomentumAndKineticEnergy3D) {
  check_conservation(3, cubical(3, 0.5, 0.85), ChildVelocity::copy, true);
}
TEST(Split, HexagonalWithUnequalCentreMassConserves2D) {
  check_conservation(2, hexagonal_with_centre(2.0 / 3.0, 0.95, 0.3), ChildVelocity::copy, true);
}
TEST(Split, InterpolatedVelocityConservesMassButNotMomentum) {
  check_conservation(2, cubical(2, 0.5, 0.85), ChildVelocity::interpolate, false);
}

TEST(Split, ChildrenGetScaledPositionsMassesAndSmoothingLengthsAndCopiedState) {
  for (int dim : {2, 3}) {
    Particles p = body(dim, 6, 1e-3, 1000.0);
    Kernel kernel(kernel_module(dim), dim);
    NeighbourList nl({kernel.support(), 0.1});
    nl.build(p);
    const std::size_t parent = 7;
    const std::int64_t parent_id = p.id[parent], parent_origin = p.origin[parent];
    const double m = p.field("mass").data[parent], h = p.field("h").data[parent];
    std::array<double, 3> x = p.point(parent);
    std::vector<double> stress(p.field("stress").at(parent), p.field("stress").at(parent) + dim * dim);
    const double eps = p.field("plastic_strain").data[parent];
    SplitPattern pattern = cubical(dim, 0.5, 0.85);
    split_particles(p, {parent}, pattern, kernel, nl, {ChildVelocity::copy, 42, ChildStress::copy});
    std::set<std::int64_t> ids(p.id.begin(), p.id.end());
    EXPECT_EQ(ids.size(), p.size()) << "ids are unique";
    EXPECT_EQ(ids.count(parent_id), 0u) << "the parent is gone";
    EXPECT_EQ(p.retired.at(parent_id).origin, parent_origin);
    EXPECT_EQ(p.retired.at(parent_id).h, h);
    EXPECT_EQ(static_cast<std::size_t>(p.retired.at(parent_id).children), pattern.offsets.size());
    std::size_t children = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.origin[i] != parent_id) continue;
      ++children;
      EXPECT_EQ(p.level[i], 1);
      EXPECT_DOUBLE_EQ(p.field("mass").data[i], m / pattern.offsets.size());
      EXPECT_DOUBLE_EQ(p.field("h").data[i], 0.85 * h);
      for (int d = 0; d < dim; ++d) EXPECT_NEAR(std::abs(p.point(i)[d] - x[d]), 0.25 * h, 1e-15);
      for (int c = 0; c < dim * dim; ++c) EXPECT_EQ(p.field("stress").at(i)[c], stress[c]);
      EXPECT_EQ(p.field("plastic_strain").data[i], eps);
      // A uniform density is reproduced exactly by the normalised interpolation.
      EXPECT_NEAR(p.field("density").data[i], 1000.0, 1e-9);
    }
    EXPECT_EQ(children, pattern.offsets.size());
  }
}

// A body bent or stretched under load carries stress and density that vary in space; the stress
// is the memory of the strain, so a child must start with the state at its own position or the
// body keeps the difference as an eigenstrain once it is unloaded. Linear fields, on a lattice
// that is sheared as a loaded one is, are reproduced at the children to round-off: the corrected
// gradient is exact for them, at the corners too (measured 1.3e-16 of the field's spread across
// the lattice; tolerance 1e-12, the round-off of sums over about 100 neighbours with margin; the
// copy's error h o_c . grad f is 2.7e-2 in 2D, 4.9e-2 in 3D, and Shepard's density near a corner
// 7e-4 relative). The family's mass-weighted mean is the parent's, so a family merge gives back
// the parent's state.
TEST(Split, LinearStressAndDensityAreReconstructedAtTheChildren) {
  for (int dim : {2, 3}) {
    for (ChildStress mode : {ChildStress::linear, ChildStress::copy}) {
      const int n = dim == 2 ? 10 : 6;
      const double dx = 1e-3, rho0 = 1000.0;
      Particles p = body(dim, n, dx, rho0);
      const std::size_t n0 = p.size();
      // A sheared lattice, as under load (the children's cube is then not the neighbourhood's
      // shape), and fields linear in the current positions.
      const double grad_rho[3] = {2.0e3, -1.5e3, 0.8e3};  // kg/m^4: 2 % across the lattice
      auto stress_at = [&](const double* x, int c) { return 1e5 * (c + 1) + 3e7 * x[0] - 2e7 * (c % 2 ? x[1] : -x[1]) + 1e7 * x[2] * (c + 1); };
      double spread = 0.0;
      for (std::size_t i = 0; i < n0; ++i) {
        double* x = p.field("position").at(i);
        x[0] += 0.1 * x[1];
        double xs[3] = {x[0], x[1], dim == 3 ? x[2] : 0.0};
        p.field("density").data[i] = rho0 + grad_rho[0] * xs[0] + grad_rho[1] * xs[1] + grad_rho[2] * xs[2];
        for (int c = 0; c < dim * dim; ++c) {
          p.field("stress").at(i)[c] = stress_at(xs, c);
          spread = std::max(spread, std::abs(stress_at(xs, c) - stress_at(p.field("position").at(0), c)));
        }
      }
      Kernel kernel(kernel_module(dim), dim);
      NeighbourList nl({kernel.support(), 0.1});
      nl.build(p);
      // Interior, edge and corner parents: the corrected gradient is exact at a free surface too.
      std::vector<std::size_t> parents = {0, n0 / 2 + static_cast<std::size_t>(n) / 2, n0 - 1};
      std::vector<double> parent_rho, parent_stress;
      std::vector<std::int64_t> parent_ids;
      for (std::size_t a : parents) {
        parent_ids.push_back(p.id[a]);
        parent_rho.push_back(p.field("density").data[a]);
        for (int c = 0; c < dim * dim; ++c) parent_stress.push_back(p.field("stress").at(a)[c]);
      }
      split_particles(p, parents, cubical(dim, 1.0 / 3.0, 0.5), kernel, nl, {ChildVelocity::copy, 3, mode});
      double worst = 0.0, worst_rho = 0.0, worst_mean = 0.0;
      for (std::size_t k = 0; k < parents.size(); ++k) {
        double mean_rho = 0.0, mass = 0.0;
        std::vector<double> mean(dim * dim, 0.0);
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p.origin[i] != parent_ids[k] || p.level[i] != 1) continue;
          const double* x = p.field("position").at(i);
          double xs[3] = {x[0], x[1], dim == 3 ? x[2] : 0.0};
          const double exact_rho = rho0 + grad_rho[0] * xs[0] + grad_rho[1] * xs[1] + grad_rho[2] * xs[2];
          worst_rho = std::max(worst_rho, std::abs(p.field("density").data[i] - exact_rho) / rho0);
          const double mi = p.field("mass").data[i];
          mass += mi;
          mean_rho += mi * p.field("density").data[i];
          for (int c = 0; c < dim * dim; ++c) {
            worst = std::max(worst, std::abs(p.field("stress").at(i)[c] - stress_at(xs, c)) / spread);
            mean[c] += mi * p.field("stress").at(i)[c];
          }
        }
        worst_mean = std::max(worst_mean, std::abs(mean_rho / mass - parent_rho[k]) / rho0);
        for (int c = 0; c < dim * dim; ++c)
          worst_mean = std::max(worst_mean, std::abs(mean[c] / mass - parent_stress[k * dim * dim + c]) / spread);
      }
      if (mode == ChildStress::linear) {
        EXPECT_LT(worst, 1e-12) << dim << "D: stress at the children against the linear field";
        EXPECT_LT(worst_rho, 1e-12) << dim << "D: density at the children against the linear field";
        EXPECT_LT(worst_mean, 1e-12) << dim << "D: the family's mean state is the parent's";
      } else {
        // What the copy misses: h o_c . grad f, a few percent of the spread here.
        EXPECT_GT(worst, 1e-2) << dim << "D: copied stress is the parent's, not the field at the child";
      }
      std::printf("%dD %s: stress error %.2e of the spread, density %.2e, family mean %.2e\n", dim,
                  mode == ChildStress::linear ? "linear" : "copy", worst, worst_rho, worst_mean);
    }
  }
}

TEST(Split, NeighbourListIsRebuiltAndCompleteAfterRefinement) {
  const int dim = 2;
  Particles p = body(dim, 12, 1e-3, 1000.0);
  Kernel kernel(kernel_module(dim), dim);
  NeighbourList nl({kernel.support(), 0.1});
  nl.build(p);
  std::vector<std::size_t> parents = {5, 6, 17, 40, 77};
  split_particles(p, parents, cubical(dim, 0.5, 0.85), kernel, nl, {});
  EXPECT_TRUE(nl.update(p)) << "a changed particle set forces a rebuild";
  const double* x = p.field("position").data.data();
  const double* h = p.field("h").data.data();
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto listed = nl.of(i);
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      double r = std::hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]);
      if (r < kernel.support() * std::max(h[i], h[j])) {
        EXPECT_TRUE(std::find(listed.begin(), listed.end(), j) != listed.end()) << "pair " << i << ", " << j;
      }
    }
  }
}

TEST(Split, NothingToSplitChangesNothing) {
  Particles p = body(2, 5, 1e-3, 1000.0);
  Kernel kernel(kernel_module(2), 2);
  NeighbourList nl({kernel.support(), 0.1});
  nl.build(p);
  std::vector<std::int64_t> ids = p.id;
  EXPECT_EQ(split_particles(p, {}, cubical(2, 0.5, 0.85), kernel, nl, {}), 0u);
  EXPECT_EQ(p.id, ids);
}
