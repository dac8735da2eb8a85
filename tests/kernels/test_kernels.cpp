// The SPH kernels (modules/kernels) and the Kernel table (framework/src/model/kernel.cpp).
//
// The modules are loaded from the built library through ModuleLoader/Registry, as a deck's
// [Kernel] block loads them. For every kernel and dimension 2 and 3:
//   - the integral of W over its support is 1 (analytic shape and table),
//   - the gradient integrates to 0 and its first moment int x dW/dx dV is -1 (plus, for a kernel
//     cut off with a jump, the surface term W(R^-) V(R); see FirstMomentRadial),
//   - dW/dr matches central finite differences of W,
//   - W and grad W vanish exactly outside the support, W > 0 inside,
//   - the table matches the analytic kernel, and W(r, h) = W(r/h, 1) / h^d.
// Each test prints its measured error ("[measured] ..."); tolerances are stated where used.
#include "../support/registry.hpp"

#include <adaptsph/kernel.hpp>
#include <adaptsph/module_loader.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace adaptsph;

namespace {

using std::numbers::pi;

const std::vector<std::string> kKernels = {"gaussian", "cubic_spline", "wendland_c2", "wendland_c4"};

Registry& registry() {
  return adaptsph::testing::loaded_registry(
      {{"kernel", "gaussian"}, {"kernel", "cubic_spline"}, {"kernel", "wendland_c2"}, {"kernel", "wendland_c4"}});
}

struct Created {
  ModulePtr module;
  const KernelModule* kernel = nullptr;
};

Created create(const std::string& name, int dimension) {
  Created c;
  const ModuleEntry* e = registry().find("kernel", name);
  if (!e) return c;
  static const Params no_params;
  c.module = registry().create(*e, ModuleArgs{no_params, "Kernel", "Kernel", dimension});
  c.kernel = dynamic_cast<const KernelModule*>(c.module.get());
  return c;
}

double surface_area_unit(int d) { return d == 2 ? 2 * pi : 4 * pi; }          // S_d: |unit sphere|
double ball_volume(int d, double r) { return d == 2 ? pi * r * r : 4.0 / 3.0 * pi * r * r * r; }
double power(double x, int d) { return d == 2 ? x * x : x * x * x; }

/// int_0^R f(r) S_d r^(d-1) dr by composite 4-point Gauss-Legendre on `intervals` equal pieces.
/// With 8192 pieces on [0, 2h] the breakpoints include the table nodes and q = 1 (the cubic
/// spline's joint), so every piece sees a smooth integrand; the rule is then exact to ~1e-15.
template <class F>
double radial_integral(F f, int d, double R, int intervals = 8192) {
  static const double x[4] = {-0.861136311594052575, -0.339981043584856265, 0.339981043584856265,
                              0.861136311594052575};
  static const double w[4] = {0.347854845137453857, 0.652145154862546143, 0.652145154862546143,
                              0.347854845137453857};
  const double step = R / intervals;
  double sum = 0;
  for (int k = 0; k < intervals; ++k) {
    const double mid = (k + 0.5) * step;
    double piece = 0;
    for (int j = 0; j < 4; ++j) {
      const double r = mid + 0.5 * step * x[j];
      piece += w[j] * f(r) * (d == 2 ? r : r * r);
    }
    sum += piece;
  }
  return sum * 0.5 * step * surface_area_unit(d);
}

/// The analytic kernel from the module's formulas.
struct Analytic {
  const KernelModule& m;
  int d;
  double sigma() const { return m.normalisation(d); }
  double value(double r, double h) const { return sigma() / power(h, d) * m.shape(r / h); }
  double dwdr(double r, double h) const { return sigma() / (power(h, d) * h) * m.shape_derivative(r / h); }
};

/// w''(0) = lim w'(q)/q, by hand from each formula.
double curvature_at_zero(const std::string& name) {
  if (name == "gaussian") return -2.0;
  if (name == "cubic_spline") return -3.0;
  if (name == "wendland_c2") return -5.0;
  if (name == "wendland_c4") return -14.0 / 3.0;
  return std::numeric_limits<double>::quiet_NaN();
}

struct Case {
  std::string kernel;
  int dimension;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.kernel << " " << c.dimension << "D"; }

class KernelTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    created_ = create(GetParam().kernel, GetParam().dimension);
    ASSERT_NE(created_.module, nullptr) << "kernel/" << GetParam().kernel << " is not registered";
    ASSERT_NE(created_.kernel, nullptr) << "kernel/" << GetParam().kernel << " is not a KernelModule";
    table_ = std::make_unique<Kernel>(*created_.kernel, GetParam().dimension);
  }
  const KernelModule& module() const { return *created_.kernel; }
  int d() const { return GetParam().dimension; }
  Analytic analytic() const { return Analytic{module(), d()}; }
  const Kernel& table() const { return *table_; }
  double R() const { return module().support(); }
  std::string label() const { return GetParam().kernel + " " + std::to_string(d()) + "D"; }
  void measured(const char* what, double value) const {
    std::printf("[measured] %-14s %s: %.3e\n", label().c_str(), what, value);
  }

 private:
  Created created_;
  std::unique_ptr<Kernel> table_;
};

