// kernel/wendland_c2, kernel/wendland_c4: Wendland 1995 functions for 2D and 3D (psi_{3,1},
// psi_{3,2}), written with support 2h as in Dehnen & Aly 2012. With s = q / 2 = r / (2h):
//   C2: w = (1 - s)^4 (1 + 4 s),               dw/dq = -5 q (1 - s)^3
//   C4: w = (1 - s)^6 (1 + 6 s + 35/3 s^2),    dw/dq = -14/3 q (1 - s)^5 (1 + 5 s)
// Dehnen & Aly give the normalisations for the support radius H: C2 7/(pi H^2), 21/(2 pi H^3);
// C4 9/(pi H^2), 495/(32 pi H^3). With H = 2h, in units of h:
//   C2: sigma_2 = 7 / (4 pi),  sigma_3 = 21 / (16 pi)
//   C4: sigma_2 = 9 / (4 pi),  sigma_3 = 495 / (256 pi)
#include "kernels.hpp"

#include <numbers>

namespace adaptsph::kernels {
namespace {

using std::numbers::pi;

class WendlandC2 : public KernelModule {
 public:
  explicit WendlandC2(const ModuleArgs&) {}
  double support() const override { return 2.0; }
  double shape(double q) const override {
    if (q >= 2.0) return 0.0;
    const double s = 0.5 * q, t = 1.0 - s, t2 = t * t;
    return t2 * t2 * (1.0 + 4.0 * s);
  }
  double shape_derivative(double q) const override {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * q * t * t * t;
  }
  double normalisation(int d) const override { return pick(d, 7.0 / (4.0 * pi), 21.0 / (16.0 * pi), "wendland_c2"); }
};

class WendlandC4 : public KernelModule {
 public:
  explicit WendlandC4(const ModuleArgs&) {}
  double support() const override { return 2.0; }
  double shape(double q) const override {
    if (q >= 2.0) return 0.0;
    const double s = 0.5 * q, t = 1.0 - s, t3 = t * t * t;
    return t3 * t3 * (1.0 + 6.0 * s + 35.0 / 3.0 * s * s);
  }
  double shape_derivative(double q) const override {
    if (q >= 2.0) return 0.0;
    const double s = 0.5 * q, t = 1.0 - s, t2 = t * t;
    return -14.0 / 3.0 * q * t2 * t2 * t * (1.0 + 5.0 * s);
  }
  double normalisation(int d) const override {
    return pick(d, 9.0 / (4.0 * pi), 495.0 / (256.0 * pi), "wendland_c4");
  }
};

}  // namespace

void register_wendland(Registrar& r) {
  r.add<WendlandC2>(Schema("kernel", "wendland_c2",
                           "Wendland C2 function (Wendland 1995, Dehnen & Aly 2012) for 2D and 3D, support 2h; "
                           "w = (1 - q/2)^4 (1 + 2q), sigma = 7/(4 pi) in 2D, 21/(16 pi) in 3D."));
  r.add<WendlandC4>(Schema("kernel", "wendland_c4",
                           "Wendland C4 function (Wendland 1995, Dehnen & Aly 2012) for 2D and 3D, support 2h; "
                           "w = (1 - q/2)^6 (1 + 3q + 35/12 q^2), sigma = 9/(4 pi) in 2D, 495/(256 pi) in 3D."));
}

}  // namespace adaptsph::kernels
