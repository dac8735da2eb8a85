// Split patterns (framework/src/adaptivity/split_pattern.cpp) and the refinement_pattern modules
// (modules/adaptivity/patterns.cpp), loaded from the built libraries as a deck loads them.
//
// References that do not come from the code under test:
//   - closed forms: the concentric overlap of the truncated Gaussian, and the overlap of two
//     Gaussians far from any cut (a test kernel cut at 6 h), (pi h1^2 h2^2 / (h1^2 + h2^2))^(d/2)
//     exp(-d^2 / (h1^2 + h2^2)) / (h1 h2)^d;
//   - the sum rule: the overlap integrated over all separations is (int W1)(int W2) = 1;
//   - E by brute force: (W_parent - sum lambda_j W_j)^2 summed on a fine grid;
//   - a single child at the parent's place with alpha = 1 reproduces the parent: lambda = 1, E = 0;
//   - the paper (Sect. 4.2): the Gaussian hexagonal and triangular patterns with centre at
//     eps = 2/3 need alpha above roughly 0.945 for positive optimised masses.
// Measured values are printed as "[measured] ...".
#include "../support/registry.hpp"

#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/refinement.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

using namespace adaptsph;

namespace {

using std::numbers::pi;

constexpr double kTwoThirds = 2.0 / 3.0;

Registry& registry() {
  return adaptsph::testing::loaded_registry(
      {{"kernel", "gaussian"}, {"kernel", "wendland_c4"}, {"kernel", "cubic_spline"}, {"refinement_pattern", "hexagonal"}});
}

/// A kernel module made by the registry, kept with the module that owns it.
struct LoadedKernel {
  ModulePtr module;
  const KernelModule& operator*() const { return *dynamic_cast<const KernelModule*>(module.get()); }
};

LoadedKernel kernel(const std::string& name, int dimension = 2) {
  static const Params none;
  const ModuleEntry* e = registry().find("kernel", name);
  if (!e) throw std::runtime_error("kernel/" + name + " is not registered");
  return {registry().create(*e, ModuleArgs{none, "Kernel", "Kernel", dimension})};
}

/// exp(-q^2) cut at 6 h with sigma = 1: the truncation changes overlaps by < 1e-15.
class WideGaussian : public KernelModule {
 public:
  double support() const override { return 6.0; }
  double shape(double q) const override { return q < 6.0 ? std::exp(-q * q) : 0.0; }
  double shape_derivative(double q) const override { return q < 6.0 ? -2.0 * q * std::exp(-q * q) : 0.0; }
  double normalisation(int) const override { return 1.0; }
};

double norm(const Offset& o) { return std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]); }
double smallest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

struct PatternCase {
  std::string name;
  int dimension;
  int children;  ///< without centre
};
const std::vector<PatternCase> kPatterns = {
    {"cubical", 2, 4}, {"triangular", 2, 3}, {"hexagonal", 2, 6},
    {"cubical", 3, 8}, {"tetrahedral", 3, 4}, {"octahedral", 3, 6},
};

}  // namespace

// ---- offsets ---------------------------------------------------------------------------------