// Tolerance 1e-6 (the quadrature itself is exact to ~1e-14): int W dV = 1 with h = 1 and with
// h = 0.37 (the normalisation must carry the 1/h^d).
TEST_P(KernelTest, AnalyticKernelIntegratesToOne) {
  for (double h : {1.0, 0.37}) {
    const Analytic a = analytic();
    const double integral = radial_integral([&](double r) { return a.value(r, h); }, d(), R() * h);
    EXPECT_NEAR(integral, 1.0, 1e-6) << label() << ", h = " << h;
    if (h == 1.0) measured("|int W - 1| analytic", std::abs(integral - 1.0));
  }
}

TEST_P(KernelTest, TableIntegratesToOne) {
  for (double h : {1.0, 0.37}) {
    const double integral = radial_integral([&](double r) { return table().value(r, h); }, d(), R() * h);
    EXPECT_NEAR(integral, 1.0, 1e-6) << label() << ", h = " << h;
    if (h == 1.0) measured("|int W - 1| table", std::abs(integral - 1.0));
  }
}

// int x dW/dx dV = (1/d) int r dW/dr dV. By parts this is -int W dV + W(R^-) V(R): -1 for a
// kernel that is continuous at its cut (the cubic spline and Wendland functions vanish there),
// -1 + e^-4 sigma_d V(2) for the truncated Gaussian (-0.9254 in 2D, -0.8845 in 3D): a gradient
// sum with the cut-off gradient misses the delta function of the jump. Tolerance 1e-6.
TEST_P(KernelTest, FirstMomentRadial) {
  const Analytic a = analytic();
  const double h = 0.8;
  const double surface = a.value(std::nextafter(R() * h, 0.0), h) * ball_volume(d(), R() * h);
  const double expected = -1.0 + surface;
  if (GetParam().kernel != "gaussian") {
    EXPECT_LT(surface, 1e-12) << label() << ": W does not vanish at the cut";
  }
  const double from_module =
      radial_integral([&](double r) { return r * a.dwdr(r, h); }, d(), R() * h) / d();
  const double from_table =
      radial_integral([&](double r) { return r * r * table().gradient_over_r(r, h); }, d(), R() * h) / d();
  EXPECT_NEAR(from_module, expected, 1e-6) << label();
  EXPECT_NEAR(from_table, expected, 1e-6) << label();
  measured("first moment", from_table);
  measured("|1st mom. err| analytic", std::abs(from_module - expected));
  measured("|1st mom. err| table", std::abs(from_table - expected));
}

// On a Cartesian grid of cell centres symmetric about the origin, sum grad W dV over the support
// with the table's gradient_over_r: 0 to 1e-6 (1/h units) by symmetry. The same sums give int W dV
// and the first moment of each component, which must agree with the radial values above; the cut
// at r = 2h runs through grid cells, so these are checked to 1e-4 for the Gaussian, whose
// integrand jumps there (measured ~8e-6), and to 1e-6 for the kernels that vanish smoothly at
// the cut (measured < 1e-7).
TEST_P(KernelTest, CartesianGridGradientIntegrals) {
  const double h = 1.0;
  const int n = d() == 2 ? 2000 : 200;  // cells per axis over [-R h, R h]
  const double dx = 2 * R() * h / n, dv = power(dx, d());
  const Analytic a = analytic();
  const double expected_moment = -1.0 + a.value(std::nextafter(R() * h, 0.0), h) * ball_volume(d(), R() * h);
  double grad[3] = {0, 0, 0}, moment[3] = {0, 0, 0}, integral = 0;
  auto at = [&](int i) { return -R() * h + (i + 0.5) * dx; };
  const int nz = d() == 3 ? n : 1;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double x[3] = {at(i), at(j), d() == 3 ? at(k) : 0.0};
        const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const double g = table().gradient_over_r(r, h);
        integral += table().value(r, h);
        for (int c = 0; c < d(); ++c) {
          grad[c] += g * x[c];
          moment[c] += x[c] * g * x[c];
        }
      }
    }
  }
  const double moment_tolerance = GetParam().kernel == "gaussian" ? 1e-4 : 1e-6;
  double worst_grad = 0, worst_moment = 0;
  for (int c = 0; c < d(); ++c) {
    EXPECT_NEAR(grad[c] * dv, 0.0, 1e-6) << label() << ", component " << c;
    EXPECT_NEAR(moment[c] * dv, expected_moment, moment_tolerance) << label() << ", component " << c;
    worst_grad = std::max(worst_grad, std::abs(grad[c] * dv));
    worst_moment = std::max(worst_moment, std::abs(moment[c] * dv - expected_moment));
  }
  EXPECT_NEAR(integral * dv, 1.0, moment_tolerance) << label();
  measured("|int grad W| grid", worst_grad);
  measured("|1st mom. err| grid", worst_moment);
  measured("|int W - 1| grid", std::abs(integral * dv - 1.0));
}

