// Schema validation against a schema built here: unknown keys, missing and defaulted values,
// ranges, types, unit dimensions, vector sizes, and every mistake of a block in one pass.
#include <adaptsph/deck.hpp>
#include <adaptsph/schema.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace adaptsph;

namespace {

const Schema& test_schema() {
  static const Schema s = [] {
    Schema s("material", "test_solid", "A material with one parameter of every kind.");
    s.real("density", dim::density, "mass density").above(0);
    s.real("youngs_modulus", dim::pressure, "elastic modulus").above(0).optional("200 GPa");
    s.real("poisson_ratio", dim::none, "Poisson's ratio").at_least(0).below(0.5).optional("0.3");
    s.integer("layers", "number of layers").at_least(1).at_most(10).optional("3");
    s.boolean("plastic", "plastic flow on or off").optional("false");
    s.choice("model", {"linear", "tait", "stiffened"}, "equation of state").optional("linear");
    s.vector("origin", dim::length, "a point").optional("0 0 0");
    s.vector("axis", dim::none, "a fixed-size pair").components(2).optional("1 0");
    s.names("groups", "particle groups").optional("");
    s.string("label", "a free text").optional();
    s.function("temperature", dim::temperature, "initial temperature field").optional("293 K");
    s.vector_function("velocity", dim::velocity, "initial velocity field").optional("0, 0, 0");
    return s;
  }();
  return s;
}

struct Result {
  Deck deck;
  DeckVariables vars;
  Params params;
  Diagnostics diag;
};

// Validates the block [M] of `deck_text` (with the deck's variables) against test_schema().
Result check(const std::string& deck_text, int dimension = 3, const std::vector<std::string>& ignored = {}) {
  Result r;
  r.deck = parse_deck_text(deck_text, "s.deck");
  r.vars = DeckVariables::from_deck(r.deck.root, r.diag);
  EXPECT_FALSE(r.diag.has_errors()) << r.diag.format();
  const DeckBlock* m = r.deck.root.child("M");
  EXPECT_NE(m, nullptr);
  if (!m) return r;
  ValidationContext ctx{&r.vars, dimension};
  r.params = validate(*m, test_schema(), ctx, r.diag, ignored);
  return r;
}

std::string block(const std::string& body) { return "[M]\n" + body + "[]\n"; }

// One error at `where` whose message contains `fragment`.
void expect_one_error(const Result& r, const std::string& where, const std::string& fragment) {
  ASSERT_EQ(r.diag.error_count(), 1) << r.diag.format();
  EXPECT_EQ(r.diag.all()[0].location.str(), where) << r.diag.format();
  EXPECT_NE(r.diag.all()[0].message.find(fragment), std::string::npos) << r.diag.format();
}

TEST(DeckSchema, GoodBlockIsReadInSiUnits) {
  Result r = check(
      "E = 70 GPa\n"
      "v0 = 2 m/s\n"
      "L = 50 mm\n" +
      block("  density = 2.7 g/cm^3\n"
            "  youngs_modulus = ${E}\n"
            "  poisson_ratio = 0.33\n"
            "  layers = 4\n"
            "  plastic = yes\n"
            "  model = tait\n"
            "  origin = '1 2 3 mm'\n"
            "  axis = '0 1'\n"
            "  groups = 'left, right'\n"
            "  label = ${L} long\n"
            "  temperature = '300 + 10 * x / L K'\n"
            "  velocity = 'v0 * x / L, 0, -v0'\n"));
  ASSERT_FALSE(r.diag.has_errors()) << r.diag.format();
  const Params& p = r.params;
  EXPECT_NEAR(p.real("density"), 2700.0, 1e-9);
  EXPECT_NEAR(p.real("youngs_modulus"), 7e10, 1e-3);
  EXPECT_NEAR(p.real("poisson_ratio"), 0.33, 1e-15);
  EXPECT_EQ(p.integer("layers"), 4);
  EXPECT_TRUE(p.boolean("plastic"));
  EXPECT_EQ(p.string("model"), "tait");
  ASSERT_EQ(p.vector("origin").size(), 3u);
  EXPECT_NEAR(p.vector("origin")[2], 3e-3, 1e-15);
  EXPECT_EQ(p.vector("axis"), (std::vector<double>{0, 1}));
  EXPECT_EQ(p.names("groups"), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(p.string("label"), "50 mm long");
  EXPECT_NEAR(p.function("temperature")(0.01, 0, 0, 0), 302.0, 1e-12);
  auto v = p.vector_function("velocity")({0.025, 0, 0}, 0);
  EXPECT_NEAR(v[0], 1.0, 1e-12);
  EXPECT_EQ(v[1], 0.0);
  EXPECT_NEAR(v[2], -2.0, 1e-12);
  // Where each value came from.
  EXPECT_EQ(p.where("density").str(), "s.deck:5:13");
  EXPECT_EQ(p.block_path, "M");
  EXPECT_EQ(p.module, "material/test_solid");
}

TEST(DeckSchema, DefaultsAreApplied) {
  Result r = check(block("  density = 1000\n"));
  ASSERT_FALSE(r.diag.has_errors()) << r.diag.format();
  const Params& p = r.params;
  EXPECT_EQ(p.real("density"), 1000.0);  // a plain number is taken as SI
  EXPECT_NEAR(p.real("youngs_modulus"), 2e11, 1e-3);
  EXPECT_NEAR(p.real("poisson_ratio"), 0.3, 1e-15);
  EXPECT_EQ(p.integer("layers"), 3);
  EXPECT_FALSE(p.boolean("plastic"));
  EXPECT_EQ(p.string("model"), "linear");
  EXPECT_EQ(p.vector("origin"), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(p.vector("axis"), (std::vector<double>{1, 0}));
  EXPECT_TRUE(p.names("groups").empty());
  EXPECT_FALSE(p.has("label"));  // optional without a default: absent
  EXPECT_EQ(p.function("temperature")(1, 2, 3, 4), 293.0);
  EXPECT_EQ(p.vector_function("velocity")({1, 2, 3}, 4), (std::array<double, 3>{0, 0, 0}));
  // A default has no place in the deck.
  EXPECT_FALSE(p.where("layers").known());
  EXPECT_THROW(p.string("label"), std::logic_error);
  EXPECT_THROW(p.integer("density"), std::logic_error);  // read as the wrong type
}

TEST(DeckSchema, VectorFunctionUsesVariableReferences) {
  // ${v0} in a vector function keeps its dimension, as in a scalar function.
  Result r = check("v0 = 2 m/s\nL = 50 mm\nprofile = 'v0 * y / L, 0, 0'\n" +
                   block("  density = 1\n"
                         "  velocity = '${v0} * x / L, 0, ${v0}'\n"));
  ASSERT_FALSE(r.diag.has_errors()) << r.diag.format();
  auto v = r.params.vector_function("velocity")({0.05, 0, 0}, 0);
  EXPECT_NEAR(v[0], 2.0, 1e-12);
  EXPECT_NEAR(v[2], 2.0, 1e-12);
  // A text variable holding the whole list is expanded before splitting.
  Result t = check("v0 = 2 m/s\nL = 50 mm\nprofile = 'v0 * y / L, 0, 0'\n" +
                   block("  density = 1\n  velocity = ${profile}\n"));
  ASSERT_FALSE(t.diag.has_errors()) << t.diag.format();
  EXPECT_NEAR(t.params.vector_function("velocity")({0, 0.025, 0}, 0)[0], 1.0, 1e-12);
}

TEST(DeckSchema, UnknownKeyWithSuggestion) {
  Result r = check(block("  density = 1\n  poisson_raito = 0.3\n"));
  expect_one_error(r, "s.deck:3:3", "[M] 'poisson_raito' is not a parameter of material/test_solid");
  ASSERT_EQ(r.diag.all()[0].notes.size(), 1u);
  const std::string& note = r.diag.all()[0].notes[0];
  EXPECT_EQ(note.rfind("did you mean 'poisson_ratio'? valid: density, youngs_modulus, poisson_ratio", 0), 0u)
      << note;
  // Nothing close: no guess, only the list.
  r = check(block("  density = 1\n  zzzzzzzz = 1\n"));
  ASSERT_EQ(r.diag.error_count(), 1);
  EXPECT_EQ(r.diag.all()[0].notes[0].rfind("valid: density", 0), 0u) << r.diag.all()[0].notes[0];
}

TEST(DeckSchema, IgnoredKeysAreLeftToTheCaller) {
  Result r = check(block("  type = test_solid\n  density = 1\n"), 3, {"type"});
  EXPECT_FALSE(r.diag.has_errors()) << r.diag.format();
  EXPECT_FALSE(r.params.has("type"));
  r = check(block("  type = test_solid\n  density = 1\n"));
  expect_one_error(r, "s.deck:2:3", "'type' is not a parameter of");
}

TEST(DeckSchema, MissingRequiredIsReportedAtTheBlock) {
  Result r = check("\n" + block("  layers = 2\n"));
  expect_one_error(r, "s.deck:2:2", "[M] missing required parameter 'density' (real (density, kg/m^3))");
  EXPECT_EQ(r.diag.all()[0].notes, std::vector<std::string>{"density: mass density"});
}

TEST(DeckSchema, RangesWithInclusiveAndExclusiveBounds) {
  // poisson_ratio in [0, 0.5)
  EXPECT_FALSE(check(block("  density = 1\n  poisson_ratio = 0\n")).diag.has_errors());
  EXPECT_FALSE(check(block("  density = 1\n  poisson_ratio = 0.4999\n")).diag.has_errors());
  expect_one_error(check(block("  density = 1\n  poisson_ratio = 0.5\n")), "s.deck:3:19",
                   "[M] 'poisson_ratio' = 0.5 is out of range: must be [0, 0.5)");
  expect_one_error(check(block("  density = 1\n  poisson_ratio = -0.1\n")), "s.deck:3:19", "must be [0, 0.5)");
  // density > 0, in kg/m^3
  expect_one_error(check(block("  density = 0 kg/m^3\n")), "s.deck:2:13",
                   "'density' = 0 kg/m^3 is out of range: must be > 0 kg/m^3");
  expect_one_error(check(block("  density = -1 g/cm^3\n")), "s.deck:2:13", "must be > 0 kg/m^3");
  // layers in [1, 10], both inclusive
  EXPECT_FALSE(check(block("  density = 1\n  layers = 1\n")).diag.has_errors());
  EXPECT_FALSE(check(block("  density = 1\n  layers = 10\n")).diag.has_errors());
  expect_one_error(check(block("  density = 1\n  layers = 11\n")), "s.deck:3:12",
                   "'layers' = 11 is out of range: must be [1, 10]");
  expect_one_error(check(block("  density = 1\n  layers = 0\n")), "s.deck:3:12", "must be [1, 10]");
  // The range applies to the SI value: 0.2 MPa is 2e5 Pa > 0.
  EXPECT_FALSE(check(block("  density = 1\n  youngs_modulus = 0.2 MPa\n")).diag.has_errors());
}

TEST(DeckSchema, RangeTextOfSpecs) {
  ParamSpec p;
  EXPECT_EQ(p.range_text(), "");
  EXPECT_FALSE(p.has_range());
  EXPECT_EQ(p.above(0).range_text(), "> 0");
  EXPECT_EQ(ParamSpec{}.at_least(1).range_text(), ">= 1");
  EXPECT_EQ(ParamSpec{}.below(2).range_text(), "< 2");
  EXPECT_EQ(ParamSpec{}.at_most(3).range_text(), "<= 3");
  EXPECT_EQ(ParamSpec{}.above(0).at_most(1).range_text(), "(0, 1]");
  EXPECT_TRUE(ParamSpec{}.below(1).has_range());
  EXPECT_EQ(test_schema().find("model")->type_text(), "choice {linear, tait, stiffened}");
  EXPECT_EQ(test_schema().find("axis")->type_text(), "vector of 2");
  EXPECT_EQ(test_schema().find("youngs_modulus")->type_text(), "real (pressure, Pa)");
}

TEST(DeckSchema, WrongTypes) {
  expect_one_error(check(block("  density = 1\n  layers = 2.5\n")), "s.deck:3:12",
                   "[M] 'layers' expects an integer, got '2.5'");
  expect_one_error(check(block("  density = 1\n  layers = 2 m\n")), "s.deck:3:12",
                   "'layers' expects an integer, got '2 m' (a length)");
  EXPECT_EQ(check(block("  density = 1\n  layers = 2.0\n")).params.integer("layers"), 2);
  expect_one_error(check(block("  density = 1\n  plastic = maybe\n")), "s.deck:3:13",
                   "[M] 'plastic': 'maybe' is not a boolean; use true or false");
  Result r = check(block("  density = 1\n  model = tiat\n"));
  expect_one_error(r, "s.deck:3:11", "[M] 'model' cannot be 'tiat'");
  EXPECT_EQ(r.diag.all()[0].notes,
            std::vector<std::string>{"did you mean 'tait'? choices: linear, tait, stiffened"});
  expect_one_error(check(block("  density = steel\n")), "s.deck:2:13", "[M] 'density': cannot evaluate");
}

TEST(DeckSchema, WrongUnitDimension) {
  Result r = check(block("  density = 8960 m\n"));
  expect_one_error(r, "s.deck:2:13", "[M] 'density' expects a density, got '8960 m' (a length)");
  EXPECT_EQ(r.diag.all()[0].notes, std::vector<std::string>{"give it in kg/m^3 or a unit of density"});
  r = check(block("  density = 1\n  poisson_ratio = 0.3 mm\n"));
  expect_one_error(r, "s.deck:3:19", "'poisson_ratio' expects a plain number, got '0.3 mm' (a length)");
  EXPECT_EQ(r.diag.all()[0].notes, std::vector<std::string>{"remove the unit"});
  expect_one_error(check(block("  density = 1\n  origin = '1 2 3 s'\n")), "s.deck:3:13",
                   "'origin' expects a length, got '1 2 3 s' (a time)");
  expect_one_error(check(block("  density = 1\n  temperature = 'x'\n")), "s.deck:3:18",
                   "'temperature' expects a temperature, got 'x' (a length)");
  expect_one_error(check(block("  density = 1\n  velocity = 'x, 0, 0'\n")), "s.deck:3:15",
                   "'velocity' expects a velocity, got 'x, 0, 0' (a length)");
  // Through a variable.
  expect_one_error(check("rho = 5 kg\n" + block("  density = rho\n")), "s.deck:3:13",
                   "'density' expects a density, got 'rho' (a mass)");
}

TEST(DeckSchema, VectorSizes) {
  expect_one_error(check(block("  density = 1\n  origin = '1 2'\n")), "s.deck:3:13",
                   "[M] 'origin' needs 3 components (the problem is 3D), got 2 in '1 2'");
  EXPECT_FALSE(check(block("  density = 1\n  origin = '1 2'\n  velocity = '0, 0'\n"), 2).diag.has_errors());
  expect_one_error(check(block("  density = 1\n  origin = '1 2 3'\n  velocity = '0, 0'\n"), 2), "s.deck:3:13",
                   "'origin' needs 2 components (the problem is 2D), got 3");
  // A fixed count does not follow the problem's dimension.
  expect_one_error(check(block("  density = 1\n  axis = '1 0 0'\n")), "s.deck:3:11",
                   "'axis' needs 2 components, got 3 in '1 0 0'");
  expect_one_error(check(block("  density = 1\n  velocity = '0, 0'\n")), "s.deck:3:15",
                   "'velocity' needs 3 comma-separated expressions, got 2 in '0, 0'");
}

TEST(DeckSchema, ExpressionErrorsInValues) {
  expect_one_error(check(block("  density = 10^400 kg/m^3\n")), "s.deck:2:13",
                   "[M] 'density': the value is not a finite number");
  Result r = check("rho = 1000\n" + block("  density = ${rh}\n"));
  expect_one_error(r, "s.deck:3:13", "[M] 'density': '${rh}' names no deck variable");
  ASSERT_EQ(r.diag.all()[0].notes.size(), 1u);
  EXPECT_NE(r.diag.all()[0].notes[0].find("did you mean 'rho'?"), std::string::npos);
  // The column points into the value at the reference.
  r = check("rho = 1000\n" + block("  density = 2 * ${rh}\n"));
  ASSERT_EQ(r.diag.error_count(), 1);
  EXPECT_EQ(r.diag.all()[0].location.str(), "s.deck:3:17");
  expect_one_error(check("L = 1 m\n" + block("  density = 1\n  temperature = 'L + 1 s'\n")), "s.deck:4:18",
                   "'temperature': the expression adds or compares quantities of different dimensions");
}

TEST(DeckSchema, AllMistakesOfABlockInOnePass) {
  Result r = check(block(
      "  densty = 7700 kg/m^3\n"        // 2: unknown key (and not also "density missing")
      "  youngs_modulus = 200 m\n"      // 3: wrong dimension
      "  poisson_ratio = 0.7\n"         // 4: out of range
      "  layers = 1.5\n"                // 5: not an integer
      "  plastic = perhaps\n"           // 6: not a boolean
      "  model = stiff\n"               // 7: not a choice
      "  origin = '1 2'\n"              // 8: wrong size
      "  axis = '1 0 m'\n"              // 9: a unit on a dimensionless vector
      "  temperature = 'q * x'\n"       // 10: unknown name
      "  velocity = 'x/t, 0'\n"));      // 11: wrong size
  std::vector<std::string> where;
  for (const auto& d : r.diag.all()) where.push_back(d.location.str());
  EXPECT_EQ(where, (std::vector<std::string>{"s.deck:2:3", "s.deck:3:20", "s.deck:4:19", "s.deck:5:12",
                                             "s.deck:6:13", "s.deck:7:11", "s.deck:8:13", "s.deck:9:11",
                                             "s.deck:10:18", "s.deck:11:15"}))
      << r.diag.format();
  EXPECT_EQ(r.diag.error_count(), 10);
  for (const auto& d : r.diag.all())
    EXPECT_EQ(d.message.find("missing required parameter 'density'"), std::string::npos) << d.message;
  // Valid values next to the broken ones are still read.
  Result partly = check(block("  density = 1\n  layers = 1.5\n  model = tait\n  plastic = on\n"));
  EXPECT_EQ(partly.diag.error_count(), 1);
  EXPECT_EQ(partly.params.string("model"), "tait");
  EXPECT_TRUE(partly.params.boolean("plastic"));
  EXPECT_FALSE(partly.params.has("layers"));
}

TEST(DeckSchema, NoVariablesInTheContext) {
  Deck deck = parse_deck_text(block("  density = 5 kg/m^3\n"), "nv.deck");
  Diagnostics diag;
  Params p = validate(*deck.root.child("M"), test_schema(), ValidationContext{}, diag);
  EXPECT_FALSE(diag.has_errors()) << diag.format();
  EXPECT_EQ(p.real("density"), 5.0);
}

TEST(DeckSchema, FrameworkSchemasNameTheirBlock) {
  Schema s("framework", "Problem", "");
  s.integer("dimension", "").at_least(2).at_most(3);
  Deck deck = parse_deck_text("[Problem]\n  dimensoin = 2\n[]\n", "p.deck");
  Diagnostics diag;
  validate(*deck.root.child("Problem"), s, {}, diag);
  ASSERT_EQ(diag.error_count(), 1) << diag.format();
  EXPECT_EQ(diag.all()[0].message, "[Problem] 'dimensoin' is not a parameter of [Problem]");
  EXPECT_EQ(diag.all()[0].notes, std::vector<std::string>{"did you mean 'dimension'? valid: dimension"});
}

}  // namespace

namespace {

// A module's own input errors: at the parameter's place when the deck set it, at the block when
// the value is a default, and in the same form after construction (BlockErrors keeps no values).
TEST(ParamError, PointsAtTheParameterTheDeckSetOrAtTheBlock) {
  Result r = check("a = 1\n[M]\n  density = 7800 kg/m^3\n  layers = 4\n[]\n");
  ASSERT_FALSE(r.diag.has_errors()) << r.diag.format();
  auto format = [](const InputError& e) {
    const Diagnostic& d = e.diagnostics().all().at(0);
    return d.location.str() + " " + d.message;
  };
  EXPECT_EQ(format(r.params.param_error("layers", "four layers cannot be stacked here")),
            "s.deck:4:12 [M] 'layers': four layers cannot be stacked here");
  EXPECT_EQ(format(r.params.param_error("poisson_ratio", "is not for this model")),
            "s.deck:2:2 [M] 'poisson_ratio': is not for this model");
  EXPECT_EQ(format(r.params.block_error("selects no particles")), "s.deck:2:2 [M] selects no particles");
  const BlockErrors kept(r.params);
  r.params = Params{};  // the module keeps only its BlockErrors
  const InputError later = kept.param_error("layers", "too many", {"use at most 3"});
  EXPECT_EQ(format(later), "s.deck:4:12 [M] 'layers': too many");
  EXPECT_EQ(later.diagnostics().all().at(0).notes, std::vector<std::string>{"use at most 3"});
}

}  // namespace