TEST(PatternOffsets, CountCentroidAndSize) {
  const double eps = 0.6;
  for (const auto& p : kPatterns)
    for (bool centre : {false, true}) {
      SCOPED_TRACE(p.name + " " + std::to_string(p.dimension) + "D" + (centre ? " with centre" : ""));
      const auto o = pattern_offsets(p.name, p.dimension, eps, centre);
      ASSERT_EQ(o.size(), static_cast<std::size_t>(p.children + (centre ? 1 : 0)));
      Offset c = {0, 0, 0};
      for (const auto& v : o)
        for (int d = 0; d < 3; ++d) c[d] += v[d];
      EXPECT_LT(norm(c), 1e-14);
      if (centre) {
        EXPECT_EQ(norm(o[0]), 0.0);
      }
      if (p.dimension == 2) {
        for (const auto& v : o) EXPECT_EQ(v[2], 0.0);
      }
      for (std::size_t i = centre ? 1 : 0; i < o.size(); ++i) {
        if (p.name == "cubical") {
          for (int d = 0; d < p.dimension; ++d) EXPECT_NEAR(std::abs(o[i][d]), eps / 2, 1e-15);  // square of edge eps
        } else {
          EXPECT_NEAR(norm(o[i]), eps / 2, 1e-15);  // radius eps/2
        }
      }
      // Nearest outer neighbours for circumradius R = eps/2: the edge eps (cubical), sqrt(3) R
      // (triangle), R (hexagon), sqrt(8/3) R (tetrahedron), sqrt(2) R (octahedron).
      double nearest = 1e9;
      for (std::size_t i = centre ? 1 : 0; i < o.size(); ++i)
        for (std::size_t j = i + 1; j < o.size(); ++j) {
          Offset diff = {o[i][0] - o[j][0], o[i][1] - o[j][1], o[i][2] - o[j][2]};
          nearest = std::min(nearest, norm(diff));
        }
      const double expected = p.name == "cubical"       ? eps
                              : p.name == "triangular"  ? std::sqrt(3.0) * eps / 2
                              : p.name == "hexagonal"   ? eps / 2
                              : p.name == "tetrahedral" ? std::sqrt(8.0 / 3.0) * eps / 2
                                                        : std::sqrt(2.0) * eps / 2;
      EXPECT_NEAR(nearest, expected, 1e-14);
    }
}

TEST(PatternOffsets, OrientationAsDocumented) {
  const auto tri = pattern_offsets("triangular", 2, 1.0, false);
  EXPECT_NEAR(tri[0][0], 0.0, 1e-15);
  EXPECT_NEAR(tri[0][1], 0.5, 1e-15);  // a vertex on +y
  const auto hex = pattern_offsets("hexagonal", 2, 1.0, false);
  EXPECT_NEAR(hex[0][0], 0.5, 1e-15);  // a vertex on +x
  EXPECT_NEAR(hex[0][1], 0.0, 1e-15);
}

TEST(PatternOffsets, UnknownNameInADimensionNamesThePatternsThere) {
  try {
    pattern_offsets("hexagonal", 3, 0.5, false);
    FAIL() << "hexagonal in 3D was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hexagonal"), std::string::npos) << m;
    EXPECT_NE(m.find("cubical, octahedral, tetrahedral"), std::string::npos) << m;
  }
  EXPECT_THROW(pattern_offsets("octahedral", 2, 0.5, false), std::invalid_argument);
  EXPECT_THROW(pattern_offsets("cubical", 2, 0.0, false), std::invalid_argument);
  EXPECT_EQ(pattern_names(2), (std::vector<std::string>{"cubical", "hexagonal", "triangular"}));
}

// ---- quadrature ------------------------------------------------------------------------------

// The concentric overlap of the truncated Gaussian, in closed form (tolerance 1e-12 relative):
// sigma^2 / alpha^d int_{r < 2 min(1, alpha)} exp(-c r^2) dV, c = 1 + 1/alpha^2.
TEST(KernelOverlap, ConcentricGaussianMatchesClosedForm) {
  for (int dim : {2, 3}) {
    auto g = kernel("gaussian", dim);
    const double sigma = (*g).normalisation(dim);
    for (double alpha : {1.0, 0.85, 0.5, 1.3}) {
      const double c = 1.0 + 1.0 / (alpha * alpha), R = 2.0 * std::min(1.0, alpha);
      const double radial = dim == 2 ? pi / c * (1.0 - std::exp(-c * R * R))
                                     : 4.0 * pi *
                                           (std::sqrt(pi) / (4.0 * std::pow(c, 1.5)) * std::erf(std::sqrt(c) * R) -
                                            R / (2.0 * c) * std::exp(-c * R * R));
      const double exact = sigma * sigma / std::pow(alpha, dim) * radial;
      const double got = kernel_overlap(*g, dim, 0.0, 1.0, alpha);
      EXPECT_NEAR(got / exact, 1.0, 1e-12) << dim << "D alpha " << alpha;
    }
  }
}

