#pragma once
// kernel/*: the SPH kernels W(r, h) = sigma_d / h^d * w(r / h) (kernel.hpp). Each module gives
// the shape w(q), its derivative, the support (in units of h) and the normalisations sigma_2,
// sigma_3 in closed form; the pair loops use the Kernel table built from it.
// Every shape here returns 0 for q >= support; the table samples the limit from inside.
#include <adaptsph/kernel.hpp>
#include <adaptsph/registry.hpp>

#include <stdexcept>
#include <string>

namespace adaptsph::kernels {

void register_gaussian(Registrar&);
void register_cubic_spline(Registrar&);
void register_wendland(Registrar&);

/// sigma_d for the dimensions a deck can have; anything else is a programming error.
inline double pick(int dimension, double sigma2, double sigma3, const char* name) {
  if (dimension == 2) return sigma2;
  if (dimension == 3) return sigma3;
  throw std::invalid_argument(std::string("kernel/") + name + ": no normalisation for dimension " +
                              std::to_string(dimension) + " (only 2 and 3)");
}

}  // namespace adaptsph::kernels
