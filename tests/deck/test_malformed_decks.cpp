// Malformed decks run through the real `adaptsph check`: every one must end with exit code 1
// and a clear message at the right file:line:column, never a crash, a hang or an internal error.
//
// Each tests/deck/malformed/*.deck says what it expects in its first comment lines:
//   # expect: LOC: fragment   an error at LOC whose message contains fragment (one line per error;
//                             the deck must report exactly that many errors). LOC is "line:column"
//                             in this deck, "path:line:column" with path relative to malformed/,
//                             "<...>:line:column" for command-line overrides, or "-" for this
//                             deck without a line (a mistake of the whole deck, such as a
//                             missing block).
//   # note: fragment          some note of the output contains fragment
//   # args: A=1 B/c=2         overrides passed after the deck (no spaces inside one override)
// Files under malformed/parts/ are only included by those decks.
#include "../support/shell.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kMalformed = ADAPTSPH_MALFORMED_DIR;

struct Outcome {
  int exit_code = -1;  ///< -1 when the process did not exit normally (a signal)
  std::string err;
  std::string out;
};

using adaptsph::testing::shell_quote;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A scratch directory per test, removed afterwards.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '-');
    path_ = fs::temp_directory_path() / ("adaptsph-malformed-" + name + "-" + std::to_string(std::random_device{}()));
    fs::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs `adaptsph check deck args...` with a time limit, capturing stdout and stderr.
Outcome run_check(const fs::path& deck, const std::vector<std::string>& args, const fs::path& scratch) {
  // The executable keeps a module-index cache; never let it touch the user's.
  const char* cache = std::getenv("ADAPTSPH_CACHE_DIR");
  if (!cache || !*cache) setenv("ADAPTSPH_CACHE_DIR", ADAPTSPH_TEST_CACHE_DIR, 1);
  fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  std::string cmd = "timeout -k 5 60 " + shell_quote(ADAPTSPH_EXECUTABLE) + " check " + shell_quote(deck.string());
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
  int status = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.err = slurp(err);
  o.out = slurp(out);
  return o;
}

struct Expectation {
  std::string location;  ///< as printed: "file:line:column", "file", or "" for none
  std::string fragment;
};

struct MalformedDeck {
  fs::path path;
  std::vector<Expectation> errors;
  std::vector<std::string> notes;
  std::vector<std::string> args;
  std::string problem;  ///< a mistake in the header itself
};

void PrintTo(const MalformedDeck& d, std::ostream* os) { *os << d.path.filename().string(); }

// Reads the "# expect:", "# note:" and "# args:" lines at the top of a malformed deck.
MalformedDeck read_expectations(const fs::path& path) {
  MalformedDeck d;
  d.path = path;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    auto field = [&](const std::string& tag, std::string& value) {
      if (line.rfind(tag, 0) != 0) return false;
      value = line.substr(tag.size());
      return true;
    };
    std::string v;
    if (field("# expect: ", v)) {
      // LOC is "-" or ends at the first "digits:digits: ".
      static const std::regex form(R"(^(-|.*?\d+:\d+): (.+)$)");
      static const std::regex bare(R"(^\d+:\d+$)");
      std::smatch m;
      if (!std::regex_match(v, m, form)) {
        d.problem = "cannot read '" + line + "'";
        continue;
      }
      Expectation e;
      std::string loc = m[1].str();
      e.fragment = m[2].str();
      if (loc == "-") {
        e.location = path.string();  // the deck as a whole
      } else if (std::regex_match(loc, bare)) {
        e.location = path.string() + ":" + loc;  // in this deck
      } else if (loc[0] == '<') {
        e.location = loc;  // "<command line, override N>"
      } else {
        std::size_t colon = loc.rfind(':', loc.rfind(':') - 1);  // relative to this deck's directory
        e.location = (path.parent_path() / loc.substr(0, colon)).string() + loc.substr(colon);
      }
      d.errors.push_back(e);
    } else if (field("# note: ", v)) {
      d.notes.push_back(v);
    } else if (field("# args: ", v)) {
      std::istringstream words(v);
      for (std::string w; words >> w;) d.args.push_back(w);
    }
  }
  if (d.errors.empty() && d.problem.empty()) d.problem = "no '# expect:' line";
  return d;
}

