// The deck parser: blocks, paths, comments, quoting, legacy block forms, includes, limits,
// duplicate detection and command-line overrides, with exact file:line:column locations.
#include <adaptsph/deck.hpp>
#include <adaptsph/values.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("adaptsph-deck-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  fs::path path_;
};

// The errors of parsing `text`, or a test failure when it parses.
Diagnostics parse_errors(const std::string& text, const DeckLimits& limits = {}) {
  try {
    parse_deck_text(text, "bad.deck", ".", limits);
    ADD_FAILURE() << "the deck parsed:\n" << text;
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

Diagnostics file_errors(const fs::path& path) {
  try {
    parse_deck_file(path);
    ADD_FAILURE() << path << " parsed";
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

Diagnostics override_errors(Deck& deck, const std::vector<std::string>& overrides) {
  try {
    apply_overrides(deck, overrides);
    ADD_FAILURE() << "the overrides applied";
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

// Exactly one error, at `where` ("file:line:column"), whose message contains `fragment`.
void expect_single(const Diagnostics& d, const std::string& where, const std::string& fragment) {
  ASSERT_EQ(d.error_count(), 1) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), where) << d.format();
  EXPECT_NE(d.all()[0].message.find(fragment), std::string::npos) << d.format();
}

std::string loc(const SourceLocation& l) { return l.str() + "+" + std::to_string(l.length); }

// ---- structure ----

TEST(DeckParser, NestedBlocksPathsAndComments) {
  const std::string text =
      "# a deck\n"
      "L = 50 mm   # block length\n"
      "\n"
      "[Materials]\n"
      "  [steel]  # the only one\n"
      "    density = 7700 kg/m^3 # trailing comment\n"
      "    [EOS]\n"
      "      type = linear\n"
      "    []\n"
      "  []\n"
      "[]\n"
      "[Problem]\n"
      "\tdimension\t=\t2\n"
      "[]\n";
  Deck deck = parse_deck_text(text, "nested.deck");
  ASSERT_EQ(deck.root.entries.size(), 1u);
  const DeckEntry& l = deck.root.entries[0];
  EXPECT_EQ(l.key, "L");
  EXPECT_EQ(l.value, "50 mm");
  EXPECT_FALSE(l.quoted);
  EXPECT_EQ(loc(l.key_location), "nested.deck:2:1+1");
  EXPECT_EQ(loc(l.value_location), "nested.deck:2:5+5");

  EXPECT_EQ(deck.root.child_names(), (std::vector<std::string>{"Materials", "Problem"}));
  const DeckBlock* materials = deck.root.child("Materials");
  ASSERT_NE(materials, nullptr);
  EXPECT_EQ(materials->path, "Materials");
  EXPECT_EQ(loc(materials->location), "nested.deck:4:2+9");
  const DeckBlock* steel = materials->child("steel");
  ASSERT_NE(steel, nullptr);
  EXPECT_EQ(steel->path, "Materials/steel");
  EXPECT_EQ(loc(steel->location), "nested.deck:5:4+5");
  ASSERT_NE(steel->find("density"), nullptr);
  EXPECT_EQ(steel->find("density")->value, "7700 kg/m^3");
  EXPECT_EQ(loc(steel->find("density")->key_location), "nested.deck:6:5+7");
  EXPECT_EQ(loc(steel->find("density")->value_location), "nested.deck:6:15+11");
  const DeckBlock* eos = steel->child("EOS");
  ASSERT_NE(eos, nullptr);
  EXPECT_EQ(eos->path, "Materials/steel/EOS");
  EXPECT_EQ(eos->find("type")->value, "linear");
  EXPECT_EQ(steel->keys(), std::vector<std::string>{"density"});
  EXPECT_EQ(deck.root.child("Problem")->find("dimension")->value, "2");
  EXPECT_EQ(deck.root.child("Problem")->find("dimension")->value_location.column, 14);  // after tabs
  EXPECT_EQ(deck.root.child("Nope"), nullptr);
  EXPECT_EQ(deck.files, std::vector<std::string>{"nested.deck"});
}

TEST(DeckParser, QuotedAndUnquotedValues) {
  const std::string text =
      "[B]\n"
      "  a = '0 0 -9.81 m/s^2'\n"
      "  b = \"v0 * x / L, 0\"   # comment after a quoted value\n"
      "  c = 'has # inside'\n"
      "  d = plain words here\n"
      "  e=1\n"
      "  f = ''\n"
      "  name:with:colons = ok\n"
      "[]\n";
  Deck deck = parse_deck_text(text, "q.deck");
  const DeckBlock& b = *deck.root.child("B");
  EXPECT_EQ(b.find("a")->value, "0 0 -9.81 m/s^2");
  EXPECT_TRUE(b.find("a")->quoted);
  EXPECT_EQ(loc(b.find("a")->value_location), "q.deck:2:8+15");  // inside the quotes
  EXPECT_EQ(b.find("b")->value, "v0 * x / L, 0");
  EXPECT_TRUE(b.find("b")->quoted);
  EXPECT_EQ(b.find("c")->value, "has # inside");
  EXPECT_EQ(b.find("d")->value, "plain words here");
  EXPECT_FALSE(b.find("d")->quoted);
  EXPECT_EQ(b.find("e")->value, "1");
  EXPECT_EQ(loc(b.find("e")->value_location), "q.deck:6:5+1");
  EXPECT_EQ(b.find("f")->value, "");
  EXPECT_TRUE(b.find("f")->quoted);
  EXPECT_EQ(b.find("name:with:colons")->value, "ok");
}

TEST(DeckParser, QuotedValuesMaySpanLines) {
  const std::string text =
      "[B]\n"
      "  v = '1,\n"
      "       2,\n"
      "       3'\n"
      "  w = 4\n"
      "  v = 5\n"
      "[]\n";
  // The duplicate on line 6 proves that line numbers after the multi-line value are right.
  Diagnostics d = parse_errors(text);
  expect_single(d, "bad.deck:6:3", "'v' is set twice in [B]");
  ASSERT_EQ(d.all()[0].notes.size(), 1u);
  EXPECT_EQ(d.all()[0].notes[0], "first set at bad.deck:2:3");

  Deck deck = parse_deck_text("[B]\n  v = '1,\n  2'\n[]\n", "m.deck");
  EXPECT_EQ(deck.root.child("B")->find("v")->value, "1,   2");
}

TEST(DeckParser, CrLfLineEndings) {
  Deck deck = parse_deck_text("L = 1 mm\r\n[A]\r\n  k = v  \r\n  q = 'x y'\r\n[]\r\n", "crlf.deck");
  EXPECT_EQ(deck.root.find("L")->value, "1 mm");
  EXPECT_EQ(deck.root.child("A")->find("k")->value, "v");
  EXPECT_EQ(deck.root.child("A")->find("q")->value, "x y");
}

TEST(DeckParser, EmptyAndCommentOnlyDecks) {
  EXPECT_TRUE(parse_deck_text("", "e.deck").root.entries.empty());
  Deck deck = parse_deck_text("# only\n   # comments\n\n\t\n", "c.deck");
  EXPECT_TRUE(deck.root.entries.empty());
  EXPECT_TRUE(deck.root.children.empty());
  EXPECT_TRUE(parse_deck_text("[A]\n[]", "noeol.deck").root.child("A"));  // no final newline
}

TEST(DeckParser, LegacyBlockForms) {
  const std::string text =
      "[Materials]\n"
      "  [./steel]\n"
      "    density = 1\n"
      "  [../]\n"
      "  [./copper]\n"
      "  [../]\n"
      "[]\n";
  Deck deck = parse_deck_text(text, "legacy.deck");
  const DeckBlock* m = deck.root.child("Materials");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->child_names(), (std::vector<std::string>{"steel", "copper"}));
  EXPECT_EQ(m->child("steel")->path, "Materials/steel");
  EXPECT_EQ(m->child("steel")->find("density")->value, "1");
  // The location points at the name, not at the "./".
  EXPECT_EQ(loc(m->child("steel")->location), "legacy.deck:2:6+5");
  EXPECT_EQ(loc(m->child("copper")->location), "legacy.deck:5:6+6");
}

TEST(DeckParser, SameNameInDifferentParentsIsFine) {
  Deck deck = parse_deck_text("[A]\n [X]\n []\n[]\n[B]\n [X]\n []\n[]\n", "ok.deck");
  EXPECT_EQ(deck.root.child("A")->child("X")->path, "A/X");
  EXPECT_EQ(deck.root.child("B")->child("X")->path, "B/X");
}

// ---- syntax errors, each at its exact place ----

TEST(DeckParser, UnterminatedBlock) {
  Diagnostics d = parse_errors("[Problem]\n  dimension = 2\n  [Inner]\n  []\n");
  expect_single(d, "bad.deck:1:2", "block [Problem] is never closed");
  EXPECT_EQ(d.all()[0].notes, std::vector<std::string>{"close it with '[]'"});
  // Two open blocks: both reported.
  EXPECT_EQ(parse_errors("[A]\n  [B]\n").error_count(), 2);
}

TEST(DeckParser, UnterminatedString) {
  Diagnostics d = parse_errors("[A]\n  name = 'steel\n  other = 1\n[]\n");
  expect_single(d, "bad.deck:2:10", "unterminated string: missing closing '");
  expect_single(parse_errors("a = \"x\n"), "bad.deck:1:5", "missing closing \"");
}

TEST(DeckParser, StrayClose) {
  expect_single(parse_errors("a = 1\n  []\n"), "bad.deck:2:3", "'[]' closes no block");
  expect_single(parse_errors("[../]\n"), "bad.deck:1:1", "'[]' closes no block");
}

TEST(DeckParser, MissingClosingBracket) {
  Diagnostics d = parse_errors("[A]\n  [B\n  []\n[]\n");
  ASSERT_GE(d.error_count(), 1) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), "bad.deck:2:3");
  EXPECT_NE(d.all()[0].message.find("block header is missing its closing ']'"), std::string::npos);
  // The one mistake is reported once, not again as a stray '[]' further down.
  EXPECT_EQ(d.error_count(), 1) << d.format();
}

TEST(DeckParser, BadBlockNames) {
  for (const char* name : {"1st", "a b", "-x", "a/b", "a$"}) {
    Diagnostics d = parse_errors("[" + std::string(name) + "]\n[]\n");
    expect_single(d, "bad.deck:1:2", "'" + std::string(name) + "' is not a valid block name");
  }
}

TEST(DeckParser, TextAfterBlockHeader) {
  Diagnostics d = parse_errors("[Problem] dimension = 2\n  end_time = 1\n[]\n");
  EXPECT_EQ(d.all()[0].location.str(), "bad.deck:1:11") << d.format();
  EXPECT_NE(d.all()[0].message.find("unexpected text 'dimension = 2'"), std::string::npos);
  // The block is still opened, so the closing '[]' does not cascade into a second error.
  EXPECT_EQ(d.error_count(), 1) << d.format();
  expect_single(parse_errors("[A]\n[] junk\n"), "bad.deck:2:4", "unexpected text 'junk'");
}

TEST(DeckParser, ControlBytes) {
  std::string text = "a = 1\nb = 2\x01\n";
  expect_single(parse_errors(text), "bad.deck:2:6", "unexpected control character (byte 0x01)");
  std::string nul = std::string("x = 1\n\0\0\0garbage\n", 17);
  expect_single(parse_errors(nul), "bad.deck:2:1", "(byte 0x00)");
  expect_single(parse_errors("k = v\x7f\n"), "bad.deck:1:6", "(byte 0x7f)");
  // The quoted source line is tamed: no raw control byte reaches the terminal.
  Diagnostics d = parse_errors(text);
  EXPECT_EQ(d.format().find('\x01'), std::string::npos);
}

TEST(DeckParser, BinaryGarbageReportsManyLinesButStops) {
  std::mt19937 rng(42);
  std::string garbage;
  for (int i = 0; i < 200000; ++i) garbage += static_cast<char>(rng() & 0xff);
  Diagnostics d = parse_errors(garbage);
  EXPECT_GE(d.error_count(), 1);
  EXPECT_LE(d.error_count(), DeckLimits{}.max_errors + 1);
}

TEST(DeckParser, EntriesWithoutValues) {
  expect_single(parse_errors("[A]\n  spacing =\n[]\n"), "bad.deck:2:3", "'spacing' has no value");
  expect_single(parse_errors("[A]\n  spacing =   # nothing\n[]\n"), "bad.deck:2:3", "'spacing' has no value");
  Diagnostics d = parse_errors("[A]\n  spacing 1 mm\n[]\n");
  expect_single(d, "bad.deck:2:3", "expected 'key = value', '[Block]' or '[]', got 'spacing 1 mm'");
  EXPECT_EQ(d.all()[0].notes, std::vector<std::string>{"a parameter is written 'key = value'"});
  expect_single(parse_errors("= 5\n"), "bad.deck:1:1", "expected 'key = value'");
  expect_single(parse_errors("  9lives = 5\n"), "bad.deck:1:3", "expected 'key = value'");
}

TEST(DeckParser, UnknownDirective) {
  Diagnostics d = parse_errors("!define X 3\n");
  expect_single(d, "bad.deck:1:1", "unknown directive '!define'");
  EXPECT_EQ(d.all()[0].notes, std::vector<std::string>{"the only directive is '!include FILE'"});
  // A longer word that merely starts with "!include" is not the include directive.
  expect_single(parse_errors("!included x.deck\n"), "bad.deck:1:1", "unknown directive '!included'");
  expect_single(parse_errors("  !include\n"), "bad.deck:1:3", "'!include' needs a file name");
}

TEST(DeckParser, DuplicateKeys) {
  Diagnostics d = parse_errors("L = 1\n[A]\n  k = 1\n  k = 2\n[]\nL = 2\n");
  ASSERT_EQ(d.error_count(), 2) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), "bad.deck:4:3");
  EXPECT_EQ(d.all()[0].message, "'k' is set twice in [A]");
  EXPECT_EQ(d.all()[0].notes, std::vector<std::string>{"first set at bad.deck:3:3"});
  EXPECT_EQ(d.all()[1].location.str(), "bad.deck:6:1");
  EXPECT_EQ(d.all()[1].message, "'L' is set twice in the deck's variables");
}

