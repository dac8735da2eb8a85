// adaptsph pattern: a split pattern's child offsets, mass fractions lambda and density disturbance E.
#include "pattern_query.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace adaptsph::cli {

namespace {

void options(po::options_description& opts) {
  add_pattern_options(opts);
  opts.add_options()("eps", po::value<double>(), "total dispersion, in units of h")(
      "alpha", po::value<double>(), "smoothing length ratio h_child / h_parent");
}

int pattern(const Invocation& call) {
  const auto eps_given = call.get<double>("eps"), alpha_given = call.get<double>("alpha");
  if (!eps_given || !alpha_given) throw usage_error("'adaptsph pattern' needs --eps E and --alpha A");
  const std::string masses = call.get<std::string>("masses").value_or("optimised");
  if (masses != "optimised" && masses != "equal") throw usage_error("--masses is 'equal' or 'optimised', not '" + masses + "'");
  PatternQuery q = pattern_query(call);
  const double eps = *eps_given, alpha = *alpha_given;
  check_eps(q, eps);
  if (!(alpha > 0.0)) throw usage_error("--alpha must be positive");

  const auto offsets = pattern_offsets(q.pattern, q.dimension, eps, q.centre);
  const std::size_t n = offsets.size();
  const std::vector<double> equal(n, 1.0 / static_cast<double>(n));
  const std::vector<double> optimised = optimal_mass_fractions(*q.kernel, q.dimension, offsets, alpha);
  const std::vector<double>& lambda = masses == "equal" ? equal : optimised;
  const double e_optimised = density_disturbance(*q.kernel, q.dimension, offsets, alpha, optimised);
  const double e_equal = density_disturbance(*q.kernel, q.dimension, offsets, alpha, equal);

  std::cout << label(q) << ", eps = " << eps << ", alpha = " << alpha << ", " << masses << " masses\n";
  std::cout << n << " children; offsets in units of the parent h, h_child = " << alpha << " h\n";
  std::cout << "child" << std::setw(14) << "x" << std::setw(14) << "y";
  if (q.dimension == 3) std::cout << std::setw(14) << "z";
  std::cout << std::setw(16) << "lambda" << '\n';
  std::cout << std::fixed;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    std::cout << std::setw(5) << i;
    for (int d = 0; d < q.dimension; ++d) std::cout << std::setw(14) << std::setprecision(8) << offsets[i][d];
    std::cout << std::setw(16) << std::setprecision(10) << lambda[i] << '\n';
    sum += lambda[i];
  }
  std::cout << std::defaultfloat << std::setprecision(10);
  std::cout << "sum lambda = " << sum << '\n';
  std::cout << "E optimised masses = " << std::scientific << std::setprecision(6) << e_optimised << '\n';
  std::cout << "E equal masses     = " << e_equal << std::defaultfloat << "   (E in units of m_parent^2 / h^"
            << q.dimension << ", eq. 24)\n";
  const double low = *std::min_element(optimised.begin(), optimised.end());
  if (low <= 0.0) {
    double boundary = 0.0;
    const double near = nearest_positive_alpha(*q.kernel, q.dimension, offsets, alpha, 1e-3, 1.5, &boundary);
    std::cout << "the optimised masses include lambda = " << low
              << " <= 0: a deck refuses this pattern with masses = optimised";
    if (!std::isnan(near))
      std::cout << "; nearest alpha with positive masses: " << std::fixed << std::setprecision(3) << near
                << " (boundary " << std::setprecision(4) << boundary << ")" << std::defaultfloat;
    std::cout << '\n';
  }
  return ok;
}

}  // namespace

Command pattern_command() {
  return {"pattern",
          "  pattern --kernel K --pattern P --eps E --alpha A [--centre] [--dimension 2|3]\n"
          "          [--masses equal|optimised]    a split pattern's child offsets, mass fractions lambda\n"
          "                                        and density disturbance E (also E for equal masses)\n",
          options, pattern};
}

}  // namespace adaptsph::cli
