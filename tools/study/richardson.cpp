#include "richardson.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace adaptsph::study {

namespace {

struct Order {
  bool found = false;
  double p = 0.0;
  std::string why;  ///< when not found
};

// Solves (h3^p - h2^p) / (h2^p - h1^p) = (q3 - q2) / (q2 - q1) for p, h1 < h2 < h3. The left side
// grows with p, from ln(h3/h2) / ln(h2/h1) at p -> 0; bisection over orders 0.05 to 12.
Order observed_order(double h1, double h2, double h3, double q1, double q2, double q3) {
  const double e21 = q2 - q1, e32 = q3 - q2;
  if (e21 == 0.0 || e32 == 0.0) return {false, 0.0, "two of the three finest values are equal"};
  const double ratio = e32 / e21;
  if (ratio < 0) return {false, 0.0, "the values oscillate (they do not change monotonically with the spacing)"};
  auto f = [&](double p) { return (std::pow(h3, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h1, p)) - ratio; };
  double lo = 0.05, hi = 12.0;
  if (f(lo) > 0) return {false, 0.0, "the observed order is below 0.05: the values hardly converge"};
  if (f(hi) < 0) return {false, 0.0, "the observed order is above 12: the finest values hardly differ"};
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return {true, 0.5 * (lo + hi), ""};
}

std::string format(const char* fmt, double a, double b) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

Extrapolation richardson(std::vector<std::pair<double, double>> points) {
  Extrapolation x;
  x.coarser_order = std::nan("");
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end(),
                           [](const auto& a, const auto& b) { return a.first == b.first; }),
               points.end());
  if (points.size() < 3) {
    x.warnings.push_back("Richardson extrapolation needs three cases of different spacing, there are " +
                         std::to_string(points.size()));
    return x;
  }
  const auto [h1, q1] = points[0];
  const auto [h2, q2] = points[1];
  const auto [h3, q3] = points[2];
  const Order o = observed_order(h1, h2, h3, q1, q2, q3);
  if (!o.found) {
    x.warnings.push_back(o.why + ": no extrapolated value");
    return x;
  }
  x.valid = true;
  x.order = o.p;
  x.value = q1 + (q1 - q2) / (std::pow(h2 / h1, o.p) - 1.0);
  x.uncertainty = 1.25 * std::abs(x.value - q1);
  if (points.size() >= 4) {
    const auto [h4, q4] = points[3];
    const Order coarser = observed_order(h2, h3, h4, q2, q3, q4);
    if (!coarser.found) {
      x.warnings.push_back("the next three cases give no order (" + coarser.why +
                           "): the sweep may not be in its asymptotic range");
    } else {
      x.coarser_order = coarser.p;
      // 25 %: beyond it the two orders disagree by more than the spread of observed orders in
      // a sweep that is converging cleanly.
      if (std::abs(coarser.p - o.p) > 0.25 * o.p)
        x.warnings.push_back(format("the order from the three finest cases (%.2f) differs from that of the next "
                                    "three (%.2f) by more than 25 %%: not in the asymptotic range",
                                    o.p, coarser.p));
    }
  } else {
    x.warnings.push_back("three cases show an order but cannot show that it holds: add a fourth to check the "
                         "asymptotic range");
  }
  if (o.p < 0.5 || o.p > 6.0)
    x.warnings.push_back(format("the observed order %.2f is outside %.1f to 6: suspect the sweep, not the scheme", o.p, 0.5));
  return x;
}

}  // namespace adaptsph::study