TEST(DeckParser, DuplicateSiblingBlocks) {
  Diagnostics d = parse_errors("[Outputs]\n  [vtk]\n  []\n  [vtk]\n  []\n[]\n[Outputs]\n[]\n");
  ASSERT_EQ(d.error_count(), 2) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), "bad.deck:4:4");
  EXPECT_EQ(d.all()[0].message, "block [vtk] appears twice in [Outputs]");
  EXPECT_EQ(d.all()[0].notes, std::vector<std::string>{"first defined at bad.deck:2:4"});
  EXPECT_EQ(d.all()[1].location.str(), "bad.deck:7:2");
  EXPECT_EQ(d.all()[1].message, "block [Outputs] appears twice in the deck");
}

TEST(DeckParser, AllSyntaxErrorsInOnePass) {
  const std::string text =
      "[A]\n"
      "  k =\n"           // 2: no value
      "  !bogus\n"        // 3: unknown directive
      "  [1x]\n"          // 4: bad block name (still opened)
      "  []\n"
      "  k2 1\n"          // 6: no '='
      "  k3 = 1\n"
      "  k3 = 2\n"        // 8: duplicate
      "[]\n"
      "[]\n";             // 10: stray close
  Diagnostics d = parse_errors(text);
  std::vector<std::string> where;
  for (const auto& e : d.all()) where.push_back(e.location.str());
  EXPECT_EQ(where, (std::vector<std::string>{"bad.deck:2:3", "bad.deck:3:3", "bad.deck:4:4", "bad.deck:6:3",
                                             "bad.deck:8:3", "bad.deck:10:1"}))
      << d.format();
  EXPECT_EQ(d.error_count(), 6);
}

