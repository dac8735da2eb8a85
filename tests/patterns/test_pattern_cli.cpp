// `adaptsph pattern` and `adaptsph pattern-map`, run the way a user runs them.
#include "../support/shell.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using adaptsph::testing::shell_quote;
using Result = adaptsph::testing::ShellResult;

Result sh(const std::string& args) { return adaptsph::testing::run_shell(shell_quote(ADAPTSPH_EXE) + " " + args + " 2>&1"); }

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("adaptsph-pattern-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

double number_after(const std::string& text, const std::string& label) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(label + "\\s*=\\s*([-+0-9.eE]+)"))) return NAN;
  return std::stod(m[1]);
}

std::vector<std::vector<double>> child_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!std::regex_match(line, std::regex("\\s*[0-9]+(\\s+[-0-9.]+)+\\s*"))) continue;
    std::istringstream fields(line);
    std::vector<double> row;
    double v;
    while (fields >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(PatternCli, PrintsOffsetsLambdaAndBothDisturbances) {
  Result r = sh("pattern --kernel gaussian --pattern hexagonal --centre --eps 0.6666666667 --alpha 0.95");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = child_rows(r.output);
  ASSERT_EQ(rows.size(), 7u) << r.output;  // index, x, y, lambda
  double total = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 4u) << r.output;
    const double radius = std::hypot(rows[i][1], rows[i][2]);
    EXPECT_NEAR(radius, i == 0 ? 0.0 : 1.0 / 3.0, 1e-7) << r.output;
    EXPECT_GT(rows[i][3], 0.0) << r.output;
    total += rows[i][3];
  }
  EXPECT_NEAR(total, 1.0, 1e-8);
  EXPECT_NEAR(number_after(r.output, "sum lambda"), 1.0, 1e-9) << r.output;
  const double e_opt = number_after(r.output, "E optimised masses"), e_equal = number_after(r.output, "E equal masses");
  EXPECT_GT(e_opt, 0.0) << r.output;
  EXPECT_LE(e_opt, e_equal) << r.output;

  Result three = sh("pattern --kernel wendland_c4 --pattern octahedral --dimension 3 --eps 0.5 --alpha 0.85 --masses equal");
  ASSERT_EQ(three.status, 0) << three.output;
  const auto rows3 = child_rows(three.output);
  ASSERT_EQ(rows3.size(), 6u) << three.output;
  for (const auto& row : rows3) {
    ASSERT_EQ(row.size(), 5u);
    EXPECT_NEAR(row[4], 1.0 / 6.0, 1e-9);
  }
}

TEST(PatternCli, NegativeMassesAreShownWithTheNearestAlpha) {
  Result r = sh("pattern --kernel gaussian --pattern triangular --centre --eps 0.6666666667 --alpha 0.9");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("<= 0"), std::string::npos) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("nearest alpha with positive masses: ([0-9.]+)"))) << r.output;
  EXPECT_NEAR(std::stod(m[1]), 0.945, 0.01) << r.output;
}

