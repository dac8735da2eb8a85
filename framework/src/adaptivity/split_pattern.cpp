// Split patterns and their mass fractions (paper Sect. 3.1, eqs. 18-28).
//
// Every entry of C, b and A is an overlap integral I(d; h1, h2) = int W(x, h1) W(x - d, h2) dx of
// two radial kernels; it depends only on the distance d of the centres, so each distinct distance
// of a pattern is integrated once.
//   2D: polar coordinates (r, theta) around the first centre. For each r, theta runs over the arc
//       inside the second kernel's support, split where the arc crosses its joint circle; both
//       limits are acos of a smooth function of r, so the r-integrand behaves like sqrt(r - r*)
//       where an arc becomes tangent to a circle. The r-pieces end exactly there, and the
//       substitution r = a + (b - a) sin^2(pi t / 2) makes such an end smooth in t.
//   3D: the distances (r1, r2) to both centres: dV = 2 pi r1 r2 / d dr1 dr2 on the triangle-
//       inequality region |r1 - r2| <= d <= r1 + r2, cut by the supports. The integrand is smooth
//       and the limits piecewise linear, so plain Gauss-Legendre per piece converges geometrically.
#include <adaptsph/diagnostics.hpp>
#include <adaptsph/refinement.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace adaptsph {

RefinementPatternModule::~RefinementPatternModule() = default;

namespace {

constexpr int kMaxOrder = 128;

struct Rule {
  std::vector<double> x, w;  ///< nodes and weights on [0, 1]
};

/// Gauss-Legendre rules of every order up to kMaxOrder, by Newton's method on P_n.
const Rule& gauss_legendre(int n) {
  static const std::vector<Rule> rules = [] {
    std::vector<Rule> all(kMaxOrder + 1);
    for (int m = 1; m <= kMaxOrder; ++m) {
      Rule& r = all[m];
      r.x.resize(m);
      r.w.resize(m);
      for (int i = 0; i < m; ++i) {
        double z = std::cos(std::numbers::pi * (i + 0.75) / (m + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; ++it) {
          double p0 = 1.0, p1 = z;
          for (int k = 2; k <= m; ++k) {
            double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
            p0 = p1;
            p1 = p2;
          }
          dp = m * (z * p1 - p0) / (z * z - 1.0);
          double dz = p1 / dp;
          z -= dz;
          if (std::abs(dz) < 1e-16) break;
        }
        r.x[i] = 0.5 * (1.0 - z);
        r.w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // = (2 / ((1 - z^2) P_n'^2)) / 2 on [0, 1]
      }
    }
    return all;
  }();
  if (n < 1 || n > kMaxOrder)
    throw std::invalid_argument("Gauss-Legendre order " + std::to_string(n) + " outside 1.." +
                                std::to_string(kMaxOrder));
  return rules[n];
}

/// W(r, h) of one kernel at one h, with the radii where the integrand may stop being smooth.
struct Scaled {
  const KernelModule& kernel;
  double inv_h, factor, radius;
  Scaled(const KernelModule& k, int dimension, double h)
      : kernel(k), inv_h(1.0 / h), factor(k.normalisation(dimension) / std::pow(h, dimension)),
        radius(k.support() * h) {}
  double operator()(double r) const { return r >= radius ? 0.0 : factor * kernel.shape(r * inv_h); }
  double joint() const { return 0.5 * radius; }
};

/// Sorted, distinct breakpoints of [0, top] (values outside it dropped).
std::vector<double> pieces(std::vector<double> points, double top) {
  std::vector<double> out = {0.0, top};
  for (double p : points)
    if (p > 0.0 && p < top) out.push_back(p);
  std::sort(out.begin(), out.end());
  const double tiny = 1e-13 * top;
  out.erase(std::unique(out.begin(), out.end(), [tiny](double a, double b) { return b - a < tiny; }), out.end());
  return out;
}

/// int_0^R S_d r^(d-1) W1(r) W2(r) dr, both kernels centred at the same point.
double concentric(const Scaled& w1, const Scaled& w2, int dimension, const Rule& g) {
  const auto br = pieces({w1.joint(), w2.joint(), w2.radius}, std::min(w1.radius, w2.radius));
  double sum = 0.0;
  for (std::size_t s = 0; s + 1 < br.size(); ++s) {
    const double a = br[s], len = br[s + 1] - a;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const double r = a + len * g.x[i];
      sum += g.w[i] * len * (dimension == 2 ? r : r * r) * w1(r) * w2(r);
    }
  }
  return (dimension == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi) * sum;
}

double overlap_2d(const Scaled& w1, const Scaled& w2, double d, const Rule& g) {
  const double r2 = w2.radius, j2 = w2.joint();
  const auto br = pieces({w1.joint(), d, std::abs(d - r2), d + r2, std::abs(d - j2), d + j2}, w1.radius);
  // The angle at which the circle of radius r around centre 1 meets the circle of radius rho
  // around centre 2; 0 when it passes outside, pi when it lies inside.
  auto meets = [d](double r, double rho) {
    const double c = (r * r + d * d - rho * rho) / (2.0 * r * d);
    return c >= 1.0 ? 0.0 : c <= -1.0 ? std::numbers::pi : std::acos(c);
  };
  auto arc = [&](double r, double t0, double t1) {
    double s = 0.0;
    const double len = t1 - t0;
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      const double t = t0 + len * g.x[k];
      s += g.w[k] * w2(std::sqrt(std::max(0.0, r * r + d * d - 2.0 * r * d * std::cos(t))));
    }
    return s * len;
  };
  double sum = 0.0;
  for (std::size_t s = 0; s + 1 < br.size(); ++s) {
    const double a = br[s], len = br[s + 1] - a, mid = a + 0.5 * len;
    if (mid <= d - r2 || mid >= d + r2) continue;  // this annulus misses the second support
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      // r - a ~ t^2 near t = 0 and b - r ~ (1 - t)^2 near t = 1: sqrt(r - a), sqrt(b - r) are
      // smooth in t.
      const double sn = std::sin(0.5 * std::numbers::pi * g.x[i]);
      const double r = a + len * sn * sn, jacobian = len * 0.5 * std::numbers::pi * std::sin(std::numbers::pi * g.x[i]);
      if (r <= 0.0) continue;
      const double t_joint = meets(r, j2), t_cut = meets(r, r2);
      const double inner = arc(r, 0.0, t_joint) + (t_cut > t_joint ? arc(r, t_joint, t_cut) : 0.0);
      sum += g.w[i] * jacobian * r * w1(r) * inner;
    }
  }
  return 2.0 * sum;  // theta in [0, pi] covers half the plane
}

