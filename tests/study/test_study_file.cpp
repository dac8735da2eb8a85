// Study files with mistakes: every one reported at file:line:column before anything runs.
#include "study.hpp"

#include "../support/registry.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

const std::string kPlate = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/verification/plate-oscillation.deck";

fs::path write_study(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("adaptsph-study-file-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".study");
  std::ofstream(file) << text;
  return file;
}

// Reads the study, building every case's plan but setting none up.
study::Study read(const fs::path& file) {
  Registry& registry = adaptsph::testing::loaded_registry();
  ModuleLoader loader(registry);
  study::ReadOptions options;
  options.estimate = false;
  return study::read_study(file, registry, loader, options);
}

// The study's errors, formatted; "" when it was read.
std::string errors_of(const fs::path& file) {
  try {
    read(file);
  } catch (const InputError& e) {
    return e.diagnostics().format();
  }
  return "";
}

const std::string kHead = "[Study]\n  deck = " + kPlate + "\n[]\n";  // lines 1-3
const std::string kOneCase = "[Cases]\n  [one]\n  []\n[]\n";             // lines 4-7

TEST(StudyFile, OverridesOfMissingKeysAreReportedWhereTheyAreWritten) {
  const fs::path f = write_study("overrides", kHead +
                                                  "[Cases]\n"                          // 4
                                                  "  [uniform]\n"                      // 5
                                                  "    kind = uniform\n"               // 6
                                                  "    nn = 3\n"                       // 7
                                                  "    Geometry/plat/spacing = 1 mm\n" // 8
                                                  "    Problem/end_tme = 1 s\n"        // 9
                                                  "    [sweep]\n"
                                                  "      n = '6, 8'\n"
                                                  "    []\n"
                                                  "  []\n"
                                                  "[]\n"
                                                  "[Quantities]\n"
                                                  "  [tip]\n"
                                                  "    type = final\n"
                                                  "    of = time\n"
                                                  "    unit = s\n"
                                                  "  []\n"
                                                  "[]\n");
  const std::string e = errors_of(f);
  const std::string at = f.string() + ":";
  EXPECT_NE(e.find(at + "7:5: error: the deck has no variable 'nn' to override"), std::string::npos) << e;
  EXPECT_NE(e.find(at + "8:14: error: the deck has no block [Geometry/plat]"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'plate'"), std::string::npos) << e;
  EXPECT_NE(e.find(at + "9:13: error: [Problem] 'end_tme' is not a parameter of [Problem]"), std::string::npos) << e;
  // Each once, though the sweep makes two cases of the block.
  EXPECT_EQ(e.find("'nn'"), e.rfind("'nn'")) << e;
}

TEST(StudyFile, AReferenceInTheWrongUnitAndAnUnknownMeasureAreErrors) {
  const fs::path f = write_study("units", kHead + kOneCase +
                                              "[Quantities]\n"              // 8
                                              "  [period]\n"
                                              "    type = final\n"
                                              "    of = time\n"
                                              "    unit = s\n"
                                              "    reference = 0.2565 m\n"  // 13
                                              "  []\n"
                                              "  [wobble]\n"
                                              "    type = maximum\n"        // 16
                                              "    unit = s\n"
                                              "  []\n"
                                              "[]\n");
  const std::string e = errors_of(f);
  EXPECT_NE(e.find(f.string() + ":13:17: error: [Quantities/period] 'reference': '0.2565 m' is a length, but the "
                                "quantity is in s (time)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(f.string() + ":16:12: error"), std::string::npos) << e;
  EXPECT_NE(e.find("'type' cannot be 'maximum'"), std::string::npos) << e;
  EXPECT_NE(e.find("choices: final, max, min, at_time, crossing, drop, expression"), std::string::npos) << e;
}

TEST(StudyFile, AnUnknownQuantityOrColumnInAnExpressionIsAnError) {
  const fs::path f = write_study("names", kHead + kOneCase +
                                              "[Columns]\n"
                                              "  tip = 'mean:position_y:tip, m'\n"
                                              "[]\n"
                                              "[Quantities]\n"
                                              "  [half_period]\n"
                                              "    type = crossing\n"
                                              "    of = tipp\n"                     // 14
                                              "    unit = s\n"
                                              "  []\n"
                                              "  [period]\n"
                                              "    type = expression\n"
                                              "    value = '2 * half_perod'\n"      // 19
                                              "    unit = s\n"
                                              "  []\n"
                                              "[]\n");
  const std::string e = errors_of(f);
  EXPECT_NE(e.find(f.string() + ":14:10: error: [Quantities/half_period] 'of': "), std::string::npos) << e;
  EXPECT_NE(e.find("'tipp'"), std::string::npos) << e;
  EXPECT_NE(e.find(f.string() + ":19:18: error: [Quantities/period] 'value': "), std::string::npos) << e;
  EXPECT_NE(e.find("half_perod"), std::string::npos) << e;
}

TEST(StudyFile, AnExtrapolatedReferenceNeedsAUniformSweepOfThree) {
  const fs::path f = write_study("extrapolated", kHead +
                                                     "[Cases]\n"
                                                     "  [uniform]\n"
                                                     "    kind = uniform\n"
                                                     "    [sweep]\n"
                                                     "      n = '6, 8'\n"
                                                     "    []\n"
                                                     "  []\n"
                                                     "[]\n"
                                                     "[Quantities]\n"
                                                     "  [t_end]\n"
                                                     "    type = final\n"
                                                     "    of = time\n"
                                                     "    unit = s\n"
                                                     "    reference = extrapolated\n"
                                                     "    from = uniform\n"  // 18
                                                     "  []\n"
                                                     "[]\n");
  const std::string e = errors_of(f);
  EXPECT_NE(e.find(f.string() + ":18:12: error: [Quantities/t_end] 'from': Richardson extrapolation needs at least 3 "
                                "uniform cases, [Cases/uniform] has 2"),
            std::string::npos)
      << e;
}

TEST(StudyFile, ACaseBlockMayRunItsOwnDeck) {
  const std::string tensile = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/tensile/tensile.deck";
  const std::string quantities = "[Quantities]\n  [t_end]\n    type = final\n    of = time\n    unit = s\n  []\n[]\n";
  const fs::path bad = write_study("own-deck-missing", kHead +
                                                         "[Cases]\n"
                                                         "  [other]\n"
                                                         "    deck = no-such.deck\n"  // 6
                                                         "  []\n"
                                                         "[]\n" + quantities);
  const std::string e = errors_of(bad);
  EXPECT_NE(e.find(bad.string() + ":6:12: error: [Cases/other] 'deck': there is no file"), std::string::npos) << e;

  const fs::path good = write_study("own-deck", kHead +
                                                  "[Cases]\n"
                                                  "  [plate]\n"
                                                  "  []\n"
                                                  "  [strip]\n"
                                                  "    deck = " + tensile + "\n"
                                                  "    adaptive = 0\n"  // a variable of the tensile deck only
                                                  "  []\n"
                                                  "[]\n" + quantities);
  const study::Study s = read(good);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].deck, fs::path(kPlate));
  EXPECT_EQ(s.cases[1].deck, fs::path(tensile));
  EXPECT_NEAR(s.cases[1].spacing, 0.5e-3, 1e-15);
}

TEST(StudyFile, AGoodStudyExpandsItsSweepsIntoNamedCases) {
  const fs::path f = write_study("good", kHead +
                                             "[Cases]\n"
                                             "  [grid]\n"
                                             "    [sweep]\n"
                                             "      n = '6, 8'\n"
                                             "      hfac = '1.3, 1.5'\n"
                                             "    []\n"
                                             "  []\n"
                                             "  [paired]\n"
                                             "    kind = uniform\n"
                                             "    [sweep]\n"
                                             "      combine = zip\n"
                                             "      n = '6, 8'\n"
                                             "      hfac = '1.3, 1.5'\n"
                                             "    []\n"
                                             "  []\n"
                                             "[]\n"
                                             "[Quantities]\n"
                                             "  [t_end]\n"
                                             "    type = final\n"
                                             "    of = time\n"
                                             "    unit = ms\n"
                                             "  []\n"
                                             "[]\n");
  const study::Study s = read(f);
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.cases[0].name, "grid/n=6,hfac=1.3");
  EXPECT_EQ(s.cases[3].name, "grid/n=8,hfac=1.5");
  EXPECT_EQ(s.cases[4].name, "paired/n=6,hfac=1.3");
  EXPECT_EQ(s.cases[5].name, "paired/n=8,hfac=1.5");
  EXPECT_TRUE(s.cases[5].uniform);
  EXPECT_FALSE(s.cases[0].uniform);
  EXPECT_NEAR(s.cases[5].spacing, 0.02 / 8, 1e-15);  // [Study] spacing = dx, the deck's H / n
  EXPECT_EQ(s.output_directory, f.parent_path() / "good-study");
}

}  // namespace