// Two Gaussians whose cut is negligible: the product of Gaussians has a closed-form integral at
// every separation (tolerance 1e-9 relative). The support, 6 h, is three times the library's, so
// the pieces are too: order 32 instead of the default 16 (16 gives 2e-6 here, 24 gives 5e-11).
TEST(KernelOverlap, SeparatedGaussiansMatchClosedForm) {
  const WideGaussian g;
  double worst = 0;
  for (int dim : {2, 3})
    for (double h2 : {1.0, 0.85, 0.6})
      for (double d : {1e-3, 0.1, 0.4, 1.0, 2.0, 3.0}) {
        const double s = 1.0 + h2 * h2;
        const double exact = std::pow(pi * h2 * h2 / s, 0.5 * dim) * std::exp(-d * d / s) / std::pow(h2, dim);
        const double got = kernel_overlap(g, dim, d, 1.0, h2, 32);
        worst = std::max(worst, std::abs(got / exact - 1.0));
        EXPECT_NEAR(got / exact, 1.0, 1e-9) << dim << "D h2 " << h2 << " d " << d;
      }
  std::printf("[measured] separated Gaussians: worst relative error %.2e\n", worst);
}

// int I(d) dV(d) = (int W1)(int W2) = 1 for every kernel: checks the overlap's dependence on d
// through all the cases (overlapping, nested, tangent supports). Tolerance 1e-8.
TEST(KernelOverlap, SumRuleOverSeparations) {
  for (const char* name : {"gaussian", "wendland_c4", "cubic_spline"})
    for (int dim : {2, 3}) {
      auto k = kernel(name, dim);
      for (double alpha : {0.85, 1.0}) {
        const double top = (*k).support() * (1.0 + alpha);
        const int pieces = 600;
        static const double x[4] = {-0.861136311594052575, -0.339981043584856265, 0.339981043584856265,
                                    0.861136311594052575};
        static const double w[4] = {0.347854845137453857, 0.652145154862546143, 0.652145154862546143,
                                    0.347854845137453857};
        double total = 0;
        for (int p = 0; p < pieces; ++p) {
          const double mid = (p + 0.5) * top / pieces, half = 0.5 * top / pieces;
          for (int j = 0; j < 4; ++j) {
            const double d = mid + half * x[j];
            total += half * w[j] * (dim == 2 ? 2 * pi * d : 4 * pi * d * d) * kernel_overlap(*k, dim, d, 1.0, alpha);
          }
        }
        std::printf("[measured] sum rule %s %dD alpha %.2f: %.12f\n", name, dim, alpha, total);
        EXPECT_NEAR(total, 1.0, 1e-8) << name << " " << dim << "D alpha " << alpha;
      }
    }
}

// Orders 8..48 against order 128 at separations spanning every case; the default order (16)
// must give 1e-10 relative to the concentric value (the target is 1e-8).
TEST(KernelOverlap, ConvergesWithOrder) {
  for (const char* name : {"gaussian", "wendland_c4", "cubic_spline"})
    for (int dim : {2, 3}) {
      auto k = kernel(name, dim);
      std::printf("[measured] %s %dD, worst |I_n - I_128| / I(0):", name, dim);
      for (int order : {8, 12, 16, 24, 48}) {
        double worst = 0;
        for (double d : {0.05, 1.0 / 3.0, 0.5, 1.0, 1.9, 2.5, 3.6})
          for (double alpha : {0.5, 0.85, 0.95, 1.2}) {
            const double ref = kernel_overlap(*k, dim, d, 1.0, alpha, 128);
            const double scale = kernel_overlap(*k, dim, 0.0, 1.0, alpha, 128);
            worst = std::max(worst, std::abs(kernel_overlap(*k, dim, d, 1.0, alpha, order) - ref) / scale);
          }
        std::printf(" n=%d %.1e", order, worst);
        if (order == 16) {
          EXPECT_LT(worst, 1e-10) << name << " " << dim << "D";
        }
      }
      std::printf("\n");
    }
}