// ---- limits ----

TEST(DeckParser, NestingDepthLimit) {
  auto nested = [](int n) {
    std::string t;
    for (int i = 0; i < n; ++i) t += "[b" + std::to_string(i) + "]\n";
    for (int i = 0; i < n; ++i) t += "[]\n";
    return t;
  };
  EXPECT_NO_THROW(parse_deck_text(nested(64), "deep.deck"));
  expect_single(parse_errors(nested(65)), "bad.deck:65:2", "blocks nested deeper than 64");
  // 10000 levels: one error, no stack overflow, no cascade of "never closed".
  expect_single(parse_errors(nested(10000)), "bad.deck:65:2", "blocks nested deeper than 64");
  DeckLimits shallow;
  shallow.max_depth = 3;
  expect_single(parse_errors(nested(4), shallow), "bad.deck:4:2", "blocks nested deeper than 3");
}

TEST(DeckParser, ErrorCountLimit) {
  std::string text;
  for (int i = 0; i < 500; ++i) text += "junk line " + std::to_string(i) + "\n";
  Diagnostics d = parse_errors(text);
  EXPECT_EQ(d.error_count(), DeckLimits{}.max_errors + 1);
  EXPECT_EQ(d.all().back().message, "too many errors; stopped reading the deck");

  DeckLimits few;
  few.max_errors = 5;
  d = parse_errors(text, few);
  EXPECT_EQ(d.error_count(), 6) << d.format();
  EXPECT_EQ(d.all().back().message, "too many errors; stopped reading the deck");
}