double overlap_3d(const Scaled& w1, const Scaled& w2, double d, const Rule& g) {
  const double r2 = w2.radius, j2 = w2.joint();
  const auto br = pieces({w1.joint(), d, d + r2, r2 - d, d - r2, d + j2, j2 - d, d - j2}, w1.radius);
  auto shell = [&](double lo, double hi) {  // int_lo^hi r W2(r) dr
    double s = 0.0;
    const double len = hi - lo;
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      const double r = lo + len * g.x[k];
      s += g.w[k] * r * w2(r);
    }
    return s * len;
  };
  double sum = 0.0;
  for (std::size_t s = 0; s + 1 < br.size(); ++s) {
    const double a = br[s], len = br[s + 1] - a;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const double r = a + len * g.x[i];
      const double lo = std::abs(r - d), hi = std::min(r + d, r2);
      if (hi <= lo) continue;
      double inner;
      if (lo < j2 && j2 < hi)
        inner = shell(lo, j2) + shell(j2, hi);
      else
        inner = shell(lo, hi);
      sum += g.w[i] * len * r * w1(r) * inner;
    }
  }
  return 2.0 * std::numbers::pi / d * sum;
}

void check_dimension(int dimension) {
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("split patterns exist in 2D and 3D, not in " + std::to_string(dimension) + "D");
}