std::vector<MalformedDeck> all_malformed_decks() {
  std::vector<MalformedDeck> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(kMalformed, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".deck") out.push_back(read_expectations(entry.path()));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The checks every bad deck must pass: exit code 1, every expected error at its place, exactly
// that many errors, the closing summary, and no sign of a crash.
void expect_rejected(const Outcome& o, const std::vector<Expectation>& errors, const std::vector<std::string>& notes) {
  SCOPED_TRACE("stderr:\n" + o.err);
  EXPECT_EQ(o.exit_code, 1) << "exit code 124 is a hang, -1 a crash, 3 an internal error";
  EXPECT_EQ(o.err.find("internal error"), std::string::npos);
  EXPECT_EQ(o.out.find(": ok ("), std::string::npos) << "stdout: " << o.out;
  std::vector<std::string> lines = lines_of(o.err);
  for (const auto& e : errors) {
    std::string head = (e.location.empty() ? "" : e.location + ": ") + "error: ";
    bool found = std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
      return l.rfind(head, 0) == 0 && l.find(e.fragment, head.size()) != std::string::npos;
    });
    EXPECT_TRUE(found) << "no line '" << head << "...' containing '" << e.fragment << "'";
  }
  for (const auto& n : notes) {
    bool found = std::any_of(lines.begin(), lines.end(),
                             [&](const std::string& l) { return l.rfind("note: ", 0) == 0 && l.find(n) != std::string::npos; });
    EXPECT_TRUE(found) << "no note containing '" << n << "'";
  }
  int count = static_cast<int>(std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("error: ", 0) == 0 || l.find(": error: ") != std::string::npos;
  }));
  EXPECT_EQ(count, static_cast<int>(errors.size())) << "a different number of errors than expected";
  std::string summary = std::to_string(errors.size()) + (errors.size() == 1 ? " error" : " errors") + "; nothing was run.";
  EXPECT_FALSE(lines.empty() || lines.back() != summary) << "the last line should be '" << summary << "'";
}

class DeckMalformed : public ::testing::TestWithParam<MalformedDeck> {};

TEST_P(DeckMalformed, IsRejectedWithAClearMessage) {
  const MalformedDeck& d = GetParam();
  ASSERT_TRUE(d.problem.empty()) << d.path << ": " << d.problem;
  Scratch scratch;
  expect_rejected(run_check(d.path, d.args, scratch.path()), d.errors, d.notes);
}

