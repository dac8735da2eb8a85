#pragma once
// SPH kernels. A kernel module describes the shape; the pair loops use a Kernel, a table built
// from that shape once, so no virtual call is made per particle pair.
#include <adaptsph/module.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace adaptsph {

/// The interface of modules in the `kernel` category:
///   W(r, h) = normalisation(d) / h^d * shape(r / h), zero for r / h >= support().
class ADAPTSPH_API KernelModule : public Module {
 public:
  ~KernelModule() override;  // out of line: one type_info in the framework, for dynamic_cast across libraries
  virtual double support() const = 0;                     ///< radius of the support, in units of h
  virtual double shape(double q) const = 0;               ///< w(q)
  virtual double shape_derivative(double q) const = 0;    ///< dw/dq
  virtual double normalisation(int dimension) const = 0;  ///< sigma_d, so that the integral of W is 1
};

/// A tabulated kernel for the pair loops.
class ADAPTSPH_API Kernel {
 public:
  Kernel(const KernelModule& shape, int dimension, int samples = 8192);

  double support() const { return support_; }
  int dimension() const { return dimension_; }

  /// W(r, h).
  double value(double r, double h) const {
    double q = r / h;
    return q >= support_ ? 0.0 : sigma_ / power(h) * lookup(w_, q);
  }
  /// (dW/dr) / r, so that grad_i W(x_i - x_j, h) = gradient_over_r(r, h) * (x_i - x_j).
  double gradient_over_r(double r, double h) const {
    double q = r / h;
    return q >= support_ ? 0.0 : sigma_ / (power(h) * h * h) * lookup(g_, q);
  }
  /// gradient_over_r from r^2, for pair loops: a pair beyond the support costs a multiplication,
  /// one inside it one square root and one division (none when 1 / h is passed in). Rounding may
  /// put q a hair past the support for r just inside it; the table's last entries cover that.
  /// The table's numbers are held by value, so a pair loop keeps them in registers (through a
  /// Kernel&, every store to a double could have changed them, and the compiler reloads them).
  template <int D>
  struct PairGradient {
    const double* table;
    double support, sigma, inverse_step;
    double operator()(double r2, double h) const { return (*this)(r2, h, 1.0 / h); }
    /// With 1 / h known (a pair of equal h: the particle's own), saving the division.
    double operator()(double r2, double h, double inverse) const {
      const double reach = support * h;
      if (!(r2 < reach * reach)) return 0.0;
      return inside(r2, inverse);
    }
    /// The same for a pair known to lie inside the support (r2 < (support h)^2), h = 1 / inverse.
    double inside(double r2, double inverse) const { return at(std::sqrt(r2) * inverse, inverse); }
    /// The same from q = r / h (q < support), for loops that take the square roots of many pairs first.
    double at(double q, double inverse) const {
      const double inverse2 = inverse * inverse;
      const double s = q * inverse_step;
      const auto k = static_cast<std::int64_t>(s);  // s >= 0; a signed conversion is one instruction
      const double f = s - static_cast<double>(k);
      const double g = table[k] + f * (table[k + 1] - table[k]);
      return sigma * (D == 2 ? inverse2 * inverse2 : inverse2 * inverse2 * inverse) * g;
    }
  };
  template <int D>
  PairGradient<D> pair_gradient() const {
    return {g_.data(), support_, sigma_, inverse_step_};
  }

 private:
  double power(double h) const { return dimension_ == 2 ? h * h : h * h * h; }
  double lookup(const std::vector<double>& t, double q) const {
    double s = q * inverse_step_;
    auto k = static_cast<std::size_t>(s);
    double f = s - static_cast<double>(k);
    return t[k] + f * (t[k + 1] - t[k]);
  }

  int dimension_;
  double support_, sigma_, inverse_step_;
  std::vector<double> w_;  ///< w(q) at q_k = k * step
  std::vector<double> g_;  ///< w'(q) / q at q_k (finite at 0 for smooth kernels)
};

}  // namespace adaptsph