// ---- mass fractions and disturbance ----------------------------------------------------------

TEST(MassFractions, OneChildInTheParentsPlaceIsTheParent) {
  const std::vector<Offset> one = {{0, 0, 0}};
  for (const char* name : {"gaussian", "wendland_c4"})
    for (int dim : {2, 3}) {
      auto k = kernel(name, dim);
      const auto l = optimal_mass_fractions(*k, dim, one, 1.0);
      ASSERT_EQ(l.size(), 1u);
      EXPECT_NEAR(l[0], 1.0, 1e-14);
      const double C = kernel_overlap(*k, dim, 0.0, 1.0, 1.0);
      EXPECT_NEAR(density_disturbance(*k, dim, one, 1.0, {1.0}), 0.0, 1e-13 * C);
    }
}

// With alpha = 1 and a centre child, the optimum puts all mass on the centre: lambda = (1, 0, ...).
TEST(MassFractions, CentreChildOfEqualSizeTakesAllTheMass) {
  auto k = kernel("wendland_c4");
  const auto l = optimal_mass_fractions(*k, 2, pattern_offsets("hexagonal", 2, 0.5, true), 1.0);
  EXPECT_NEAR(l[0], 1.0, 1e-8);
  for (std::size_t i = 1; i < l.size(); ++i) EXPECT_NEAR(l[i], 0.0, 1e-8);
}

TEST(MassFractions, SumToOneSymmetricAndBetterThanEqual) {
  for (const char* name : {"gaussian", "wendland_c4", "cubic_spline"})
    for (const auto& p : kPatterns)
      for (bool centre : {false, true}) {
        SCOPED_TRACE(std::string(name) + " " + p.name + " " + std::to_string(p.dimension) + "D" +
                     (centre ? " with centre" : ""));
        auto k = kernel(name, p.dimension);
        const double eps = p.name == "cubical" ? 0.5 : kTwoThirds, alpha = 0.9;
        const auto o = pattern_offsets(p.name, p.dimension, eps, centre);
        const auto l = optimal_mass_fractions(*k, p.dimension, o, alpha);
        EXPECT_NEAR(sum(l), 1.0, 1e-12);
        // Every outer child is equivalent to every other under the pattern's symmetry group.
        for (std::size_t i = centre ? 2 : 1; i < l.size(); ++i) EXPECT_NEAR(l[i], l[centre ? 1 : 0], 1e-10);
        const std::vector<double> equal(o.size(), 1.0 / static_cast<double>(o.size()));
        const double e_opt = density_disturbance(*k, p.dimension, o, alpha, l);
        const double e_equal = density_disturbance(*k, p.dimension, o, alpha, equal);
        EXPECT_GE(e_opt, 0.0);
        // Where the symmetry makes the equal split optimal the two agree to the round-off of the
        // disturbance's sums: 1.3e-12 relative with fused multiply-adds (cubic spline, cubical 2D),
        // above the 1e-12 first allowed; an optimiser that does worse misses by far more.
        EXPECT_LE(e_opt, e_equal * (1.0 + 1e-10)) << "relative excess " << (e_opt / e_equal - 1.0);
        // Any other admissible lambda (sum 1) must not do better: perturb along sum-zero directions.
        for (std::size_t i = 0; i + 1 < l.size(); ++i) {
          auto moved = l;
          moved[i] += 0.01;
          moved[i + 1] -= 0.01;
          EXPECT_GE(density_disturbance(*k, p.dimension, o, alpha, moved), e_opt);
        }
      }
}