INSTANTIATE_TEST_SUITE_P(DeckCorpus, DeckMalformed, ::testing::ValuesIn(all_malformed_decks()),
                         [](const ::testing::TestParamInfo<MalformedDeck>& info) {
                           std::string n = info.param.path.stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(DeckMalformedCorpus, HasAtLeastThirtyDecks) {
  EXPECT_GE(all_malformed_decks().size(), 30u) << "in " << kMalformed;
}

TEST(DeckMalformedCorpus, TheExpectationReaderUnderstandsEveryForm) {
  Scratch s;
  fs::path p = s.path() / "x.deck";
  std::ofstream(p) << "# expect: 7:5: is not a parameter of\n"
                      "# expect: parts/y.deck:2:1: include cycle: a: b\n"
                      "# expect: <command line, override 1>:1:17: has no value\n"
                      "# expect: -: the deck has no [Problem] block\n"
                      "# note: did you mean 'x'?\n"
                      "# args: A=1 B/c=2\n"
                      "L = 1\n"
                      "# expect: 1:1: not a header line any more\n";
  MalformedDeck d = read_expectations(p);
  EXPECT_TRUE(d.problem.empty()) << d.problem;
  ASSERT_EQ(d.errors.size(), 4u);
  EXPECT_EQ(d.errors[0].location, p.string() + ":7:5");
  EXPECT_EQ(d.errors[0].fragment, "is not a parameter of");
  EXPECT_EQ(d.errors[1].location, (s.path() / "parts/y.deck").string() + ":2:1");
  EXPECT_EQ(d.errors[1].fragment, "include cycle: a: b");
  EXPECT_EQ(d.errors[2].location, "<command line, override 1>:1:17");
  EXPECT_EQ(d.errors[3].location, p.string());
  EXPECT_EQ(d.errors[3].fragment, "the deck has no [Problem] block");
  EXPECT_EQ(d.notes, std::vector<std::string>{"did you mean 'x'?"});
  EXPECT_EQ(d.args, (std::vector<std::string>{"A=1", "B/c=2"}));
}

// The harness itself must be able to see a good deck pass, or every test above could pass vacuously.
TEST(DeckMalformedCorpus, AGoodDeckPasses) {
  Scratch s;
  Outcome o = run_check(fs::path(ADAPTSPH_SOURCE_DIR) / "decks/quickstart.deck", {}, s.path());
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find(": ok ("), std::string::npos) << o.out;
  EXPECT_TRUE(o.err.empty()) << o.err;
}

TEST(DeckMalformedCorpus, TenThousandNestedBlocks) {
  Scratch s;
  fs::path p = s.path() / "deep.deck";
  {
    std::ofstream out(p);
    for (int i = 0; i < 10000; ++i) out << "[b" << i << "]\n";
    for (int i = 0; i < 10000; ++i) out << "[]\n";
  }
  expect_rejected(run_check(p, {}, s.path()), {{p.string() + ":65:2", "blocks nested deeper than 64"}}, {});
}

TEST(DeckMalformedCorpus, HugeBinaryFileIsRefused) {
  Scratch s;
  fs::path p = s.path() / "huge.deck";
  {
    std::ofstream out(p, std::ios::binary);
    std::mt19937 rng(7);
    std::string chunk(1 << 20, '\0');
    for (int mib = 0; mib < 17; ++mib) {
      for (auto& c : chunk) c = static_cast<char>(rng());
      out << chunk;
    }
  }
  expect_rejected(run_check(p, {}, s.path()), {{"adaptsph", "is larger than 16 MiB"}}, {});
}

TEST(DeckMalformedCorpus, ThreeMistakesInOneRun) {
  Scratch s;
  fs::path p = s.path() / "three.deck";
  std::ofstream(p) << "L = 10 mm\n"                      // 1
                      "[Problem]\n"                      // 2
                      "  dimension = 2\n"                // 3
                      "  end_tme = 1 ms\n"               // 4: misspelled (one error, not also "end_time missing")
                      "[]\n"                             // 5
                      "[Geometry]\n"                     // 6
                      "  [block]\n"                      // 7
                      "    type = box\n"                 // 8
                      "    origin = '0 0'\n"             // 9
                      "    size = '${L} 5 mm'\n"         // 10
                      "    spacing = 1 mm\n"             // 11
                      "    density = 8960 m\n"           // 12: wrong dimension
                      "  []\n"                           // 13
                      "[]\n"                             // 14
                      "[Outputs]\n"                      // 15
                      "  [files]\n"                      // 16
                      "    type = vtkk\n"                // 17: unknown module
                      "  []\n"                           // 18
                      "[]\n"                              // 19
                      "[Integrator]\n"                   // 20
                      "  type = leapfrog\n"              // 21
                      "[]\n";
  const std::string f = p.string();
  expect_rejected(run_check(p, {}, s.path()),
                  {{f + ":4:3", "[Problem] 'end_tme' is not a parameter of [Problem]"},
                   {f + ":12:15", "[Geometry/block] 'density' expects a density, got '8960 m' (a length)"},
                   {f + ":17:12", "[Outputs/files] there is no output module 'vtkk'"}},
                  {"did you mean 'end_time'?", "did you mean 'vtk'?"});
}

}  // namespace