TEST(DeckParser, FileSizeLimit) {
  TempDir dir;
  fs::path p = dir.write("big.deck", std::string(4096, '#'));
  DeckLimits small;
  small.max_file_size = 1000;
  try {
    parse_deck_file(p, small);
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().error_count(), 1);
    const std::string& m = e.diagnostics().all()[0].message;
    EXPECT_NE(m.find("is larger than 1000 bytes"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(parse_deck_file(p));
}

// ---- files and includes ----

TEST(DeckParser, ParseFileRecordsLocations) {
  TempDir dir;
  fs::path p = dir.write("main.deck", "L = 1 mm\n[A]\n  k = 2\n[]\n");
  Deck deck = parse_deck_file(p);
  EXPECT_EQ(deck.main_file, p);
  EXPECT_EQ(deck.files, std::vector<std::string>{p.string()});
  EXPECT_EQ(deck.root.child("A")->find("k")->key_location.str(), p.string() + ":3:3");
}

TEST(DeckParser, MissingDeckFile) {
  TempDir dir;
  Diagnostics d = file_errors(dir.path() / "nope.deck");
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_NE(d.all()[0].message.find("cannot open deck file '" + (dir.path() / "nope.deck").string() + "'"),
            std::string::npos)
      << d.format();
  d = file_errors(dir.path());  // a directory
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_NE(d.all()[0].message.find("is not a regular file"), std::string::npos) << d.format();
}

TEST(DeckParser, IncludesAreRelativeToTheIncludingFile) {
  TempDir dir;
  fs::path main = dir.write("main.deck",
                            "L = 1 mm\n"
                            "!include parts/vars.deck\n"
                            "[Geometry]\n"
                            "  !include 'parts/block.deck'   # quoted, with a comment\n"
                            "[]\n");
  dir.write("parts/vars.deck", "H = 2 mm\n!include more.deck\n");
  dir.write("parts/more.deck", "W = 3 mm\n");
  dir.write("parts/block.deck", "[block]\n  type = box\n[]\n");
  // A file of the same name next to main.deck must not be picked.
  dir.write("more.deck", "WRONG = 1\n");
  Deck deck = parse_deck_file(main);
  EXPECT_EQ(deck.root.keys(), (std::vector<std::string>{"L", "H", "W"}));
  const DeckBlock* block = deck.root.child("Geometry")->child("block");
  ASSERT_NE(block, nullptr);
  EXPECT_EQ(block->path, "Geometry/block");
  EXPECT_EQ(block->find("type")->key_location.str(), (dir.path() / "parts/block.deck").string() + ":2:3");
  EXPECT_EQ(deck.root.find("W")->key_location.str(), (dir.path() / "parts/more.deck").string() + ":1:1");
  EXPECT_EQ(deck.files.size(), 4u);
}

TEST(DeckParser, IncludeFromTextUsesBaseDir) {
  TempDir dir;
  dir.write("inc.deck", "A = 1\n");
  Deck deck = parse_deck_text("!include inc.deck\nB = 2\n", "<memory>", dir.path());
  EXPECT_EQ(deck.root.keys(), (std::vector<std::string>{"A", "B"}));
}

TEST(DeckParser, IncludeCycle) {
  TempDir dir;
  fs::path a = dir.write("a.deck", "A = 1\n!include b.deck\n");
  fs::path b = dir.write("b.deck", "B = 1\n\n  !include a.deck\n");
  Diagnostics d = file_errors(a);
  ASSERT_EQ(d.error_count(), 1) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), b.string() + ":3:3");  // the include line that closes the cycle
  EXPECT_NE(d.all()[0].message.find("include cycle"), std::string::npos);
  EXPECT_NE(d.all()[0].message.find("a.deck' is already being read"), std::string::npos);
  // The notes name the chain of files.
  std::string notes;
  for (const auto& n : d.all()[0].notes) notes += n + "\n";
  EXPECT_NE(notes.find("b.deck"), std::string::npos) << notes;
  EXPECT_NE(notes.find("a.deck"), std::string::npos) << notes;
}

