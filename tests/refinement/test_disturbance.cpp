// The density disturbance refinement causes, measured for each pattern: a square (2D) or cubic
// (3D) lattice of uniform density, its middle block split, and the SPH summation density
// rho_i = sum_j m_j W(x_i - x_j, h_j) compared before and after at every particle of the block
// and its surroundings (far from the free surface), relative to the lattice's own summation
// density. Printed as a table; asserted: the split
// changes the measured density by less than the bound stated below, and optimised masses never do
// worse than equal ones by more than a little (they minimise the integral E of eq. 18, not the
// density at the particles).
#include "../support/registry.hpp"

#include <adaptsph/module_loader.hpp>
#include <adaptsph/refinement.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace adaptsph;

namespace {

const KernelModule& kernel_module(const std::string& name, int dimension) {
  static Registry* registry = &adaptsph::testing::loaded_registry({{"kernel", "gaussian"}, {"kernel", "wendland_c4"}});
  static std::map<std::pair<std::string, int>, ModulePtr> made;
  static const Params none;
  auto& m = made[{name, dimension}];
  if (!m) m = registry->create(*registry->find("kernel", name), ModuleArgs{none, "Kernel", "Kernel", dimension});
  return dynamic_cast<const KernelModule&>(*m);
}

struct Case {
  std::string kernel, pattern;
  int dim;
  double eps, alpha;
  bool centre;
};

struct Disturbance {
  double lattice = 0;  ///< the lattice's summation density before the split (rho0 = 1)
  double after = 0;    ///< max |rho - lattice| / lattice over the probed particles after it
};

// Lattice of spacing 1 (so h = h_factor), density 1; the central block of 4^d cells is split.
Disturbance measure(const Case& c, bool optimised, double h_factor) {
  const int dim = c.dim, n = dim == 2 ? 24 : 16;
  Particles p(dim);
  p.add_field({"density", FieldKind::scalar, ""});
  const int nz = dim == 2 ? 1 : n;
  p.append(static_cast<std::size_t>(n) * n * nz);
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int e = 0; e < nz; ++e, ++i) {
        const int idx[3] = {a, b, e};
        for (int d = 0; d < dim; ++d) p.field("position").at(i)[d] = idx[d] + 0.5;
        p.field("mass").data[i] = 1.0;
        p.field("h").data[i] = h_factor;
        p.field("density").data[i] = 1.0;
      }
  const KernelModule& km = kernel_module(c.kernel, dim);
  Kernel kernel(km, dim);
  SplitPattern pattern;
  pattern.offsets = pattern_offsets(c.pattern, dim, c.eps, c.centre);
  pattern.alpha = c.alpha;
  pattern.lambda = optimised ? optimal_mass_fractions(km, dim, pattern.offsets, c.alpha)
                             : std::vector<double>(pattern.offsets.size(), 1.0 / pattern.offsets.size());
  const double mid = 0.5 * n;
  auto in_box = [&](const std::array<double, 3>& x, double half) {
    for (int d = 0; d < dim; ++d)
      if (std::abs(x[d] - mid) > half) return false;
    return true;
  };
  // Probe: the split block and two spacings around it, well inside the lattice.
  const double probe = 2.0 + 2.0, support = km.support() * h_factor;
  EXPECT_LT(probe + support, mid) << "the probe must not see the free surface";
  // Against the lattice's own summation density (uniform inside; not exactly rho0 for a kernel
  // that is no partition of unity on the lattice, e.g. the Gaussian with h = spacing).
  double reference = 0.0;
  auto summation = [&](const Particles& q, NeighbourList& nl) {
    nl.build(q);
    double worst = 0.0;
    const double* x = q.field("position").data.data();
    const double* m = q.field("mass").data.data();
    const double* h = q.field("h").data.data();
    for (std::size_t k = 0; k < q.size(); ++k) {
      if (!in_box(q.point(k), probe)) continue;
      double rho = m[k] * kernel.value(0.0, h[k]);
      for (std::uint32_t j : nl.of(k)) {
        double r2 = 0.0;
        for (int d = 0; d < dim; ++d) r2 += (x[k * dim + d] - x[j * dim + d]) * (x[k * dim + d] - x[j * dim + d]);
        rho += m[j] * kernel.value(std::sqrt(r2), h[j]);
      }
      if (reference == 0.0) reference = rho;
      worst = std::max(worst, std::abs(rho - reference) / reference);
    }
    return worst;
  };
  NeighbourList nl({km.support(), 0.1});
  Disturbance out;
  summation(p, nl);
  out.lattice = reference;
  std::vector<std::size_t> parents;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (in_box(p.point(k), 2.0)) parents.push_back(k);
  split_particles(p, parents, pattern, kernel, nl, {});
  out.after = summation(p, nl);
  return out;
}

}  // namespace

TEST(DensityDisturbance, MeasuredForEachPattern) {
  // eps and alpha in units of h: the paper's Table 1 (cubical 0.5, 0.85) and Sect. 4.2 (2/3, 0.95
  // for hexagonal and triangular), with h = spacing as in the paper's Gaussian set-up; and the
  // equidistant cubical split for the h = 1.5 spacing of the verification decks.
  const std::vector<std::pair<Case, double>> cases = {
      {{"gaussian", "cubical", 2, 0.5, 0.85, false}, 1.0},
      {{"gaussian", "hexagonal", 2, 2.0 / 3.0, 0.95, true}, 1.0},
      {{"gaussian", "hexagonal", 2, 2.0 / 3.0, 0.95, false}, 1.0},
      {{"gaussian", "triangular", 2, 2.0 / 3.0, 0.95, true}, 1.0},
      {{"gaussian", "triangular", 2, 2.0 / 3.0, 0.95, false}, 1.0},
      {{"wendland_c4", "cubical", 2, 1.0 / 3.0, 0.85, false}, 1.5},
      {{"wendland_c4", "hexagonal", 2, 2.0 / 3.0 / 1.5, 0.95, true}, 1.5},
      {{"gaussian", "cubical", 3, 0.5, 0.85, false}, 1.0},
      {{"gaussian", "octahedral", 3, 2.0 / 3.0, 0.95, true}, 1.0},
      {{"gaussian", "tetrahedral", 3, 2.0 / 3.0, 0.95, true}, 1.0},
      {{"wendland_c4", "cubical", 3, 1.0 / 3.0, 0.85, false}, 1.5},
  };
  std::printf("[measured] summation density of the lattice (rho0 = 1), and max |rho - lattice| / lattice around a "
              "split block (lattice spacing 1)\n");
  std::printf("[measured] %-12s %-11s %s %-6s %-5s %-6s %-4s  %-10s %-10s %-10s\n", "kernel", "pattern", "D", "eps", "alpha",
              "centre", "h", "lattice", "equal", "optimised");
  for (const auto& [c, h] : cases) {
    Disturbance eq = measure(c, false, h), opt = measure(c, true, h);
    std::printf("[measured] %-12s %-11s %d %-6.3f %-5.2f %-6s %-4.1f  %-10.5f %-10.2e %-10.2e\n", c.kernel.c_str(),
                c.pattern.c_str(), c.dim, c.eps, c.alpha, c.centre ? "yes" : "no", h, eq.lattice, eq.after, opt.after);
    // A refined region changes the summation density by a few per cent at most: the split keeps
    // the mass, and its children sit inside the parent's cell.
    EXPECT_LT(opt.after, 0.1) << c.pattern;
    EXPECT_LT(opt.after, eq.after * 1.05 + 1e-3) << c.pattern;
  }
}