double distance(const Offset& a, const Offset& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/// C, b and A of eqs. 25-27 for a parent of unit h; each distinct distance is integrated once.
struct Quadratic {
  double C = 0.0;
  Eigen::VectorXd b;
  Eigen::MatrixXd A;
};

Quadratic assemble(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets, double alpha) {
  check_dimension(dimension);
  if (offsets.empty()) throw std::invalid_argument("a split pattern needs at least one child");
  if (!(alpha > 0.0)) throw std::invalid_argument("the smoothing length ratio alpha must be positive");
  std::vector<std::pair<double, double>> parent_child, child_child;  // (distance, integral)
  auto cached = [&](std::vector<std::pair<double, double>>& cache, double dist, double h1) {
    for (const auto& [d, v] : cache)
      if (std::abs(d - dist) <= 1e-13 * (1.0 + dist)) return v;
    const double v = kernel_overlap(kernel, dimension, dist, h1, alpha);
    cache.emplace_back(dist, v);
    return v;
  };
  const Offset parent = {0.0, 0.0, 0.0};
  const auto n = static_cast<Eigen::Index>(offsets.size());
  Quadratic q;
  q.C = kernel_overlap(kernel, dimension, 0.0, 1.0, 1.0);
  q.b.resize(n);
  q.A.resize(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    q.b[r] = cached(parent_child, distance(parent, offsets[r]), 1.0);
    for (Eigen::Index s = 0; s <= r; ++s) q.A(r, s) = q.A(s, r) = cached(child_child, distance(offsets[r], offsets[s]), alpha);
  }
  return q;
}

double smallest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

double smallest_lambda(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets, double alpha) {
  return smallest(optimal_mass_fractions(kernel, dimension, offsets, alpha));
}

}  // namespace

std::vector<std::string> pattern_names(int dimension) {
  check_dimension(dimension);
  if (dimension == 2) return {"cubical", "hexagonal", "triangular"};
  return {"cubical", "octahedral", "tetrahedral"};
}

std::vector<Offset> pattern_offsets(const std::string& pattern, int dimension, double eps, bool centre) {
  const auto names = pattern_names(dimension);
  if (std::find(names.begin(), names.end(), pattern) == names.end())
    throw std::invalid_argument("there is no " + std::to_string(dimension) + "D split pattern '" + pattern +
                                "'; patterns in " + std::to_string(dimension) + "D: " + join(names));
  if (!(eps > 0.0)) throw std::invalid_argument("the dispersion eps of a split pattern must be positive");
  std::vector<Offset> out;
  if (centre) out.push_back({0.0, 0.0, 0.0});
  const double half = 0.5 * eps;
  if (pattern == "cubical") {
    if (dimension == 2) {
      for (double y : {-half, half})
        for (double x : {-half, half}) out.push_back({x, y, 0.0});
    } else {
      for (double z : {-half, half})
        for (double y : {-half, half})
          for (double x : {-half, half}) out.push_back({x, y, z});
    }
  } else if (pattern == "triangular" || pattern == "hexagonal") {
    const int n = pattern == "triangular" ? 3 : 6;
    const double start = pattern == "triangular" ? 0.5 * std::numbers::pi : 0.0;
    for (int k = 0; k < n; ++k) {
      const double t = start + 2.0 * std::numbers::pi * k / n;
      out.push_back({half * std::cos(t), half * std::sin(t), 0.0});
    }
  } else if (pattern == "tetrahedral") {
    const double c = half / std::sqrt(3.0);
    for (const Offset& v : {Offset{c, c, c}, Offset{c, -c, -c}, Offset{-c, c, -c}, Offset{-c, -c, c}}) out.push_back(v);
  } else {  // octahedral
    for (int axis = 0; axis < 3; ++axis)
      for (double s : {half, -half}) {
        Offset v = {0.0, 0.0, 0.0};
        v[axis] = s;
        out.push_back(v);
      }
  }
  return out;
}