// E for given lambda against a brute-force midpoint sum of (W_parent - sum lambda_j W_j)^2.
// wendland_c4 is smooth, so the grid converges fast (tolerance 1e-6 relative); the Gaussian jumps
// at its cut, which limits a grid to first order (tolerance 2e-3 relative).
TEST(Disturbance, MatchesBruteForceGrid) {
  struct GridCase {
    const char* kernel;
    int dim;
    const char* pattern;
    bool centre;
    double eps, alpha, tolerance;
    int cells;
  };
  const GridCase cases[] = {
      {"wendland_c4", 2, "cubical", false, 0.5, 0.85, 1e-6, 1600},
      {"wendland_c4", 2, "hexagonal", true, kTwoThirds, 0.95, 1e-6, 1600},
      {"gaussian", 2, "triangular", true, kTwoThirds, 0.95, 2e-3, 2400},
      {"gaussian", 2, "cubical", false, 0.5, 0.85, 2e-3, 2400},
      {"wendland_c4", 3, "cubical", false, 0.5, 0.85, 1e-4, 150},
  };
  for (const auto& c : cases) {
    auto k = kernel(c.kernel, c.dim);
    const auto o = pattern_offsets(c.pattern, c.dim, c.eps, c.centre);
    std::vector<double> lambda(o.size(), 1.0 / static_cast<double>(o.size()));
    lambda[0] *= 1.3;  // unequal on purpose: the cross terms must be right too
    lambda[1] = 1.0 - (sum(lambda) - lambda[1]);
    const double sigma = (*k).normalisation(c.dim);
    auto W = [&](double r, double h) { return sigma / std::pow(h, c.dim) * (*k).shape(r / h); };
    const double L = 2.6, step = 2 * L / c.cells;
    double total = 0;
    const int nz = c.dim == 3 ? c.cells : 1;
    for (int iz = 0; iz < nz; ++iz)
      for (int iy = 0; iy < c.cells; ++iy)
        for (int ix = 0; ix < c.cells; ++ix) {
          const double x = -L + (ix + 0.5) * step, y = -L + (iy + 0.5) * step, z = c.dim == 3 ? -L + (iz + 0.5) * step : 0;
          double f = W(std::sqrt(x * x + y * y + z * z), 1.0);
          for (std::size_t j = 0; j < o.size(); ++j)
            f -= lambda[j] * W(std::sqrt((x - o[j][0]) * (x - o[j][0]) + (y - o[j][1]) * (y - o[j][1]) +
                                         (z - o[j][2]) * (z - o[j][2])),
                               c.alpha);
          total += f * f;
        }
    total *= std::pow(step, c.dim);
    const double e = density_disturbance(*k, c.dim, o, c.alpha, lambda);
    std::printf("[measured] %s %dD %s%s: E quadrature %.10e, grid %.10e, relative difference %.1e\n", c.kernel,
                c.dim, c.pattern, c.centre ? " with centre" : "", e, total, std::abs(e / total - 1));
    EXPECT_NEAR(e / total, 1.0, c.tolerance) << c.kernel << " " << c.pattern;
  }
}

// Paper Sect. 4.2: "the critical value of alpha is roughly 0.945 for both patterns when setting
// eps = 2/3", hence its alpha = 0.95. Tolerance +-0.01 on the boundary; the paper's choice 0.95
// must give positive masses and 0.93 negative ones.
TEST(CriticalAlpha, GaussianWithCentreAtTwoThirdsAsInThePaper) {
  auto g = kernel("gaussian");
  for (const char* name : {"hexagonal", "triangular"}) {
    const auto o = pattern_offsets(name, 2, kTwoThirds, true);
    const double critical = positive_mass_boundary(*g, 2, o, 0.90, 0.99, 1e-7);
    std::printf("[measured] Gaussian %s with centre, eps = 2/3: critical alpha %.5f (paper: roughly 0.945)\n", name,
                critical);
    EXPECT_NEAR(critical, 0.945, 0.01) << name;
    EXPECT_GT(smallest(optimal_mass_fractions(*g, 2, o, 0.95)), 0.0) << name;
    EXPECT_LT(smallest(optimal_mass_fractions(*g, 2, o, 0.93)), 0.0) << name;
  }
}

