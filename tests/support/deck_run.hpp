#pragma once
// Running a deck through the adaptsph executable, as a user does, and reading what it wrote.
// Header-only, for the tests that check whole runs; ADAPTSPH_EXE names the executable. `args` are
// passed as the shell reads them, so a caller quotes what needs quoting.
#include "shell.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace adaptsph::testing {

// One property of a test that reads a single run: a failure inside `f` names the property, so one
// test can check several properties of the run it shares.
template <class F>
void check_property(const char* property, F f) {
  SCOPED_TRACE(property);
  f();
}

struct DeckRun {
  int status = -1;
  std::string log;
  std::filesystem::path out;
  double seconds = 0;
};

/// `adaptsph <command> DECK Problem/output_directory=<temp> ARGS`; the output directory is
/// unique to this process and `tag`.
inline DeckRun run_deck(const std::string& deck, const std::string& tag, const std::string& args = "",
                        const std::string& command = "run") {
  namespace fs = std::filesystem;
  DeckRun r;
  r.out = fs::temp_directory_path() / ("adaptsph-test-" + std::to_string(::getpid()) + "-" + tag);
  fs::remove_all(r.out);
  std::string cmd = shell_quote(ADAPTSPH_EXE) + " " + command + " " + shell_quote(deck) +
                    " Problem/output_directory=" + shell_quote(r.out.string()) + " " + args + " 2>&1";
  auto t0 = std::chrono::steady_clock::now();
  ShellResult sh = run_shell(cmd);
  r.status = sh.status;
  r.log = std::move(sh.output);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ run      ] %s %s: %.1f s\n", deck.c_str(), args.c_str(), r.seconds);
  return r;
}

/// A CSV file with a header line: columns by name.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  bool has(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }
  double at(std::size_t row, const std::string& name) const {
    auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << "no column " << name;
    return it == names.end() ? 0.0 : rows.at(row).at(static_cast<std::size_t>(it - names.begin()));
  }
  std::vector<double> column(const std::string& name) const {
    auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << "no column " << name;
    std::vector<double> c;
    if (it == names.end()) return c;
    const std::size_t k = static_cast<std::size_t>(it - names.begin());
    for (const auto& r : rows) c.push_back(r.at(k));
    return c;
  }
};

inline Table read_csv(const std::filesystem::path& path) {
  Table t;
  std::ifstream in(path);
  std::string line, cell;
  if (!std::getline(in, line)) return t;
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) t.names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    if (row.size() == t.names.size()) t.rows.push_back(std::move(row));
  }
  return t;
}

// A test suite whose tests all read one run of a deck, made once for the suite (CTest runs each
// test in a process of its own, so such a suite holds one test that checks several properties).
// Derived provides `static DeckRun start()`; every test first checks that the run succeeded and
// wrote at least `kMinRows` history rows.
template <class Derived>
class SharedDeckRun : public ::testing::Test {
 protected:
  static constexpr std::size_t kMinRows = 50;
  static void SetUpTestSuite() {
    run_ = new DeckRun(Derived::start());
    history_ = new Table(read_csv(run_->out / "history.csv"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(run_->out);
    delete history_;
    delete run_;
    history_ = nullptr;
    run_ = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(run_->status, 0) << run_->log;
    ASSERT_GT(history_->rows.size(), kMinRows);
  }
  static inline DeckRun* run_ = nullptr;
  static inline Table* history_ = nullptr;
};

}  // namespace adaptsph::testing
