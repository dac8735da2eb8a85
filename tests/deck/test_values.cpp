// Deck values: numbers with units, variables, expressions with inferred dimensions, vectors,
// compiled functions of x, y, z, t, and the deck's top-level variables.
#include <adaptsph/deck.hpp>
#include <adaptsph/units.hpp>
#include <adaptsph/values.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

using namespace adaptsph;

namespace {

// Dimension{length, mass, time, temperature}, spelled out so the tests do not trust dim::*.
constexpr Dimension Length{1, 0, 0, 0}, Time{0, 0, 1, 0}, Temperature{0, 0, 0, 1}, None{};
constexpr Dimension Velocity{1, 0, -1, 0}, Acceleration{1, 0, -2, 0}, Pressure{-1, 1, -2, 0},
    Density{-3, 1, 0, 0}, Area{2, 0, 0, 0};

void expect_rel(double got, double want, const std::string& what = "") {
  EXPECT_NEAR(got, want, 1e-12 * std::max(1.0, std::fabs(want))) << what;
}

// The variables of a deck given as text; the deck must be free of errors.
DeckVariables variables(const std::string& deck_text) {
  Deck deck = parse_deck_text(deck_text, "vars.deck");
  Diagnostics diag;
  DeckVariables vars = DeckVariables::from_deck(deck.root, diag);
  EXPECT_FALSE(diag.has_errors()) << diag.format();
  return vars;
}

void expect_quantity(const std::string& text, double value, Dimension d, const DeckVariables& vars = {}) {
  SCOPED_TRACE("value '" + text + "'");
  Quantity q;
  try {
    q = evaluate_scalar(text, vars);
  } catch (const ValueError& e) {
    FAIL() << "threw: " << e.what();
  }
  expect_rel(q.value, value, text);
  EXPECT_TRUE(q.dimension_known);
  EXPECT_EQ(q.dimension, d) << "got " << q.dimension.si_unit();
}

std::string scalar_error(const std::string& text, const DeckVariables& vars = {}) {
  try {
    Quantity q = evaluate_scalar(text, vars);
    ADD_FAILURE() << "'" << text << "' evaluated to " << q.value << " " << q.dimension.si_unit();
  } catch (const ValueError& e) {
    return e.what();
  }
  return {};
}

// ---- numbers with units ----

TEST(DeckValues, NumbersWithUnitSuffixes) {
  expect_quantity("210 GPa", 2.1e11, Pressure);
  expect_quantity("7700 kg/m^3", 7700.0, Density);
  expect_quantity("1.5 mm", 1.5e-3, Length);
  expect_quantity("2 ms", 2e-3, Time);
  expect_quantity("10 m/s", 10.0, Velocity);
  expect_quantity("-9.81 m/s^2", -9.81, Acceleration);
  expect_quantity("2.5e-3 s", 2.5e-3, Time);
  expect_quantity("5 min", 300.0, Time);
  expect_quantity("8.96 g/cm^3", 8960.0, Density);
  expect_quantity("460 J/(kg K)", 460.0, Dimension{2, 0, -2, -1});
  expect_quantity("90 deg", std::numbers::pi / 2, None);
  expect_quantity("  3 m  ", 3.0, Length);  // surrounding blanks
}

TEST(DeckValues, UnitsGluedToTheNumber) {
  expect_quantity("10mm", 0.01, Length);
  expect_quantity("1.5e3Pa", 1500.0, Pressure);
  expect_quantity("2ms", 2e-3, Time);
  expect_quantity("3m/s", 3.0, Velocity);
  expect_quantity(".5m", 0.5, Length);
  expect_quantity("1.5\xC2\xB5m", 1.5e-6, Length);  // µm
}

TEST(DeckValues, Celsius) {
  expect_quantity("20 degC", 293.15, Temperature);
  expect_quantity("-5 degC", 268.15, Temperature);
  expect_quantity("20 \xC2\xB0" "C", 293.15, Temperature);
  expect_quantity("20\xC2\xB0" "C", 293.15, Temperature);
  expect_quantity("300 K", 300.0, Temperature);
}

TEST(DeckValues, PlainNumbersAndArithmetic) {
  expect_quantity("42", 42.0, None);
  expect_quantity("2*3+1", 7.0, None);
  expect_quantity("2^10", 1024.0, None);
  expect_quantity("sqrt(16)", 4.0, None);
  expect_quantity("pi", std::numbers::pi, None);
  expect_quantity("(1 + 2) * 3 mm", 9e-3, Length);  // a trailing unit applies to the whole expression
}

TEST(DeckValues, NonFiniteNumbersAreRejected) {
  EXPECT_NE(scalar_error("10^400").find("not a finite number"), std::string::npos);
  EXPECT_NE(scalar_error("10^400 Pa").find("not a finite number"), std::string::npos);
  EXPECT_NE(scalar_error("1/0").find("not a finite number"), std::string::npos);
  EXPECT_NE(scalar_error("sqrt(-1)").find("not a finite number"), std::string::npos);
  EXPECT_THROW(evaluate_scalar("1e400 m", {}), ValueError);  // a literal beyond double range
}

TEST(DeckValues, MalformedValues) {
  EXPECT_NE(scalar_error("").find("empty"), std::string::npos);
  EXPECT_NE(scalar_error("   ").find("empty"), std::string::npos);
  EXPECT_NE(scalar_error("2 * * 3").find("cannot evaluate"), std::string::npos);
  EXPECT_NE(scalar_error("1 xyz").find("cannot evaluate"), std::string::npos);
  EXPECT_NE(scalar_error("(1 + 2").find("cannot evaluate"), std::string::npos);
  EXPECT_NE(scalar_error("${L").find("'${' without a closing '}'"), std::string::npos);
}

TEST(DeckValues, UnknownNameGetsASuggestion) {
  DeckVariables vars = variables("length = 50 mm\n");
  try {
    evaluate_scalar("2 * lenght", vars);
    FAIL() << "an unknown name evaluated";
  } catch (const ValueError& e) {
    ASSERT_EQ(e.notes.size(), 1u);
    EXPECT_NE(e.notes[0].find("'lenght' is not a variable, function or unit"), std::string::npos) << e.notes[0];
    EXPECT_NE(e.notes[0].find("did you mean 'length'?"), std::string::npos) << e.notes[0];
  }
}

// ---- variables ----

TEST(DeckValues, VariablesByReferenceAndByName) {
  DeckVariables vars = variables("L = 50 mm\nH = 10 mm\nE = 210 GPa\nrho = 7700 kg/m^3\n");
  expect_quantity("${L}", 0.05, Length, vars);
  expect_quantity("L", 0.05, Length, vars);
  expect_quantity("2*${L}", 0.1, Length, vars);
  expect_quantity("2 * L", 0.1, Length, vars);
  expect_quantity("L + H", 0.06, Length, vars);
  expect_quantity("L * H", 5e-4, Area, vars);
  expect_quantity("L / H", 5.0, None, vars);
  expect_quantity("-L", -0.05, Length, vars);
  expect_quantity("L^3", 1.25e-4, Dimension{3, 0, 0, 0}, vars);
  expect_quantity("1 / H", 100.0, Dimension{-1, 0, 0, 0}, vars);
  expect_quantity("3 * L / L", 3.0, None, vars);
}

TEST(DeckValues, DimensionIsInferredThroughFunctions) {
  DeckVariables vars = variables("E = 210 GPa\nrho = 7700 kg/m^3\nL = 50 mm\n");
  // sqrt(pressure / density) is a velocity: the bar wave speed of steel, about 5.2 km/s.
  expect_quantity("sqrt(E/rho)", std::sqrt(2.1e11 / 7700.0), Velocity, vars);
  expect_quantity("sqrt(E / rho) / L", std::sqrt(2.1e11 / 7700.0) / 0.05, Dimension{0, 0, -1, 0}, vars);
  expect_quantity("abs(-L)", 0.05, Length, vars);
  expect_quantity("sin(pi/6)", 0.5, None, vars);
  expect_quantity("exp(L/L)", std::exp(1.0), None, vars);
}

TEST(DeckValues, InconsistentExpressionsAreRejected) {
  DeckVariables vars = variables("L = 50 mm\nT = 2 s\n");
  for (const char* bad : {"L + 1 s", "L + T", "L + 1", "sin(L)", "exp(T)", "L - T", "sqrt(L) + L"})
    EXPECT_NE(scalar_error(bad, vars).find("quantities of different dimensions"), std::string::npos) << bad;
  // A unit on an already dimensioned expression would silently multiply: refused.
  EXPECT_NE(scalar_error("L m", vars).find("is already a length"), std::string::npos);
  EXPECT_NE(scalar_error("2*L mm", vars).find("the unit 'mm' would multiply it"), std::string::npos);
  EXPECT_NE(scalar_error("L / 2 ms", vars).find("is already a length"), std::string::npos);
}

TEST(DeckValues, ZeroFitsAnyDimension) {
  DeckVariables vars = variables("L = 50 mm\n");
  Quantity q = evaluate_scalar("0 * L", vars);
  EXPECT_EQ(q.value, 0.0);
  EXPECT_FALSE(q.dimension_known);
  // A zero with a unit is a zero of that unit.
  q = evaluate_scalar("0 Pa", vars);
  EXPECT_EQ(q.value, 0.0);
  EXPECT_EQ(q.dimension, Pressure);
}

TEST(DeckValues, UndefinedReferenceHasSuggestionAndColumn) {
  DeckVariables vars = variables("L = 50 mm\nH = 10 mm\n");
  try {
    evaluate_scalar("2*${LL}", vars);
    FAIL() << "an undefined reference evaluated";
  } catch (const ValueError& e) {
    EXPECT_STREQ(e.what(), "'${LL}' names no deck variable");
    EXPECT_EQ(e.column, 2);  // offset of "${" in the value text
    ASSERT_EQ(e.notes.size(), 1u);
    EXPECT_NE(e.notes[0].find("did you mean 'L'?"), std::string::npos) << e.notes[0];
    EXPECT_NE(e.notes[0].find("variables: L, H"), std::string::npos) << e.notes[0];
  }
  try {
    evaluate_scalar("${X}", DeckVariables{});
    FAIL();
  } catch (const ValueError& e) {
    ASSERT_EQ(e.notes.size(), 1u);
    EXPECT_EQ(e.notes[0], "the deck defines no variables");
  }
}

TEST(DeckValues, VariablesFromDeck) {
  DeckVariables vars = variables(
      "L = 50 mm\n"
      "L2 = 2*${L}\n"
      "area = L * L2\n"
      "material = steel   # a name, not a number\n"
      "file = '${material}.csv'\n");
  ASSERT_EQ(vars.names(), (std::vector<std::string>{"L", "L2", "area", "material", "file"}));
  const auto* l2 = vars.find("L2");
  ASSERT_NE(l2, nullptr);
  EXPECT_TRUE(l2->numeric);
  expect_rel(l2->quantity.value, 0.1);
  EXPECT_EQ(l2->quantity.dimension, Length);
  EXPECT_EQ(l2->text, "2*50 mm");  // the text with ${...} expanded
  const auto* area = vars.find("area");
  ASSERT_NE(area, nullptr);
  expect_rel(area->quantity.value, 0.005);
  EXPECT_EQ(area->quantity.dimension, Area);
  const auto* material = vars.find("material");
  ASSERT_NE(material, nullptr);
  EXPECT_FALSE(material->numeric);
  EXPECT_EQ(material->text, "steel");
  EXPECT_EQ(vars.find("file")->text, "steel.csv");
  EXPECT_EQ(expand_references("${material}-${L}", vars), "steel-50 mm");
  EXPECT_EQ(vars.find("nothing"), nullptr);
}

TEST(DeckValues, ForwardReferenceIsAnErrorAtTheValue) {
  Deck deck = parse_deck_text("A = 2 * ${B}\nB = 1 m\n", "fwd.deck");
  Diagnostics diag;
  DeckVariables vars = DeckVariables::from_deck(deck.root, diag);
  ASSERT_EQ(diag.error_count(), 1) << diag.format();
  const Diagnostic& d = diag.all()[0];
  EXPECT_EQ(d.location.str(), "fwd.deck:1:5");
  EXPECT_NE(d.message.find("[variables] 'A': '${B}' names no deck variable"), std::string::npos) << d.message;
  EXPECT_EQ(d.notes, std::vector<std::string>{"'B' is set later, at fwd.deck:2:1; a variable can use only the variables above it"});
  // B is still defined; A is not.
  EXPECT_EQ(vars.find("A"), nullptr);
  ASSERT_NE(vars.find("B"), nullptr);
}

TEST(DeckValues, ReservedNamesCannotBeVariables) {
  Deck deck = parse_deck_text("x = 1\ny = 2 m\nz = 3\nt = 1 s\npi = 3\nok = 1\n", "reserved.deck");
  Diagnostics diag;
  DeckVariables vars = DeckVariables::from_deck(deck.root, diag);
  ASSERT_EQ(diag.error_count(), 5) << diag.format();
  const char* names[] = {"x", "y", "z", "t", "pi"};
  for (int i = 0; i < 5; ++i) {
    const Diagnostic& d = diag.all()[i];
    EXPECT_EQ(d.location.str(), "reserved.deck:" + std::to_string(i + 1) + ":1");
    EXPECT_EQ(d.message.rfind(std::string("'") + names[i] + "' cannot be a deck variable", 0), 0u) << d.message;
  }
  EXPECT_NE(diag.all()[3].message.find("time"), std::string::npos);
  EXPECT_NE(diag.all()[4].message.find("the number pi"), std::string::npos);
  EXPECT_EQ(vars.names(), std::vector<std::string>{"ok"});
}

TEST(DeckValues, VariableNamesThatAreNotExpressionNamesDoNotBreakOthers) {
  // Deck keys may contain '-', '.' and ':', which expressions cannot name. Such a variable must
  // still work through ${...} and must not spoil the evaluation of every other value.
  DeckVariables vars = variables("mesh-size = 2 mm\nv1.5 = 3\nL = 50 mm\n");
  expect_quantity("2*L", 0.1, Length, vars);
  expect_quantity("${mesh-size}", 2e-3, Length, vars);
  expect_quantity("2 * ${v1.5}", 6.0, None, vars);
  std::vector<Quantity> v = evaluate_vector("${mesh-size} 1 mm", vars);
  ASSERT_EQ(v.size(), 2u);
  expect_rel(v[0].value, 2e-3);
  EXPECT_EQ(v[0].dimension, Length);
  expect_rel(v[1].value, 1e-3);
  EXPECT_EQ(v[1].dimension, Length);
}

TEST(DeckValues, TopLevelOverrideChangesVariables) {
  Deck deck = parse_deck_text("L = 50 mm\nH = L / 5\n", "o.deck");
  apply_overrides(deck, {"L=60mm"});
  Diagnostics diag;
  DeckVariables vars = DeckVariables::from_deck(deck.root, diag);
  ASSERT_FALSE(diag.has_errors()) << diag.format();
  expect_rel(vars.find("L")->quantity.value, 0.06);
  expect_rel(vars.find("H")->quantity.value, 0.012);  // derived variables follow
}

// ---- vectors ----

void expect_vector(const std::string& text, const std::vector<double>& want, const std::vector<Dimension>& dims,
                   const DeckVariables& vars = {}) {
  SCOPED_TRACE("vector '" + text + "'");
  std::vector<Quantity> v;
  try {
    v = evaluate_vector(text, vars);
  } catch (const ValueError& e) {
    FAIL() << "threw: " << e.what();
  }
  ASSERT_EQ(v.size(), want.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    expect_rel(v[i].value, want[i], "component " + std::to_string(i));
    EXPECT_EQ(v[i].dimension, dims[i]) << "component " << i << " is " << v[i].dimension.si_unit();
  }
}

TEST(DeckValues, VectorTrailingUnitAppliesToAll) {
  expect_vector("0 0 -9.81 m/s^2", {0, 0, -9.81}, {Acceleration, Acceleration, Acceleration});
  expect_vector("1 2 mm", {1e-3, 2e-3}, {Length, Length});
  expect_vector("1.5 -2 3e2 kg/m^3", {1.5, -2, 300}, {Density, Density, Density});
  expect_vector("1 2 3", {1, 2, 3}, {None, None, None});
  expect_vector("20 30 degC", {293.15, 303.15}, {Temperature, Temperature});
}

TEST(DeckValues, VectorVariablesKeepTheirDimension) {
  DeckVariables vars = variables("L = 50 mm\nH = 10 mm\nT = 2 s\n");
  expect_vector("${L} 10 mm", {0.05, 0.01}, {Length, Length}, vars);
  expect_vector("${L} ${H}", {0.05, 0.01}, {Length, Length}, vars);
  expect_vector("${T} 10 mm", {2.0, 0.01}, {Time, Length}, vars);  // T stays a time
}

TEST(DeckValues, CommaVectors) {
  DeckVariables vars = variables("L = 50 mm\n");
  expect_vector("L/2, 10 mm", {0.025, 0.01}, {Length, Length}, vars);
  expect_vector("L/2, 10 mm, -L", {0.025, 0.01, -0.05}, {Length, Length, Length}, vars);
  expect_vector("max(1, 2) m, 3 m", {2, 3}, {Length, Length}, vars);  // commas inside parentheses
  expect_vector("1 + 2, 3 * 4", {3, 12}, {None, None}, vars);
}

TEST(DeckValues, VectorErrorsNameTheComponent) {
  DeckVariables vars = variables("L = 50 mm\n");
  auto error = [&](const std::string& text) {
    try {
      evaluate_vector(text, vars);
      ADD_FAILURE() << "'" << text << "' evaluated";
    } catch (const ValueError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("1, , 2").find("component 2 is empty"), std::string::npos);
  EXPECT_NE(error("1, 10^400").find("component 2: the value is not a finite number"), std::string::npos);
  EXPECT_NE(error("L, L + 1 s").find("component 2: the expression adds or compares"), std::string::npos);
  EXPECT_NE(error("1 ${nope}").find("'${nope}' names no deck variable"), std::string::npos);
}

TEST(DeckValues, SplitComponentsAndNames) {
  EXPECT_EQ(split_components("a b  c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_components(" f(x, y) , 2 "), (std::vector<std::string>{"f(x, y)", "2"}));
  EXPECT_EQ(split_components("1,2,"), (std::vector<std::string>{"1", "2", ""}));
  EXPECT_EQ(split_names("a b,c ,, d"), (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_TRUE(split_names("").empty());
}

TEST(DeckValues, Booleans) {
  for (const char* t : {"true", "yes", "on", "1", "TRUE", " Yes "}) EXPECT_TRUE(parse_bool(t)) << t;
  for (const char* f : {"false", "no", "off", "0", "False"}) EXPECT_FALSE(parse_bool(f)) << f;
  for (const char* bad : {"maybe", "", "2", "truee"}) EXPECT_THROW(parse_bool(bad), ValueError) << bad;
}

// ---- functions of x, y, z, t ----

TEST(DeckValues, ExpressionOfSpace) {
  DeckVariables vars = variables("v0 = 2 m/s\nL = 50 mm\n");
  Expression e("v0 * x / L", vars);
  expect_rel(e(0.025, 0, 0, 0), 1.0);
  expect_rel(e(0.05, 1, 2, 3), 2.0);
  expect_rel(e({-0.05, 0, 0}, 0), -2.0);
  EXPECT_TRUE(e.uses_space());
  EXPECT_FALSE(e.uses_time());
  Quantity q = e.probe();
  EXPECT_EQ(q.dimension, Velocity);
  EXPECT_EQ(e.text(), "v0 * x / L");
  // The probe does not disturb later evaluations.
  expect_rel(e(0.025, 0, 0, 0), 1.0);
}

TEST(DeckValues, ExpressionOfTime) {
  DeckVariables vars = variables("T = 2 s\nA = 3 mm\n");
  Expression e("A * sin(2*pi*t/T)", vars);
  EXPECT_TRUE(e.uses_time());
  EXPECT_FALSE(e.uses_space());
  expect_rel(e(0, 0, 0, 0.5), 3e-3);  // a quarter period
  EXPECT_NEAR(e(0, 0, 0, 1.0), 0.0, 1e-15);
  EXPECT_EQ(e.probe().dimension, Length);
}

TEST(DeckValues, ExpressionCoordinatesAreLengths) {
  DeckVariables vars;
  EXPECT_EQ(Expression("x", vars).probe().dimension, Length);
  EXPECT_EQ(Expression("x*y*z", vars).probe().dimension, Dimension({3, 0, 0, 0}));
  EXPECT_EQ(Expression("x / t", vars).probe().dimension, Velocity);
  EXPECT_EQ(Expression("sqrt(x^2 + y^2)", vars).probe().dimension, Length);
  EXPECT_THROW(Expression("x + t", vars), ValueError);
  EXPECT_THROW(Expression("sin(x)", vars), ValueError);
}

TEST(DeckValues, ExpressionWithUnit) {
  DeckVariables vars;
  Expression e("3 m/s", vars);
  expect_rel(e(1, 2, 3, 4), 3.0);
  EXPECT_EQ(e.probe().dimension, Velocity);
  Expression hot("20 degC", vars);
  expect_rel(hot(0, 0, 0, 0), 293.15);
  EXPECT_EQ(hot.probe().dimension, Temperature);
  Expression zero("0", vars);
  EXPECT_EQ(zero(1, 1, 1, 1), 0.0);
  EXPECT_TRUE(zero.probe().dimension.dimensionless());
  try {
    Expression bad("x m/s", vars);
    FAIL() << "a unit on a length expression was accepted";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("is already a length"), std::string::npos) << e.what();
  }
}

TEST(DeckValues, ExpressionErrors) {
  DeckVariables vars = variables("L = 50 mm\n");
  EXPECT_THROW(Expression("", vars), ValueError);
  EXPECT_THROW(Expression("x * * L", vars), ValueError);
  EXPECT_THROW(Expression("${nope} * x", vars), ValueError);
  try {
    Expression e("w * x", vars);
    FAIL();
  } catch (const ValueError& e) {
    ASSERT_FALSE(e.notes.empty());
    EXPECT_NE(e.notes[0].find("'w' is not a variable"), std::string::npos) << e.notes[0];
  }
}

TEST(DeckValues, ExpressionsCopyAndMove) {
  DeckVariables vars = variables("L = 50 mm\n");
  Expression a("x / L", vars);
  Expression b = a;
  expect_rel(b(0.1, 0, 0, 0), 2.0);
  expect_rel(a(0.05, 0, 0, 0), 1.0);  // the copy has its own variables
  expect_rel(b(0.1, 0, 0, 0), 2.0);
  Expression c("t", vars);
  c = a;
  expect_rel(c(0.15, 0, 0, 0), 3.0);
  EXPECT_EQ(c.text(), "x / L");
  Expression d = std::move(c);
  expect_rel(d(0.2, 0, 0, 0), 4.0);
}

TEST(DeckValues, VectorExpressionEvaluatesEachComponent) {
  DeckVariables vars = variables("v0 = 2 m/s\nL = 50 mm\n");
  VectorExpression ve;
  for (const auto& part : split_components("v0 * x / L, -v0 * y / L")) ve.components.emplace_back(part, vars);
  auto v = ve({0.025, 0.05, 0.0}, 0.0);
  expect_rel(v[0], 1.0);
  expect_rel(v[1], -2.0);
  EXPECT_EQ(v[2], 0.0);  // missing components are zero
  for (const auto& c : ve.components) EXPECT_EQ(c.probe().dimension, Velocity);
}

// ---- hostile values: rejected cleanly, without a crash or a hang ----

TEST(DeckValues, HostileValuesAreRejectedQuickly) {
  DeckVariables vars;
  // A 25000-digit number (std::regex used to overflow the stack on it).
  std::string digits(25000, '9');
  EXPECT_THROW(evaluate_scalar(digits, vars), ValueError);
  EXPECT_THROW(evaluate_vector(digits + " m", vars), ValueError);
  std::string longest(9000, '9');  // below the length limit: a non-finite number
  EXPECT_NE(scalar_error(longest + " m", vars).find("cannot evaluate"), std::string::npos);
  // Deeply nested parentheses in a unit.
  std::string parens = "1 " + std::string(5000, '(') + "m" + std::string(5000, ')');
  EXPECT_THROW(evaluate_scalar(parens, vars), ValueError);
  EXPECT_FALSE(parse_unit(std::string(100000, '(') + "m").has_value());
  std::string error;
  EXPECT_FALSE(parse_unit(std::string(40, '(') + "m" + std::string(40, ')'), &error).has_value());
  EXPECT_EQ(error, "parentheses nested too deeply");
  EXPECT_TRUE(parse_unit("((m/s))^2").has_value());
  // A megabyte of blanks and ones.
  std::string ones;
  for (int i = 0; i < 500000; ++i) ones += "1 ";
  EXPECT_NE(scalar_error(ones, vars).find("longer than 10000 characters"), std::string::npos);
  try {
    evaluate_vector(ones, vars);
    ADD_FAILURE();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("longer than 10000 characters"), std::string::npos);
  }
  EXPECT_THROW(Expression(ones, vars), ValueError);
}

}  // namespace

// Variables named like unit symbols (W is also the watt, g the gram) are still variables when
// referenced as ${W}, also in whitespace-separated vectors.
TEST(DeckValues, ReferencesToVariablesNamedLikeUnits) {
  DeckVariables vars = variables("L = 50 mm\nW = 10 mm\ng = 9.81 m/s^2\n");
  std::vector<Quantity> v = evaluate_vector("${L} ${W} ${W}", vars);
  ASSERT_EQ(v.size(), 3u);
  expect_rel(v[0].value, 0.05);
  expect_rel(v[1].value, 0.01);
  EXPECT_EQ(v[2].dimension, Dimension({1, 0, 0, 0}));
  expect_quantity("2 * ${W}", 0.02, Dimension{1, 0, 0, 0}, vars);
  std::vector<Quantity> a = evaluate_vector("0 -${g}", vars);
  ASSERT_EQ(a.size(), 2u);
  expect_rel(a[1].value, -9.81);
  // Error messages show the reference as written, not its internal name.
  std::string err = scalar_error("${W} + 1 s", vars);
  EXPECT_NE(err.find("different dimensions"), std::string::npos) << err;
  EXPECT_EQ(err.find("__ref_"), std::string::npos) << err;
  std::string bad = scalar_error("${W} * nope", vars);
  EXPECT_EQ(bad.find("__ref_"), std::string::npos) << bad;
  EXPECT_NE(bad.find("${W}"), std::string::npos) << bad;
}