// dW/dr against central differences of W at 2000 radii in (0, R h), h = 0.7:
//  - FD of the analytic W (step 1e-4 h, truncation error ~1e-9) against the module's dW/dr and
//    against the table's r * gradient_over_r: 1e-5 of max |dW/dr|;
//  - FD of the table's value() (step 1e-3 h, about 4 table cells, so the FD sees the slope of
//    more than one interpolation piece; measured error ~1e-5, the table's interpolation error
//    over the step) against the table's gradient: 5e-5 of max |dW/dr|.
// Radii within a step of the cut are skipped (the Gaussian jumps there).
TEST_P(KernelTest, GradientMatchesFiniteDifferences) {
  const double h = 0.7;
  const Analytic a = analytic();
  double scale = 0;  // max |dW/dr|
  for (int i = 0; i <= 20000; ++i) scale = std::max(scale, std::abs(a.dwdr(R() * h * i / 20000.0, h)));
  ASSERT_GT(scale, 0);
  double err_module = 0, err_table = 0, err_table_fd = 0;
  const double fine = 1e-4 * h, coarse = 1e-3 * h;
  for (int i = 1; i < 2000; ++i) {
    const double r = R() * h * i / 2000.0;
    if (r > fine && r + fine < R() * h) {
      const double fd = (a.value(r + fine, h) - a.value(r - fine, h)) / (2 * fine);
      err_module = std::max(err_module, std::abs(a.dwdr(r, h) - fd) / scale);
      err_table = std::max(err_table, std::abs(table().gradient_over_r(r, h) * r - fd) / scale);
    }
    if (r > coarse && r + coarse < R() * h) {
      const double fd = (table().value(r + coarse, h) - table().value(r - coarse, h)) / (2 * coarse);
      err_table_fd = std::max(err_table_fd, std::abs(table().gradient_over_r(r, h) * r - fd) / scale);
    }
  }
  EXPECT_LT(err_module, 1e-5) << label() << ": shape_derivative does not match shape";
  EXPECT_LT(err_table, 1e-5) << label() << ": the table's gradient does not match W";
  EXPECT_LT(err_table_fd, 5e-5) << label() << ": the table's gradient does not match its own value()";
  measured("FD err module", err_module);
  measured("FD err table grad", err_table);
  measured("FD err table/table", err_table_fd);
}

// Exactly 0 at r >= R h (also far out and at infinity), positive inside, for several h.
TEST_P(KernelTest, CompactSupport) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(module().shape(R()), 0.0);
  EXPECT_EQ(module().shape_derivative(R()), 0.0);
  EXPECT_EQ(table().support(), R());
  for (double h : {1e-3, 0.5, 1.0, 3.7}) {
    const double edge = R() * h;
    for (double r : {edge, std::nextafter(edge, inf), 1.0001 * edge, 1.5 * edge, 1e3 * edge, inf}) {
      EXPECT_EQ(table().value(r, h), 0.0) << label() << ", r = " << r << ", h = " << h;
      EXPECT_EQ(table().gradient_over_r(r, h), 0.0) << label() << ", r = " << r << ", h = " << h;
    }
    std::vector<double> inside;
    for (int i = 0; i < 10000; ++i) inside.push_back(edge * i / 10000.0);
    inside.push_back(std::nextafter(edge, 0.0));
    inside.push_back(edge * (1 - 1e-12));
    for (double r : inside) {
      if (r / h >= R()) continue;  // rounding can put nextafter(R h) on the cut
      EXPECT_GT(table().value(r, h), 0.0) << label() << ", r = " << r << ", h = " << h;
      EXPECT_GT(analytic().value(r, h), 0.0) << label() << ", r = " << r << ", h = " << h;
    }
  }
}