TEST(DeckParser, SelfInclude) {
  TempDir dir;
  fs::path a = dir.write("self.deck", "# me\n!include ./self.deck\n");
  Diagnostics d = file_errors(a);
  expect_single(d, a.string() + ":2:1", "include cycle");
}

TEST(DeckParser, IncludingTheSameFileTwiceIsNotACycle) {
  TempDir dir;
  fs::path main = dir.write("main.deck", "[A]\n!include part.deck\n[]\n[B]\n!include part.deck\n[]\n");
  dir.write("part.deck", "k = 1\n");
  Deck deck = parse_deck_file(main);
  EXPECT_EQ(deck.root.child("A")->find("k")->value, "1");
  EXPECT_EQ(deck.root.child("B")->find("k")->value, "1");
}

TEST(DeckParser, MissingInclude) {
  TempDir dir;
  fs::path main = dir.write("main.deck", "A = 1\n  !include missing.deck\n");
  Diagnostics d = file_errors(main);
  expect_single(d, main.string() + ":2:3", "cannot open deck file '" + (dir.path() / "missing.deck").string() +
                                               "': no such file");
}

TEST(DeckParser, BlocksMustCloseInTheirOwnFile) {
  TempDir dir;
  fs::path main = dir.write("main.deck", "!include open.deck\n[]\n");
  fs::path open = dir.write("open.deck", "x = 1\n[Unclosed]\n");
  Diagnostics d = file_errors(main);
  ASSERT_GE(d.error_count(), 1) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), open.string() + ":2:2");
  EXPECT_NE(d.all()[0].message.find("block [Unclosed] is never closed"), std::string::npos);
}

