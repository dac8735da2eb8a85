// kernel/gaussian: w(q) = exp(-q^2), cut off at q = 2 (Spreng et al. 2014, Sect. 2.2).
//
// Normalisation of the truncated kernel, so that the integral of W over the ball r < 2h is
// exactly 1 (not the untruncated pi^(-d/2), which would leave the integral at 1 - e^-4 in 2D):
//   2D: int_0^2 e^(-q^2) 2 pi q dq   = pi (1 - e^-4)                      -> sigma_2 = 1 / (pi (1 - e^-4))
//   3D: int_0^2 e^(-q^2) 4 pi q^2 dq = pi^(3/2) erf(2) - 4 pi e^-4        -> sigma_3 = 1 / (pi^(3/2) erf(2) - 4 pi e^-4)
// using int_0^a q^2 e^(-q^2) dq = sqrt(pi)/4 erf(a) - a/2 e^(-a^2).
//
// No shift: as in the paper, W jumps from e^-4 W(0) (1.8 %) to 0 at r = 2h, and dW/dr from
// -4 e^-4 sigma / h^(d+1). A consequence for the SPH gradient: the first moment of the
// (cut-off) gradient, int x d/dx W dV, is -1 + W(2h^-) V(2h) instead of -1, i.e. -0.9254 in 2D
// and -0.8845 in 3D, so an uncorrected kernel-gradient sum underestimates the gradient of a
// linear field by 7.5 % (2D) and 11.6 % (3D) even for a perfect particle lattice.
#include "kernels.hpp"

#include <cmath>
#include <numbers>

namespace adaptsph::kernels {
namespace {

using std::numbers::pi;

class Gaussian : public KernelModule {
 public:
  explicit Gaussian(const ModuleArgs&) {}
  double support() const override { return 2.0; }
  double shape(double q) const override { return q < 2.0 ? std::exp(-q * q) : 0.0; }
  double shape_derivative(double q) const override { return q < 2.0 ? -2.0 * q * std::exp(-q * q) : 0.0; }
  double normalisation(int d) const override {
    const double e4 = std::exp(-4.0);
    return pick(d, 1.0 / (pi * (1.0 - e4)), 1.0 / (std::pow(pi, 1.5) * std::erf(2.0) - 4.0 * pi * e4), "gaussian");
  }
};

}  // namespace

void register_gaussian(Registrar& r) {
  r.add<Gaussian>(Schema(
      "kernel", "gaussian",
      "Gaussian exp(-q^2), q = r/h, truncated at support 2h as in the paper; normalised so the truncated kernel "
      "integrates to 1 (2D: 1/(pi (1 - e^-4)), 3D: 1/(pi^1.5 erf(2) - 4 pi e^-4)); not shifted, so W drops by "
      "e^-4 = 1.8 % of W(0) at the cut and the gradient's first moment is -0.925 (2D), -0.884 (3D) instead of -1."));
}

}  // namespace adaptsph::kernels
