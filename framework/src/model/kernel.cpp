// The kernel table: w(q) and w'(q)/q sampled once from a kernel module, looked up with linear
// interpolation in the pair loops (kernel.hpp).
//
// Layout: samples + 2 entries at q_k = k * support / samples, k = 0 .. samples + 1.
//  - Entry `samples` (q = support) holds the limit from inside, w(support^-): the module's shape
//    is evaluated at nextafter(support, 0), so a kernel cut off with a jump (the truncated
//    Gaussian) is interpolated correctly right up to the cut instead of ramping down to 0 over
//    the last interval.
//  - Entry `samples + 1`, past the end, repeats it: for q just below support, q * inverse_step
//    may round up to `samples`, and lookup() then reads entries `samples` and `samples + 1`.
//  - At q = 0, w'(q)/q is taken as w'(eps)/eps with eps = 1e-6 of a table step (the module
//    interface has no separate limit). For a kernel with w'(0) = 0 and a smooth w this is
//    w''(0) + O(eps), exact to ~1e-10 relative. The same quotient at 2 eps must agree to 1e-6
//    relative; otherwise w'(0) != 0, grad W is singular at r = 0, and the kernel is refused.
// Values and gradients for q >= support are 0 in value() and gradient_over_r(), never read here.
#include <adaptsph/kernel.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptsph {

KernelModule::~KernelModule() = default;


namespace {

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

[[noreturn]] void refuse(const std::string& what) { throw std::invalid_argument("kernel table: " + what); }

}  // namespace

Kernel::Kernel(const KernelModule& shape, int dimension, int samples) : dimension_(dimension) {
  if (dimension != 2 && dimension != 3) refuse("the spatial dimension must be 2 or 3, not " + std::to_string(dimension));
  if (samples < 16) refuse("at least 16 samples are needed, not " + std::to_string(samples));

  support_ = shape.support();
  if (!(std::isfinite(support_) && support_ > 0))
    refuse("the kernel's support must be a positive finite number (in units of h), not " + number(support_));
  sigma_ = shape.normalisation(dimension);
  if (!(std::isfinite(sigma_) && sigma_ > 0))
    refuse("the kernel's normalisation in " + std::to_string(dimension) + "D must be a positive finite number, not " +
           number(sigma_));

  const double step = support_ / samples;
  inverse_step_ = samples / support_;
  const double edge = std::nextafter(support_, 0.0);  // the last q inside the support

  const auto n = static_cast<std::size_t>(samples) + 2;
  w_.assign(n, 0.0);
  g_.assign(n, 0.0);
  for (std::size_t k = 1; k <= static_cast<std::size_t>(samples); ++k) {
    const double q = std::min(static_cast<double>(k) * step, edge);
    w_[k] = shape.shape(q);
    g_[k] = shape.shape_derivative(q) / q;
  }
  w_[0] = shape.shape(0.0);
  const double eps = 1e-6 * step;
  const double g_eps = shape.shape_derivative(eps) / eps;
  const double g_2eps = shape.shape_derivative(2 * eps) / (2 * eps);
  if (!(std::isfinite(g_eps) && std::isfinite(g_2eps)) ||
      std::abs(g_eps - g_2eps) > 1e-6 * std::max({std::abs(g_eps), std::abs(g_2eps), std::abs(g_[1])}) + 1e-300)
    refuse("w'(q)/q has no finite limit at q = 0 (w'(" + number(eps) + ")/q = " + number(g_eps) + ", w'(" +
           number(2 * eps) + ")/q = " + number(g_2eps) + "); the kernel needs w'(0) = 0");
  g_[0] = g_eps;
  w_[n - 1] = w_[n - 2];
  g_[n - 1] = g_[n - 2];

  if (!(w_[0] > 0)) refuse("w(0) must be positive, not " + number(w_[0]));
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(w_[k]) || !std::isfinite(g_[k])) {
      const double q = std::min(static_cast<double>(k) * step, edge);
      refuse("the kernel's shape is not finite at q = " + number(q) + " (w = " + number(w_[k]) +
             ", w'/q = " + number(g_[k]) + ")");
    }
  }
}

}  // namespace adaptsph