TEST(DeckParser, ErrorsInIncludedFilesNameThatFile) {
  TempDir dir;
  fs::path main = dir.write("main.deck", "[A]\n!include part.deck\n[]\n");
  fs::path part = dir.write("part.deck", "ok = 1\n  broken\n");
  Diagnostics d = file_errors(main);
  expect_single(d, part.string() + ":2:3", "expected 'key = value'");
}

// ---- overrides ----

Deck override_deck() {
  return parse_deck_text(
      "L = 50 mm\n"
      "[Materials]\n"
      "  [steel]\n"
      "    density = 7700 kg/m^3\n"
      "  []\n"
      "[]\n"
      "[Geometry]\n"
      "  [block]\n"
      "    size = '1 2'\n"
      "  []\n"
      "[]\n",
      "o.deck");
}

TEST(DeckParser, OverridesReplaceAndAdd) {
  Deck deck = override_deck();
  apply_overrides(deck, {"Materials/steel/density=8000 kg/m^3", "Geometry/block/spacing=1mm", "L=60mm",
                         "Geometry/block/size='3 4 5'", "Geometry/block/name = \"a b\""});
  const DeckEntry* rho = deck.root.child("Materials")->child("steel")->find("density");
  EXPECT_EQ(rho->value, "8000 kg/m^3");
  EXPECT_FALSE(rho->quoted);
  EXPECT_EQ(loc(rho->value_location), "<command line, override 1>:1:25+11");
  EXPECT_EQ(loc(rho->key_location), "<command line, override 1>:1:17+7");
  const DeckBlock& block = *deck.root.child("Geometry")->child("block");
  ASSERT_NE(block.find("spacing"), nullptr);  // a new key
  EXPECT_EQ(block.find("spacing")->value, "1mm");
  EXPECT_EQ(deck.root.find("L")->value, "60mm");
  EXPECT_EQ(deck.root.entries.size(), 1u);  // replaced, not duplicated
  EXPECT_EQ(block.find("size")->value, "3 4 5");
  EXPECT_TRUE(block.find("size")->quoted);
  EXPECT_EQ(loc(block.find("size")->value_location), "<command line, override 4>:1:22+5");
  EXPECT_EQ(block.find("name")->value, "a b");
  EXPECT_EQ(block.find("name")->key_location.column, 16);
  // The override's source line is quoted in diagnostics.
  EXPECT_EQ(rho->value_location.file->line(1), "Materials/steel/density=8000 kg/m^3");
}

