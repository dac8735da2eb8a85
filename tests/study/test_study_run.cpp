// Studies run through the executable as a user runs them. The oscillating plate at 6, 8 and 12
// particles through the thickness: the period extrapolated from the sweep agrees with the
// Timoshenko beam's 0.2565 s within the extrapolation's uncertainty (the grid convergence index),
// at second order (the deck's convergence table, T(n) = 0.2572 s + 1.22 s / n^2). A case that stops
// (exit 2) is recorded with its diagnosis and the study goes on; a second run resumes: nothing
// runs again.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Shell {
  int status;
  std::string output;
};

Shell sh(const std::string& command) {
  Shell r{-1, ""};
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// A CSV file as rows of cells by column name (no quoted commas in the cells read here).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line, cell;
  std::vector<std::string> names;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) names.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    for (const auto& n : names) {
      std::getline(ls, cell, ',');
      row[n] = cell;
    }
    rows.push_back(row);
  }
  return rows;
}

const char* kStudy = R"(# the plate at three resolutions, and a case that stops
[Study]
  deck = DECK
  spacing = dx
[]
[Overrides]
  Problem/end_time = 0.17 s
  Outputs/particles/interval = 1 s
  Outputs/history/every = 5
[]
[Cases]
  [uniform]
    kind = uniform
    [sweep]
      n = '6, 8, 12'
    []
  []
  [unstable]
    # a density of 1e-300 kg/m^3 sends the particles to infinity within a few steps
    n = 6
    rho0 = 1e-300 kg/m^3
    Materials/rubber/density = 1e-300 kg/m^3
  []
[]
[Columns]
  tip = 'mean:position_y:tip, m'
[]
[Quantities]
  [half_period]
    type = crossing
    of = tip
    from_start = true
    unit = s
  []
  [period]
    type = expression
    value = '2 * half_period'
    unit = s
    reference = extrapolated
    from = uniform
  []
[]
)";

TEST(StudyRun, ThePlatesExtrapolatedPeriodMatchesTheTimoshenkoBeamAndAResumedStudyRunsNothing) {
  const fs::path dir = fs::temp_directory_path() / ("adaptsph-study-run-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = kStudy;
  const std::string deck = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/verification/plate-oscillation.deck";
  text.replace(text.find("DECK"), 4, deck);
  std::ofstream(dir / "plate.study") << text;
  const std::string cmd = std::string(ADAPTSPH_EXE) + " study " + (dir / "plate.study").string() + " -j 2";

  const Shell first = sh(cmd);
  ASSERT_EQ(first.status, 0) << first.output;
  std::printf("%s\n", first.output.c_str());
  const fs::path out = dir / "plate-study";
  const auto cases = read_csv(out / "study.csv");
  ASSERT_EQ(cases.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cases[i].at("status"), "finished") << cases[i].at("case");
    EXPECT_GT(std::stod(cases[i].at("particle_steps")), 0.0);
    EXPECT_GT(std::stod(cases[i].at("peak_memory_MiB")), 0.0);
    EXPECT_GT(std::stod(cases[i].at("cpu_s")), 0.0);
  }
  // The case that stopped: failed, exit 2, its diagnosis kept; the others ran after it.
  EXPECT_EQ(cases[3].at("case"), "unstable");
  EXPECT_EQ(cases[3].at("status"), "failed");
  EXPECT_EQ(cases[3].at("exit_code"), "2");
  EXPECT_NE(cases[3].at("diagnosis").find("non-finite"), std::string::npos) << cases[3].at("diagnosis");

  const auto refs = read_csv(out / "references.csv");
  ASSERT_EQ(refs.size(), 2u);
  ASSERT_EQ(refs[1].at("quantity"), "period");
  ASSERT_FALSE(refs[1].at("reference").empty()) << refs[1].at("warnings");
  const double extrapolated = std::stod(refs[1].at("reference")), uncertainty = std::stod(refs[1].at("uncertainty"));
  const double order = std::stod(refs[1].at("order"));
  std::printf("[ measured ] extrapolated period %.5f s +- %.5f s (order %.2f), Timoshenko 0.2565 s\n", extrapolated,
              uncertainty, order);
  EXPECT_LE(std::abs(extrapolated - 0.2565), uncertainty);
  // Second order, within the 25 % the tool allows between the orders of a sweep's triplets.
  EXPECT_NEAR(order, 2.0, 0.5);
  EXPECT_TRUE(fs::exists(out / "study.md"));
  EXPECT_TRUE(fs::exists(out / "plots" / "period-cost.png")) << first.output;

  const auto record_time = fs::last_write_time(out / "cases" / "uniform.n=12" / "case.record");
  const Shell second = sh(cmd);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("4 cases, 4 done before (same deck and build), 0 to run"), std::string::npos)
      << second.output;
  EXPECT_EQ(second.output.find("started"), std::string::npos) << second.output;
  EXPECT_EQ(fs::last_write_time(out / "cases" / "uniform.n=12" / "case.record"), record_time);
  EXPECT_EQ(read_csv(out / "study.csv")[2].at("period [s]"), cases[2].at("period [s]"));

  // Another override of one case runs that case alone again.
  text.replace(text.find("n = 6\n"), 6, "n = 7\n");
  std::ofstream(dir / "plate.study") << text;
  const Shell third = sh(cmd);
  EXPECT_NE(third.output.find("4 cases, 3 done before"), std::string::npos) << third.output;
  fs::remove_all(dir);
}

}  // namespace