TEST(CriticalAlpha, NearestPositiveAlphaIsPositiveAndNearest) {
  auto g = kernel("gaussian");
  const auto o = pattern_offsets("hexagonal", 2, kTwoThirds, true);
  double boundary = 0;
  const double a = nearest_positive_alpha(*g, 2, o, 0.9, 1e-3, 1.5, &boundary);
  ASSERT_FALSE(std::isnan(a));
  EXPECT_GT(smallest(optimal_mass_fractions(*g, 2, o, a)), 0.0);
  EXPECT_LT(smallest(optimal_mass_fractions(*g, 2, o, a - 0.001)), 0.0);  // nearest to 0.001
  EXPECT_GE(a, boundary);
  EXPECT_LT(a - boundary, 0.0011);
  // Already positive: returned as given.
  EXPECT_EQ(nearest_positive_alpha(*g, 2, o, 0.97, 1e-3, 1.5), 0.97);
}

// ---- the refinement_pattern modules ----------------------------------------------------------

namespace {

struct MadePattern {
  Params params;
  ModulePtr module;
  const RefinementPatternModule* pattern = nullptr;
};

/// A [Pattern] block as a deck writes it, validated against the module's schema and built.
std::unique_ptr<MadePattern> make_pattern(const std::string& body, int dimension, Diagnostics* problems = nullptr) {
  Deck deck = parse_deck_text("[Refinement]\n[Pattern]\n" + body + "\n[]\n[]\n", "pattern.deck");
  const DeckBlock& block = deck.root.children.at(0).children.at(0);
  const std::string type = block.find("type")->value;
  const ModuleEntry* e = registry().find("refinement_pattern", type);
  if (!e) throw std::runtime_error("refinement_pattern/" + type + " is not registered");
  auto made = std::make_unique<MadePattern>();
  Diagnostics diag;
  ValidationContext ctx;
  ctx.dimension = dimension;
  made->params = validate(block, e->schema, ctx, diag, {"type"});
  if (diag.has_errors()) {
    if (problems) *problems = diag;
    return nullptr;
  }
  made->module = registry().create(*e, ModuleArgs{made->params, "Refinement/Pattern", "Pattern", dimension});
  made->pattern = dynamic_cast<const RefinementPatternModule*>(made->module.get());
  return made;
}

}  // namespace

TEST(PatternModule, EveryPatternIsRegistered) {
  for (const char* name : {"cubical", "triangular", "hexagonal", "tetrahedral", "octahedral"})
    EXPECT_NE(registry().find("refinement_pattern", name), nullptr) << name;
}

TEST(PatternModule, ComputesOnceWithDefaults) {
  auto m = make_pattern("type = cubical\ndispersion = 0.5\nsmoothing_length_ratio = 0.85", 2);
  ASSERT_TRUE(m && m->pattern);
  auto g = kernel("gaussian");
  const SplitPattern& p = m->pattern->pattern(*g, "gaussian", 2);
  EXPECT_EQ(&p, &m->pattern->pattern(*g, "gaussian", 2));  // cached
  ASSERT_EQ(p.offsets.size(), 4u);                          // centre = false by default
  EXPECT_EQ(p.alpha, 0.85);
  EXPECT_NEAR(sum(p.lambda), 1.0, 1e-12);
  const auto o = pattern_offsets("cubical", 2, 0.5, false);
  EXPECT_NEAR(p.disturbance, density_disturbance(*g, 2, o, 0.85, p.lambda), 1e-15);
  EXPECT_NE(p.description.find("cubical"), std::string::npos) << p.description;
  EXPECT_NE(p.description.find("optimised"), std::string::npos) << p.description;
  std::printf("[measured] module: %s, E = %.6e\n", p.description.c_str(), p.disturbance);
}