TEST(PatternCli, MapWritesCsvCriticalAlphaAndPicture) {
  const fs::path dir = temp_dir("map");
  const fs::path csv = dir / "hex.csv";
  Result r = sh("pattern-map --kernel gaussian --pattern hexagonal --centre --eps-range 0.6:0.6666666667:3 "
                "--alpha-range 0.9:1.0:11 -o " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "eps,alpha,min_lambda,positive");
  int rows = 0;
  while (std::getline(in, line)) {
    double eps, alpha, low;
    int positive;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%d", &eps, &alpha, &low, &positive), 4) << line;
    EXPECT_EQ(positive, low > 0.0 ? 1 : 0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 33);
  // The last eps row is 2/3: its positive interval starts near the paper's 0.945.
  std::ifstream crit(dir / "hex-critical.csv");
  std::getline(crit, line);
  EXPECT_EQ(line, "eps,alpha_from,alpha_to");
  double from_at_two_thirds = NAN;
  while (std::getline(crit, line)) {
    double eps, from;
    if (std::sscanf(line.c_str(), "%lf,%lf", &eps, &from) == 2 && std::abs(eps - 2.0 / 3.0) < 1e-6)
      from_at_two_thirds = from;
  }
  EXPECT_NEAR(from_at_two_thirds, 0.945, 0.01) << r.output;
  EXPECT_NE(r.output.find("0.66667"), std::string::npos) << r.output;  // the row for eps = 2/3 is printed
  const bool matplotlib = std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
  if (matplotlib)
    EXPECT_TRUE(fs::exists(dir / "hex.png")) << r.output;
  else
    EXPECT_NE(r.output.find("no picture"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(PatternCli, RefusesBadInput) {
  Result k = sh("pattern --kernel gausian --pattern cubical --eps 0.5 --alpha 0.85");
  EXPECT_EQ(k.status, 1) << k.output;
  EXPECT_NE(k.output.find("there is no kernel 'gausian'"), std::string::npos) << k.output;
  EXPECT_NE(k.output.find("gaussian"), std::string::npos) << k.output;
  Result d = sh("pattern --kernel gaussian --pattern hexagonal --dimension 3 --eps 0.5 --alpha 0.85");
  EXPECT_EQ(d.status, 1) << d.output;
  EXPECT_NE(d.output.find("cubical, octahedral, tetrahedral"), std::string::npos) << d.output;
  Result e = sh("pattern --kernel gaussian --pattern cubical --eps 2.5 --alpha 0.85");
  EXPECT_EQ(e.status, 1) << e.output;
  Result missing = sh("pattern --kernel gaussian --pattern cubical --eps 0.5");
  EXPECT_EQ(missing.status, 1) << missing.output;
  Result output = sh("pattern-map --kernel gaussian --pattern cubical");
  EXPECT_EQ(output.status, 1) << output.output;
  Result range = sh("pattern-map --kernel gaussian --pattern cubical --eps-range 0.5 -o /dev/null");
  EXPECT_EQ(range.status, 1) << range.output;
  Result other = sh("list --kernel gaussian");
  EXPECT_EQ(other.status, 1) << other.output;
}

TEST(PatternCli, UsageListsThePatternCommands) {
  Result r = sh("help");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("pattern --kernel K"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pattern-map --kernel K"), std::string::npos) << r.output;
}

// ---- the pattern inside a deck ---------------------------------------------------------------

namespace {

const std::string kDeck = std::string(ADAPTSPH_TEST_DATA_DIR) + "/decks/refined-block.deck";

}  // namespace

TEST(PatternDeck, PatternUnknownInTheDecksDimensionFailsTheCheck) {
  Result r = sh("check " + kDeck +
                " Problem/dimension=3 'Geometry/block/origin=0 0 0' 'Geometry/block/size=10mm 10mm 10mm' "
                "Refinement/Pattern/type=hexagonal");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("hexagonal pattern does not exist in 3D"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cubical, octahedral, tetrahedral"), std::string::npos) << r.output;
  Result ok = sh("check " + kDeck);
  EXPECT_EQ(ok.status, 0) << ok.output;
}

TEST(PatternDeck, NegativeMassesStopTheRunBeforeTheFirstStep) {
  const fs::path dir = temp_dir("deck");
  const std::string exe = ADAPTSPH_EXE;
  auto run = [&](const std::string& overrides) {
    Result r{-1, {}};
    const std::string cmd = "cd " + dir.string() + " && " + exe + " run " + kDeck + " " + overrides + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
  };
  Result bad = run("Refinement/Pattern/type=hexagonal Refinement/Pattern/centre=true "
                   "Refinement/Pattern/dispersion=0.6667 Refinement/Pattern/smoothing_length_ratio=0.9");
  EXPECT_EQ(bad.status, 1) << bad.output;
  for (const char* part : {"hexagonal pattern with centre", "kernel gaussian", "eps = 0.6667", "alpha = 0.9",
                           "smoothing_length_ratio=0.9", "masses = equal"})
    EXPECT_NE(bad.output.find(part), std::string::npos) << part << "\n" << bad.output;
  Result good = run("");
  EXPECT_EQ(good.status, 0) << good.output;
  EXPECT_NE(good.output.find("Refinement: cubical pattern, eps = 0.5, alpha = 0.85"), std::string::npos)
      << good.output;
  fs::remove_all(dir);
}
