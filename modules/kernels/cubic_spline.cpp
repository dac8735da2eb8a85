// kernel/cubic_spline: the M4 cubic B-spline (Monaghan & Lattanzio 1985), support 2h.
//   w(q) = 1 - 3/2 q^2 + 3/4 q^3   for 0 <= q < 1
//        = 1/4 (2 - q)^3           for 1 <= q < 2
//   sigma_2 = 10 / (7 pi), sigma_3 = 1 / pi.
#include "kernels.hpp"

#include <numbers>

namespace adaptsph::kernels {
namespace {

using std::numbers::pi;

class CubicSpline : public KernelModule {
 public:
  explicit CubicSpline(const ModuleArgs&) {}
  double support() const override { return 2.0; }
  double shape(double q) const override {
    if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    if (q < 2.0) {
      const double t = 2.0 - q;
      return 0.25 * t * t * t;
    }
    return 0.0;
  }
  double shape_derivative(double q) const override {
    if (q < 1.0) return -3.0 * q + 2.25 * q * q;
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -0.75 * t * t;
    }
    return 0.0;
  }
  double normalisation(int d) const override { return pick(d, 10.0 / (7.0 * pi), 1.0 / pi, "cubic_spline"); }
};

}  // namespace

void register_cubic_spline(Registrar& r) {
  r.add<CubicSpline>(Schema("kernel", "cubic_spline",
                            "Cubic B-spline (M4) of Monaghan & Lattanzio 1985, support 2h; sigma = 10/(7 pi) in 2D, "
                            "1/pi in 3D."));
}

}  // namespace adaptsph::kernels