// The pair loops' form from r^2 (Kernel::PairGradient) is the same gradient (to a few ulp: it
// multiplies by 1/h where the other divides by h), the same with 1/h passed in, and 0 on and past
// the support.
TEST_P(KernelTest, GradientFromTheSquaredDistance) {
  const double inf = std::numeric_limits<double>::infinity();
  auto pair = [&](double r2, double h, double inverse) {
    return d() == 2 ? table().pair_gradient<2>()(r2, h, inverse) : table().pair_gradient<3>()(r2, h, inverse);
  };
  for (double h : {1e-3, 0.5, 1.0, 3.7}) {
    const double edge = R() * h;
    for (double r : {edge, std::nextafter(edge, inf), 1.5 * edge, inf})
      EXPECT_EQ(pair(r * r, h, 1.0 / h), 0.0) << label() << ", r = " << r << ", h = " << h;
    const double scale = std::abs(table().gradient_over_r(0.0, h));
    for (int i = 0; i <= 10000; ++i) {
      const double r = i < 10000 ? edge * i / 10000.0 : std::nextafter(edge, 0.0);
      const double g = d() == 2 ? table().pair_gradient<2>()(r * r, h) : table().pair_gradient<3>()(r * r, h);
      EXPECT_EQ(g, pair(r * r, h, 1.0 / h)) << label() << ", r = " << r << ", h = " << h;
      EXPECT_NEAR(g, table().gradient_over_r(r, h), 1e-13 * scale) << label() << ", r = " << r << ", h = " << h;
    }
  }
}

// Table against analytic at 100003 radii not aligned with the table nodes, up to the cut:
//   |W_table - W| <= 1e-6 W(0),  |dW/dr_table - dW/dr| <= 1e-6 max |dW/dr|,
//   |g_table - g| <= 1e-6 |g(0)| for g = (dW/dr)/r, and g(0) = sigma w''(0) to 1e-9 relative.
TEST_P(KernelTest, TableMatchesAnalytic) {
  const Analytic a = analytic();
  const double h = 1.3;
  const double w0 = a.value(0, h);
  const double g0 = a.sigma() / (power(h, d()) * h * h) * curvature_at_zero(GetParam().kernel);
  double scale = 0;
  for (int i = 0; i <= 20000; ++i) scale = std::max(scale, std::abs(a.dwdr(R() * h * i / 20000.0, h)));
  double err_w = 0, err_dw = 0, err_g = 0;
  std::vector<double> radii;
  for (int i = 0; i < 100003; ++i) radii.push_back(R() * h * i / 100003.0);
  radii.push_back(std::nextafter(R() * h, 0.0));
  for (double r : radii) {
    if (r / h >= R()) continue;
    err_w = std::max(err_w, std::abs(table().value(r, h) - a.value(r, h)) / w0);
    err_dw = std::max(err_dw, std::abs(table().gradient_over_r(r, h) * r - a.dwdr(r, h)) / scale);
    if (r > 0) err_g = std::max(err_g, std::abs(table().gradient_over_r(r, h) - a.dwdr(r, h) / r) / std::abs(g0));
  }
  EXPECT_LT(err_w, 1e-6) << label();
  EXPECT_LT(err_dw, 1e-6) << label();
  EXPECT_LT(err_g, 1e-6) << label();
  EXPECT_NEAR(table().gradient_over_r(0, h), g0, 1e-9 * std::abs(g0)) << label() << ": w'(q)/q at q = 0";
  measured("table err W/W(0)", err_w);
  measured("table err dW/dr", err_dw);
  measured("table err g/g(0)", err_g);
  measured("g(0) rel err", std::abs(table().gradient_over_r(0, h) / g0 - 1));
}

