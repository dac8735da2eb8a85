#pragma once
// Code written once for 2D and 3D: a call with the dimension as a compile-time constant, so
// loops over components unroll, and the distance between two points.
#include <cstddef>

namespace adaptsph {

/// Calls `f.template operator()<D>()` with D = `dimension` (2 or 3):
///   with_dimension(sim.dimension(), [&]<int D>() { update<D>(sim); });
template <class F>
decltype(auto) with_dimension(int dimension, F&& f) {
  if (dimension == 2) return f.template operator()<2>();
  return f.template operator()<3>();
}

/// |a - b|^2 for points of `dim` coordinates.
inline double squared_distance(const double* a, const double* b, int dim) {
  double r2 = 0.0;
  for (int d = 0; d < dim; ++d) r2 += (a[d] - b[d]) * (a[d] - b[d]);
  return r2;
}

/// The same with the dimension known at compile time.
template <int D>
double squared_distance(const double* a, const double* b) {
  double r2 = 0.0;
  for (int d = 0; d < D; ++d) r2 += (a[d] - b[d]) * (a[d] - b[d]);
  return r2;
}

}  // namespace adaptsph