TEST(DeckParser, OverridesApplyInOrder) {
  Deck deck = override_deck();
  apply_overrides(deck, {"L=1m", "L=2m"});
  EXPECT_EQ(deck.root.find("L")->value, "2m");
}

TEST(DeckParser, OverrideOfMissingBlockSuggests) {
  Deck deck = override_deck();
  Diagnostics d = override_errors(deck, {"Materails/steel/density=1"});
  expect_single(d, "<command line, override 1>:1:1", "the deck has no block [Materails]");
  EXPECT_EQ(d.all()[0].location.length, 9);
  ASSERT_EQ(d.all()[0].notes.size(), 1u);
  EXPECT_NE(d.all()[0].notes[0].find("did you mean 'Materials'?"), std::string::npos) << d.all()[0].notes[0];

  d = override_errors(deck, {"Materials/stel/density=1"});
  expect_single(d, "<command line, override 1>:1:11", "the deck has no block [Materials/stel]");
  EXPECT_NE(d.all()[0].notes[0].find("did you mean 'steel'?"), std::string::npos) << d.all()[0].notes[0];
}

TEST(DeckParser, MalformedOverrides) {
  Deck deck = override_deck();
  expect_single(override_errors(deck, {"Materials/steel/density"}), "<command line, override 1>:1:1",
                "an override is written 'Block/sub/key=value', got 'Materials/steel/density'");
  expect_single(override_errors(deck, {"=5"}), "<command line, override 1>:1:1", "an override is written");
  expect_single(override_errors(deck, {"L="}), "<command line, override 1>:1:2", "override of 'L' has no value");
  expect_single(override_errors(deck, {"L=''"}), "<command line, override 1>:1:2", "has no value");
  expect_single(override_errors(deck, {"Materials/=1"}), "<command line, override 1>:1:11",
                "'' is not a valid parameter name");
  expect_single(override_errors(deck, {"Materials/steel/bad key=1"}), "<command line, override 1>:1:17",
                "'bad key' is not a valid parameter name");
}

