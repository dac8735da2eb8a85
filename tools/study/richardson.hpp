#pragma once
// Richardson extrapolation over a uniform resolution sweep: q(h) = q* + C h^p, from the three
// finest points (any spacing ratios), the observed order p, and the grid convergence index as
// the uncertainty (Roache 1998; Celik et al., J. Fluids Eng. 130 (2008) 078001).
#include <string>
#include <utility>
#include <vector>

namespace adaptsph::study {

struct Extrapolation {
  bool valid = false;     ///< false: no extrapolated value (see warnings)
  double value = 0.0;     ///< q*
  double order = 0.0;     ///< the observed p
  /// The grid convergence index of the finest point, 1.25 |q* - q1|: the band around q* in
  /// which the converged value is expected (safety factor 1.25 for three or more points).
  double uncertainty = 0.0;
  /// The order from the next three points, when there are four or more (NaN otherwise).
  double coarser_order = 0.0;
  std::vector<std::string> warnings;  ///< not monotone, not in the asymptotic range, ...
};

/// `points`: (spacing, value) pairs in any order; at least three with distinct spacings.
Extrapolation richardson(std::vector<std::pair<double, double>> points);

}  // namespace adaptsph::study