// W(r, h) = W(r/h, 1) / h^d and (dW/dr)/r (r, h) = (dW/dr)/r (r/h, 1) / h^(d+2), for the table
// and the analytic kernel, to 1e-12 relative (only rounding of the powers of h differs).
TEST_P(KernelTest, ScalesWithSmoothingLength) {
  const Analytic a = analytic();
  for (double h : {1e-3, 0.25, 2.5, 40.0}) {
    for (int i = 0; i < 200; ++i) {
      const double q = R() * i / 200.0, r = q * h;
      if (r / h >= R()) continue;
      const double w1 = table().value(r / h, 1.0), g1 = table().gradient_over_r(r / h, 1.0);
      EXPECT_NEAR(table().value(r, h), w1 / power(h, d()), 1e-12 * std::abs(w1) / power(h, d()));
      EXPECT_NEAR(table().gradient_over_r(r, h), g1 / (power(h, d()) * h * h),
                  1e-12 * std::abs(g1) / (power(h, d()) * h * h));
      const double aw1 = a.value(r / h, 1.0);
      EXPECT_NEAR(a.value(r, h), aw1 / power(h, d()), 1e-12 * std::abs(aw1) / power(h, d()));
    }
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const auto& k : kKernels)
    for (int d : {2, 3}) out.push_back({k, d});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return i.param.kernel + "_" + std::to_string(i.param.dimension) + "D";
                         });

TEST(KernelModules, RegisteredInTheKernelFamily) {
  std::vector<std::string> names = registry().names("kernel");
  for (const auto& k : kKernels) {
    EXPECT_NE(std::find(names.begin(), names.end(), k), names.end()) << k;
    const ModuleEntry* e = registry().find("kernel", k);
    ASSERT_NE(e, nullptr) << k;
    EXPECT_NE(e->library_file.find("libadaptsph_kernels.so"), std::string::npos) << e->library_file;
    EXPECT_FALSE(e->schema.doc.empty()) << k;
    EXPECT_NE(e->schema.doc.find("support 2h"), std::string::npos) << k << ": " << e->schema.doc;
    EXPECT_TRUE(e->schema.params.empty()) << k;
  }
}

TEST(KernelModules, NoNormalisationOutsideTwoAndThreeDimensions) {
  for (const auto& k : kKernels) {
    Created c = create(k, 2);
    ASSERT_NE(c.kernel, nullptr) << k;
    EXPECT_THROW(c.kernel->normalisation(1), std::invalid_argument) << k;
    EXPECT_THROW(Kernel(*c.kernel, 1), std::invalid_argument) << k;
  }
}

/// A kernel module with numbers set by the test, for the table's validation.
class Fake : public KernelModule {
 public:
  double support_ = 2, sigma_ = 1, slope_at_zero_ = 0;
  double support() const override { return support_; }
  double shape(double q) const override { return q < support_ ? 1 - q * q / 4 + slope_at_zero_ * q : 0; }
  double shape_derivative(double q) const override { return q < support_ ? -q / 2 + slope_at_zero_ : 0; }
  double normalisation(int) const override { return sigma_; }
};

std::string refusal(const Fake& f, int dimension = 2, int samples = 8192) {
  try {
    Kernel k(f, dimension, samples);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(KernelTable, RefusesBadKernelNumbers) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Fake good;
  EXPECT_EQ(refusal(good), "(accepted)");
  for (double s : {0.0, -1.0, nan, inf}) {
    Fake f;
    f.support_ = s;
    EXPECT_NE(refusal(f).find("support must be a positive finite number"), std::string::npos) << refusal(f);
  }
  for (double sigma : {0.0, -2.0, nan, inf}) {
    Fake f;
    f.sigma_ = sigma;
    EXPECT_NE(refusal(f).find("normalisation in 2D must be a positive finite number"), std::string::npos)
        << refusal(f);
  }
  Fake cone;
  cone.slope_at_zero_ = -0.3;  // w'(0) != 0: grad W is singular at r = 0
  EXPECT_NE(refusal(cone).find("no finite limit at q = 0"), std::string::npos) << refusal(cone);
  EXPECT_NE(refusal(good, 4).find("dimension must be 2 or 3"), std::string::npos) << refusal(good, 4);
  EXPECT_NE(refusal(good, 2, 3).find("at least 16 samples"), std::string::npos) << refusal(good, 2, 3);
}

// q * inverse_step can round up to the last node for q just below the support; the entry past the
// end makes that lookup safe and it returns the limit from inside.
TEST(KernelTable, LookupJustBelowTheSupportIsSafe) {
  Fake f;
  f.support_ = 2.0 / 3.0;  // an inexact step
  for (int samples : {16, 17, 1000, 8192}) {
    Kernel k(f, 3, samples);
    const double q = std::nextafter(f.support_, 0.0);
    EXPECT_NEAR(k.value(q, 1.0), f.shape(q), 1e-3) << samples;
    EXPECT_TRUE(std::isfinite(k.gradient_over_r(q, 1.0))) << samples;
  }
}

}  // namespace