TEST(DeckParser, EveryBadOverrideIsReported) {
  Deck deck = override_deck();
  Diagnostics d = override_errors(deck, {"L=70mm", "nothing", "Geometry/blok/size=1", "L=", "Geometry/block/x=1"});
  ASSERT_EQ(d.error_count(), 3) << d.format();
  EXPECT_EQ(d.all()[0].location.str(), "<command line, override 2>:1:1");
  EXPECT_EQ(d.all()[1].location.str(), "<command line, override 3>:1:10");
  EXPECT_EQ(d.all()[2].location.str(), "<command line, override 4>:1:2");
  EXPECT_EQ(d.format().find("5 errors"), std::string::npos);
  EXPECT_NE(d.format().find("3 errors; nothing was run."), std::string::npos);
}

// A misspelt variable used to become a new variable that nothing read: the run went on with the
// deck's value.
TEST(DeckParser, AnOverrideOfAVariableTheDeckDoesNotDefineIsAnError) {
  Deck deck = override_deck();
  Diagnostics d = override_errors(deck, {"LL=70mm"});
  ASSERT_EQ(d.error_count(), 1) << d.format();
  EXPECT_NE(d.format().find("the deck has no variable 'LL' to override"), std::string::npos) << d.format();
  EXPECT_NE(d.format().find("did you mean 'L'"), std::string::npos) << d.format();
}

// A study file's case writes its overrides as deck lines; their errors point there.
TEST(DeckParser, LocatedOverridesReportWhereTheyWereWritten) {
  Deck study = parse_deck_text("[Case]\n  Geometry/blok/spacing = 1 mm\n  L = 60 mm\n[]\n", "s.study");
  const DeckBlock* c = study.root.child("Case");
  ASSERT_NE(c, nullptr);
  std::vector<DeckOverride> overrides;
  for (const DeckEntry& e : c->entries) overrides.push_back({e.key, e.value, e.key_location, e.value_location, e.quoted});
  Deck deck = override_deck();
  try {
    apply_located_overrides(deck, overrides);
    ADD_FAILURE() << "a missing block was accepted";
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().error_count(), 1) << e.diagnostics().format();
    EXPECT_EQ(e.diagnostics().all()[0].location.str(), "s.study:2:12");
  }
  EXPECT_EQ(deck.root.find("L")->value, "60 mm");
}

TEST(DeckParser, AVariableNameCannotHoldASlash) {
  Deck deck = parse_deck_text("a/b = 1\n", "v.deck");
  Diagnostics diag;
  DeckVariables::from_deck(deck.root, diag);
  ASSERT_EQ(diag.error_count(), 1);
  EXPECT_NE(diag.format().find("'/' reads as a division"), std::string::npos) << diag.format();
}

// ---- how the diagnostics read ----

TEST(DeckParser, DiagnosticFormatQuotesTheLineWithACaret) {
  Diagnostics d = parse_errors("[A]\n    spacing =\n[]\n");
  EXPECT_EQ(d.format(),
            "bad.deck:2:5: error: 'spacing' has no value\n"
            "    2 |     spacing =\n"
            "      |     ^~~~~~~\n"
            "1 error; nothing was run.\n");
}

}  // namespace
