// Unit suffixes: every symbol, every prefix, compound units, Celsius, and malformed units.
// Expected factors and dimensions are written out from the SI definitions, not from dim::*,
// so a wrong constant in units.hpp would fail here too.
#include <adaptsph/units.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace adaptsph;

namespace {

// Dimension{length, mass, time, temperature}
constexpr Dimension L{1, 0, 0, 0}, M{0, 1, 0, 0}, T{0, 0, 1, 0}, K{0, 0, 0, 1}, None{};
constexpr Dimension Force{1, 1, -2, 0}, Pressure{-1, 1, -2, 0}, Energy{2, 1, -2, 0}, Power{2, 1, -3, 0},
    Rate{0, 0, -1, 0};

struct UnitCase {
  std::string text;
  double factor;
  Dimension dimension;
};

void PrintTo(const UnitCase& c, std::ostream* os) { *os << "'" << c.text << "'"; }

Unit parse_ok(const std::string& text) {
  std::string error;
  auto u = parse_unit(text, &error);
  EXPECT_TRUE(u.has_value()) << "'" << text << "' should be a unit: " << error;
  return u.value_or(Unit{std::nan(""), std::nan(""), Dimension{99, 99, 99, 99}});
}

void expect_unit(const UnitCase& c) {
  Unit u = parse_ok(c.text);
  EXPECT_NEAR(u.factor, c.factor, 1e-12 * std::fabs(c.factor)) << c.text;
  EXPECT_EQ(u.dimension, c.dimension) << c.text << " has dimension " << u.dimension.si_unit();
  EXPECT_EQ(u.offset, 0.0) << c.text;
}

class DeckUnitSymbol : public ::testing::TestWithParam<UnitCase> {};

TEST_P(DeckUnitSymbol, ParsesWithFactorAndDimension) { expect_unit(GetParam()); }

INSTANTIATE_TEST_SUITE_P(AllSymbols, DeckUnitSymbol,
                         ::testing::Values(UnitCase{"m", 1.0, L}, UnitCase{"g", 1e-3, M}, UnitCase{"s", 1.0, T},
                                           UnitCase{"min", 60.0, T}, UnitCase{"K", 1.0, K},
                                           UnitCase{"N", 1.0, Force}, UnitCase{"Pa", 1.0, Pressure},
                                           UnitCase{"bar", 1e5, Pressure}, UnitCase{"J", 1.0, Energy},
                                           UnitCase{"W", 1.0, Power}, UnitCase{"Hz", 1.0, Rate},
                                           UnitCase{"rad", 1.0, None},
                                           UnitCase{"deg", std::numbers::pi / 180.0, None}));

// Every prefix on a few symbols: "Gm", "GPa", "Gs", "Gg", ...
struct PrefixCase {
  std::string prefix;
  double factor;
};

std::string prefix_test_name(const ::testing::TestParamInfo<PrefixCase>& info) {
  const char* names[] = {"G", "M", "k", "c", "m", "u", "micro", "mu", "n"};
  return names[info.index];
}

class DeckUnitPrefix : public ::testing::TestWithParam<PrefixCase> {};

TEST_P(DeckUnitPrefix, ScalesEverySymbol) {
  const auto& [prefix, f] = GetParam();
  expect_unit({prefix + "m", f, L});
  expect_unit({prefix + "s", f, T});
  expect_unit({prefix + "Pa", f, Pressure});
  expect_unit({prefix + "g", f * 1e-3, M});
  expect_unit({prefix + "N", f, Force});
  expect_unit({prefix + "J", f, Energy});
  expect_unit({prefix + "Hz", f, Rate});
  expect_unit({prefix + "K", f, K});
}

INSTANTIATE_TEST_SUITE_P(AllPrefixes, DeckUnitPrefix,
                         ::testing::Values(PrefixCase{"G", 1e9}, PrefixCase{"M", 1e6}, PrefixCase{"k", 1e3},
                                           PrefixCase{"c", 1e-2}, PrefixCase{"m", 1e-3}, PrefixCase{"u", 1e-6},
                                           PrefixCase{"\xC2\xB5", 1e-6} /* µ, micro sign */,
                                           PrefixCase{"\xCE\xBC", 1e-6} /* μ, Greek mu */,
                                           PrefixCase{"n", 1e-9}),
                         prefix_test_name);

TEST(DeckUnits, SymbolsAreNotMistakenForPrefixes) {
  // "min" is minutes, not milli-inch; "mm" is milli-metre; "Pa" is not peta-anything.
  expect_unit({"min", 60.0, T});
  expect_unit({"mmin", 60e-3, T});
  expect_unit({"mm", 1e-3, L});
  expect_unit({"ms", 1e-3, T});
  expect_unit({"kg", 1.0, M});
  expect_unit({"mrad", 1e-3, None});
  expect_unit({"kbar", 1e8, Pressure});
  expect_unit({"MW", 1e6, Power});
}

TEST(DeckUnits, Compounds) {
  expect_unit({"kg/m^3", 1.0, Dimension{-3, 1, 0, 0}});
  expect_unit({"g/cm^3", 1e3, Dimension{-3, 1, 0, 0}});  // 1 g/cm^3 = 1000 kg/m^3
  expect_unit({"m/s", 1.0, Dimension{1, 0, -1, 0}});
  expect_unit({"m/s^2", 1.0, Dimension{1, 0, -2, 0}});
  expect_unit({"km/min", 1e3 / 60.0, Dimension{1, 0, -1, 0}});
  expect_unit({"1/s", 1.0, Rate});
  expect_unit({"1/ms", 1e3, Rate});
  expect_unit({"J/(kg K)", 1.0, Dimension{2, 0, -2, -1}});
  expect_unit({"kJ/(kg K)", 1e3, Dimension{2, 0, -2, -1}});
  expect_unit({"N m", 1.0, Energy});
  expect_unit({"N*m", 1.0, Energy});
  expect_unit({"kN m", 1e3, Energy});
  expect_unit({"N/m", 1.0, Dimension{0, 1, -2, 0}});
  expect_unit({"W/(m K)", 1.0, Dimension{1, 1, -3, -1}});  // thermal conductivity
  expect_unit({"rad/s", 1.0, Rate});
  expect_unit({"deg/s", std::numbers::pi / 180.0, Rate});
  expect_unit({"Pa s", 1.0, Dimension{-1, 1, -1, 0}});  // dynamic viscosity
  expect_unit({" m / s ", 1.0, Dimension{1, 0, -1, 0}});  // spaces around operators
}

TEST(DeckUnits, ExponentsApplyToThePrefixedSymbol) {
  expect_unit({"mm^3", 1e-9, Dimension{3, 0, 0, 0}});  // (mm)^3, not m(m^3)
  expect_unit({"cm^2", 1e-4, Dimension{2, 0, 0, 0}});
  expect_unit({"m^-1", 1.0, Dimension{-1, 0, 0, 0}});
  expect_unit({"s^-2", 1.0, Dimension{0, 0, -2, 0}});
  expect_unit({"m^+2", 1.0, Dimension{2, 0, 0, 0}});
  expect_unit({"m s^-1", 1.0, Dimension{1, 0, -1, 0}});
  expect_unit({"(m/s)^2", 1.0, Dimension{2, 0, -2, 0}});
  expect_unit({"(km/s)^2", 1e6, Dimension{2, 0, -2, 0}});
  expect_unit({"m^0", 1.0, None});
}

TEST(DeckUnits, CelsiusHasAnOffset) {
  for (const char* text : {"degC", "\xC2\xB0" "C"}) {
    Unit u = parse_ok(text);
    EXPECT_EQ(u.factor, 1.0) << text;
    EXPECT_EQ(u.offset, 273.15) << text;
    EXPECT_EQ(u.dimension, K) << text;
    // 20 °C is 293.15 K
    EXPECT_NEAR(20.0 * u.factor + u.offset, 293.15, 1e-12);
  }
  // Kelvin has none.
  EXPECT_EQ(parse_ok("K").offset, 0.0);
}

TEST(DeckUnits, CelsiusIsOnlyAUnitOnItsOwn) {
  // An affine unit cannot be multiplied or divided: "degC/s" would be ambiguous.
  std::string error;
  EXPECT_FALSE(parse_unit("degC/s", &error).has_value());
  EXPECT_NE(error.find("degC"), std::string::npos) << error;
  EXPECT_FALSE(parse_unit("kdegC").has_value());
}

struct BadUnit {
  std::string text;
  std::string message;
};

class DeckUnitBad : public ::testing::TestWithParam<BadUnit> {};

TEST_P(DeckUnitBad, IsRejectedWithAReason) {
  std::string error;
  auto u = parse_unit(GetParam().text, &error);
  EXPECT_FALSE(u.has_value()) << "'" << GetParam().text << "' parsed with factor " << u->factor;
  EXPECT_NE(error.find(GetParam().message), std::string::npos) << "error was: " << error;
  // The error pointer is optional.
  EXPECT_FALSE(parse_unit(GetParam().text).has_value());
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, DeckUnitBad,
    ::testing::Values(BadUnit{"xyz", "unknown unit 'xyz'"}, BadUnit{"m^", "exponent"},
                      BadUnit{"m^-", "exponent"}, BadUnit{"m^2.5", "unexpected '.'"},
                      BadUnit{"m^1234", "exponent"}, BadUnit{"(m", "missing ')'"},
                      BadUnit{"(m/s", "missing ')'"}, BadUnit{"m/", "a unit is missing"},
                      BadUnit{"", "a unit is missing"}, BadUnit{"m)", "unexpected ')'"},
                      BadUnit{"kg//m", "unexpected '/'"}, BadUnit{"Km2", "unknown unit 'Km'"},
                      BadUnit{"10", "unexpected '0'"}, BadUnit{"1s", "unexpected 's'"},
                      BadUnit{"h", "unknown unit 'h'"}, BadUnit{"Gx", "unknown unit 'Gx'"},
                      BadUnit{"M", "unknown unit 'M'"}, BadUnit{"m+s", "unexpected '+'"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

TEST(DeckUnits, HugeExponentsAreRejectedWithoutOverflow) {
  expect_unit({"m^999", 1.0, Dimension{999, 0, 0, 0}});
  std::string error;
  EXPECT_FALSE(parse_unit("((((m^999)^999)^999)^999)", &error).has_value());
  EXPECT_NE(error.find("unit exponent beyond 1000"), std::string::npos) << error;
  EXPECT_FALSE(parse_unit("m^999 m^999", &error).has_value());
  EXPECT_NE(error.find("unit exponent beyond"), std::string::npos) << error;
  EXPECT_FALSE(parse_unit("1/m^999/m^999").has_value());
  expect_unit({"m^999/m^999", 1.0, None});
}

TEST(DeckUnits, DimensionNames) {
  EXPECT_EQ(Pressure.name(), "pressure");
  EXPECT_EQ(Dimension({-3, 1, 0, 0}).name(), "density");
  EXPECT_EQ(Dimension({1, 0, -1, 0}).name(), "velocity");
  EXPECT_EQ(Dimension({1, 0, -2, 0}).name(), "acceleration");
  EXPECT_EQ(L.name(), "length");
  EXPECT_EQ(None.name(), "dimensionless");
  EXPECT_EQ(Dimension({2, 0, -2, -1}).name(), "specific heat");
  EXPECT_EQ(Dimension({0, 1, -2, 0}).name(), "force per length");
  EXPECT_EQ(Dimension({4, 0, 0, 0}).name(), "quantity in m^4");
}

TEST(DeckUnits, SiUnitsRoundTrip) {
  // The SI unit text of a dimension must parse back to that dimension with factor 1.
  const std::vector<Dimension> dims = {None,  L,     M,      T,    K,    Force,     Pressure,
                                       Energy, Power, Rate,  Dimension{-3, 1, 0, 0}, Dimension{1, 0, -2, 0},
                                       Dimension{2, 0, -2, -1}, Dimension{1, 1, -3, -1}, Dimension{0, 1, -1, -1},
                                       Dimension{-2, 0, 0, 0}, Dimension{3, 0, 0, 0}};
  for (const Dimension& d : dims) {
    std::string si = d.si_unit();
    auto u = parse_unit(si);
    ASSERT_TRUE(u.has_value()) << "si_unit() gave '" << si << "', which does not parse";
    EXPECT_EQ(u->dimension, d) << si;
    EXPECT_DOUBLE_EQ(u->factor, 1.0) << si;
  }
  EXPECT_EQ(Pressure.si_unit(), "Pa");
  EXPECT_EQ(Dimension({-3, 1, 0, 0}).si_unit(), "kg/m^3");
  EXPECT_EQ(Dimension({1, 0, -2, 0}).si_unit(), "m/s^2");
  EXPECT_EQ(Dimension({0, 1, -1, -1}).si_unit(), "kg/(s K)");
  EXPECT_EQ(Dimension({-2, 0, 0, 0}).si_unit(), "1/m^2");
  EXPECT_EQ(None.si_unit(), "1");
}

TEST(DeckUnits, NamedDimensionsMatchTheirDefinitions) {
  EXPECT_EQ(dim::density, Dimension({-3, 1, 0, 0}));
  EXPECT_EQ(dim::pressure, Pressure);
  EXPECT_EQ(dim::force, Force);
  EXPECT_EQ(dim::energy, Energy);
  EXPECT_EQ(dim::power, Power);
  EXPECT_EQ(dim::velocity, Dimension({1, 0, -1, 0}));
  EXPECT_EQ(dim::acceleration, Dimension({1, 0, -2, 0}));
  EXPECT_EQ(dim::specific_heat, Dimension({2, 0, -2, -1}));
  EXPECT_EQ(dim::frequency, Rate);
}

}  // namespace