TEST(PatternModule, EqualMassesAreOneOverN) {
  auto m = make_pattern("type = hexagonal\ncentre = true\ndispersion = 0.6667\nsmoothing_length_ratio = 0.9\n"
                        "masses = equal",
                        2);
  ASSERT_TRUE(m && m->pattern);
  auto g = kernel("gaussian");
  const SplitPattern& p = m->pattern->pattern(*g, "gaussian", 2);
  ASSERT_EQ(p.lambda.size(), 7u);
  for (double l : p.lambda) EXPECT_DOUBLE_EQ(l, 1.0 / 7.0);
}

TEST(PatternModule, NegativeMassIsRefusedWithTheNearestAlpha) {
  auto m = make_pattern("type = hexagonal\ncentre = true\ndispersion = 0.6667\nsmoothing_length_ratio = 0.9", 2);
  ASSERT_TRUE(m && m->pattern);
  auto g = kernel("gaussian");
  try {
    m->pattern->pattern(*g, "gaussian", 2);
    FAIL() << "a negative mass fraction was accepted";
  } catch (const InputError& e) {
    const std::string text = e.diagnostics().format();
    for (const char* part : {"hexagonal", "with centre", "gaussian", "eps = 0.6667", "alpha = 0.9", "masses = equal",
                             "pattern.deck:"})
      EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
    std::smatch found;
    ASSERT_TRUE(std::regex_search(text, found, std::regex("positive masses is ([0-9.]+)"))) << text;
    const double suggested = std::stod(found[1]);
    EXPECT_NEAR(suggested, 0.945, 0.01) << text;
    EXPECT_GT(smallest(optimal_mass_fractions(*g, 2, pattern_offsets("hexagonal", 2, 0.6667, true), suggested)), 0.0);
  }
}

TEST(PatternModule, UnknownPatternInTheDecksDimensionIsAnErrorBeforeTheRun) {
  for (const char* name : {"hexagonal", "triangular"}) {
    try {
      make_pattern(std::string("type = ") + name + "\ndispersion = 0.5\nsmoothing_length_ratio = 0.85", 3);
      FAIL() << name << " was accepted in 3D";
    } catch (const InputError& e) {
      const std::string text = e.diagnostics().format();
      EXPECT_NE(text.find(name), std::string::npos) << text;
      EXPECT_NE(text.find("3D"), std::string::npos) << text;
      EXPECT_NE(text.find("cubical, octahedral, tetrahedral"), std::string::npos) << text;
    }
  }
  EXPECT_THROW(make_pattern("type = octahedral\ndispersion = 0.5\nsmoothing_length_ratio = 0.85", 2), InputError);
}

TEST(PatternModule, DispersionMustStayInsideTheKernel) {
  auto m = make_pattern("type = cubical\ndispersion = 2.5\nsmoothing_length_ratio = 0.85", 2);
  ASSERT_TRUE(m && m->pattern);
  auto g = kernel("gaussian");
  try {
    m->pattern->pattern(*g, "gaussian", 2);
    FAIL() << "dispersion 2.5 was accepted with support 2";
  } catch (const InputError& e) {
    const std::string text = e.diagnostics().format();
    EXPECT_NE(text.find("dispersion = 2.5"), std::string::npos) << text;
    EXPECT_NE(text.find("support"), std::string::npos) << text;
  }
}

TEST(PatternModule, SchemaRejectsOutOfRangeValues) {
  Diagnostics problems;
  EXPECT_EQ(make_pattern("type = cubical\ndispersion = 0.5\nsmoothing_length_ratio = 2", 2, &problems), nullptr);
  EXPECT_TRUE(problems.has_errors());
  Diagnostics more;
  EXPECT_EQ(make_pattern("type = cubical\ndispersion = 0\nsmoothing_length_ratio = 0.85", 2, &more), nullptr);
  EXPECT_TRUE(more.has_errors());
  Diagnostics choice;
  EXPECT_EQ(make_pattern("type = cubical\ndispersion = 0.5\nsmoothing_length_ratio = 0.85\nmasses = heavy", 2, &choice),
            nullptr);
  EXPECT_TRUE(choice.has_errors());
}