double kernel_overlap(const KernelModule& kernel, int dimension, double distance, double h1, double h2, int order) {
  check_dimension(dimension);
  if (!(h1 > 0.0) || !(h2 > 0.0)) throw std::invalid_argument("kernel_overlap: smoothing lengths must be positive");
  const Rule& g = gauss_legendre(order);
  const Scaled w1(kernel, dimension, h1), w2(kernel, dimension, h2);
  const double d = std::abs(distance);
  if (d >= w1.radius + w2.radius) return 0.0;
  // Below this the centres coincide to rounding; the concentric formula is then the exact limit.
  if (d <= 1e-12 * std::min(h1, h2)) return concentric(w1, w2, dimension, g);
  return dimension == 2 ? overlap_2d(w1, w2, d, g) : overlap_3d(w1, w2, d, g);
}

double density_disturbance(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets, double alpha,
                           const std::vector<double>& lambda) {
  if (lambda.size() != offsets.size())
    throw std::invalid_argument("density_disturbance: " + std::to_string(lambda.size()) + " mass fractions for " +
                                std::to_string(offsets.size()) + " children");
  const Quadratic q = assemble(kernel, dimension, offsets, alpha);
  const Eigen::Map<const Eigen::VectorXd> l(lambda.data(), static_cast<Eigen::Index>(lambda.size()));
  return q.C - 2.0 * l.dot(q.b) + l.dot(q.A * l);
}

std::vector<double> optimal_mass_fractions(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                                           double alpha) {
  const Quadratic q = assemble(kernel, dimension, offsets, alpha);
  const auto n = q.b.size();
  // KKT system of min C - 2 l.b + l.A.l subject to sum l = 1:  A l + mu 1 = b,  1.l = 1.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
  kkt.topLeftCorner(n, n) = q.A;
  kkt.topRightCorner(n, 1).setOnes();
  kkt.bottomLeftCorner(1, n).setOnes();
  Eigen::VectorXd rhs(n + 1);
  rhs << q.b, 1.0;
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  return std::vector<double>(sol.data(), sol.data() + n);
}

double positive_mass_boundary(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                              double lower, double upper, double tolerance) {
  double f_lower = smallest_lambda(kernel, dimension, offsets, lower);
  const double f_upper = smallest_lambda(kernel, dimension, offsets, upper);
  if ((f_lower > 0.0) == (f_upper > 0.0))
    throw std::invalid_argument("positive_mass_boundary: the smallest lambda has the same sign at both ends");
  while (upper - lower > tolerance) {
    const double mid = 0.5 * (lower + upper), f = smallest_lambda(kernel, dimension, offsets, mid);
    if ((f > 0.0) == (f_lower > 0.0))
      lower = mid, f_lower = f;
    else
      upper = mid;
  }
  return 0.5 * (lower + upper);
}

double nearest_positive_alpha(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                              double alpha, double lower, double upper, double* boundary) {
  constexpr double kStep = 0.01, kRound = 0.001;
  auto positive = [&](double a) { return smallest_lambda(kernel, dimension, offsets, a) > 0.0; };
  if (positive(alpha)) {
    if (boundary) *boundary = std::numeric_limits<double>::quiet_NaN();
    return alpha;
  }
  double best = std::numeric_limits<double>::quiet_NaN(), best_boundary = best;
  // Walk outwards in both directions; the first positive step brackets the nearest boundary.
  for (int dir : {+1, -1}) {
    double prev = alpha;
    for (double a = alpha + dir * kStep; dir > 0 ? a <= upper + 1e-12 : a >= lower - 1e-12; a += dir * kStep) {
      if (!std::isnan(best) && std::abs(a - alpha) > std::abs(best - alpha) + kStep) break;
      if (!positive(a)) {
        prev = a;
        continue;
      }
      const double edge = positive_mass_boundary(kernel, dimension, offsets, std::min(prev, a), std::max(prev, a));
      // Round away from the negative side, then make sure the rounded value is positive.
      double pick = dir > 0 ? std::ceil(edge / kRound) * kRound : std::floor(edge / kRound) * kRound;
      while (!positive(pick)) pick += dir * kRound;
      if (std::isnan(best) || std::abs(pick - alpha) < std::abs(best - alpha)) best = pick, best_boundary = edge;
      break;
    }
  }
  if (boundary) *boundary = best_boundary;
  return best;
}

}  // namespace adaptsph
