// Richardson extrapolation against series whose limit and order are known.
#include "richardson.hpp"

#include <gtest/gtest.h>

#include <cmath>

using adaptsph::study::richardson;

namespace {

TEST(Richardson, FindsTheLimitAndTheOrderOfAnExactPowerLaw) {
  // q = 1 + 0.5 h^2 at spacings of uneven ratios, given coarsest first.
  std::vector<std::pair<double, double>> points;
  for (double h : {0.9, 0.5, 0.3, 0.2}) points.push_back({h, 1.0 + 0.5 * h * h});
  const auto x = richardson(points);
  ASSERT_TRUE(x.valid);
  EXPECT_NEAR(x.value, 1.0, 1e-10);
  EXPECT_NEAR(x.order, 2.0, 1e-8);
  EXPECT_NEAR(x.coarser_order, 2.0, 1e-8);
  EXPECT_NEAR(x.uncertainty, 1.25 * 0.5 * 0.2 * 0.2, 1e-10);  // GCI: 1.25 |q* - q1|
  EXPECT_TRUE(x.warnings.empty()) << x.warnings.front();
}

TEST(Richardson, WarnsWhenTheOrderChangesAlongTheSweep) {
  // First order on the coarse points, second order on the fine ones: not asymptotic yet.
  std::vector<std::pair<double, double>> points = {{0.1, 1.0 + 0.01}, {0.2, 1.0 + 0.04}, {0.4, 1.0 + 0.16},
                                                   {0.8, 1.0 + 0.16 + 0.8}};
  const auto x = richardson(points);
  ASSERT_TRUE(x.valid);
  EXPECT_NEAR(x.order, 2.0, 1e-8);
  ASSERT_FALSE(x.warnings.empty());
  EXPECT_NE(x.warnings.front().find("not in the asymptotic range"), std::string::npos) << x.warnings.front();
}

TEST(Richardson, RefusesAnOscillatingSeries) {
  const auto x = richardson({{0.1, 1.0}, {0.2, 1.1}, {0.4, 1.05}});
  EXPECT_FALSE(x.valid);
  ASSERT_FALSE(x.warnings.empty());
  EXPECT_NE(x.warnings.front().find("oscillate"), std::string::npos) << x.warnings.front();
}

TEST(Richardson, SaysThatThreePointsCannotShowTheAsymptoticRange) {
  const auto x = richardson({{0.1, 1.01}, {0.2, 1.04}, {0.4, 1.16}});
  ASSERT_TRUE(x.valid);
  EXPECT_NEAR(x.value, 1.0, 1e-10);
  ASSERT_EQ(x.warnings.size(), 1u);
  EXPECT_NE(x.warnings.front().find("add a fourth"), std::string::npos);
}

}  // namespace
