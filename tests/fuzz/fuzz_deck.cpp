// libFuzzer target for the deck language: parser, overrides, variables and value evaluation.
//
// The input bytes are deck text. Every stage that rejects input must do so with InputError
// (syntax, overrides) or ValueError (values); those are the clean outcomes and are swallowed
// here. Anything else - another exception type, a crash, a hang, a leak, undefined behaviour -
// escapes to libFuzzer, which reports it as a bug.
//
// Built with clang++ -fsanitize=fuzzer,address,undefined by tests/fuzz/CMakeLists.txt.
// Replay one input:  fuzz_deck path/to/input
#include <adaptsph/deck.hpp>
#include <adaptsph/diagnostics.hpp>
#include <adaptsph/values.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace adaptsph;

// "!include" resolves relative names against a directory that does not exist, so every
// relative include (even "../x") finds nothing; the fuzzer creates and leaves behind no files.
std::filesystem::path g_base_dir;

// Keeps the optimiser from discarding results, without printing anything.
volatile std::size_t g_sink = 0;
void consume(double v) { g_sink = g_sink + (std::isfinite(v) ? 1 : 2); }
void consume(const std::string& s) { g_sink = g_sink + s.size(); }

// Formats every diagnostic, as the command line would before exiting.
void consume(const InputError& e) {
  consume(std::string(e.what()));
  for (const auto& d : e.diagnostics().all()) {
    consume(d.format());
    consume(d.location.str());
  }
}

// Evaluates one value every way a schema may read it.
void evaluate_value(const std::string& value, const DeckVariables& vars) {
  try {
    consume(expand_references(value, vars));
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  try {
    Quantity q = evaluate_scalar(value, vars);
    consume(q.value);
    consume(q.dimension.name());
    consume(q.dimension.si_unit());
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  try {
    for (const Quantity& q : evaluate_vector(value, vars)) {
      consume(q.value);
      consume(q.dimension.name());
    }
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  try {
    Expression ex(value, vars);
    consume(ex(0.1, -0.2, 0.3, 0.5));
    consume(ex({1.0, 2.0, 3.0}, 0.0));
    g_sink = g_sink + ex.uses_space() + ex.uses_time();
    Expression copy = ex;  // copies recompile the expression
    consume(copy(0.0, 0.0, 0.0, 0.0));
    Expression moved = std::move(copy);
    consume(moved.text());
    Quantity q = ex.probe();
    consume(q.value);
    consume(q.dimension.si_unit());
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  try {
    VectorExpression vex;
    for (const std::string& c : split_components(expand_references(value, vars)))
      if (!c.empty()) vex.components.emplace_back(c, vars);
    auto r = vex({0.25, 0.5, 0.75}, 1.0);
    consume(r[0] + r[1] + r[2]);
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  try {
    g_sink = g_sink + parse_bool(value);
  } catch (const ValueError& e) {
    consume(std::string(e.what()));
  }
  for (const auto& n : split_names(value)) consume(n);
}

void evaluate_block(const DeckBlock& block, const DeckVariables& vars) {
  for (const auto& e : block.entries) {
    consume(e.key_location.str());
    consume(e.value_location.str());
    evaluate_value(e.value, vars);
  }
  for (const auto& c : block.children) evaluate_block(c, vars);
  for (const auto& n : block.child_names()) g_sink = g_sink + (block.child(n) != nullptr);
  for (const auto& k : block.keys()) g_sink = g_sink + (block.find(k) != nullptr);
}

void evaluate_deck(const Deck& deck) {
  Diagnostics diag;
  DeckVariables vars = DeckVariables::from_deck(deck.root, diag);
  for (const auto& d : diag.all()) consume(d.format());
  consume(diag.format());
  for (const auto& v : vars.all()) {
    consume(v.text);
    if (v.numeric) consume(v.quantity.dimension.name());
  }
  evaluate_block(deck.root, vars);
}

// The override: the last non-empty line of the input (the first line if the input is one line).
std::string override_line(const std::string& text) {
  std::size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  std::size_t start = text.rfind('\n', end == 0 ? 0 : end - 1);
  start = start == std::string::npos ? 0 : start + 1;
  if (start > end) start = end;
  return text.substr(start, end - start);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_base_dir = std::filesystem::temp_directory_path() /
               ("adaptsph-fuzz-absent-" + std::to_string(getpid())) / "includes";
  std::error_code ec;
  if (std::filesystem::exists(g_base_dir.parent_path(), ec)) {
    std::fprintf(stderr, "fuzz_deck: %s exists; remove it\n", g_base_dir.parent_path().c_str());
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  Deck deck;
  bool parsed = false;
  try {
    deck = parse_deck_text(text, "fuzz.deck", g_base_dir);
    parsed = true;
  } catch (const InputError& e) {
    consume(e);
  }
  if (parsed) evaluate_deck(deck);

  // Overrides apply to the parsed deck, or to an empty one when the text did not parse.
  const std::string line = override_line(text);
  std::vector<std::string> overrides = {line};
  if (auto nl = text.find('\n'); nl != std::string::npos && nl > 0) overrides.push_back(text.substr(0, nl));
  bool overridden = false;
  for (const auto& o : overrides) {
    try {
      apply_overrides(deck, {o});
      overridden = true;
    } catch (const InputError& e) {
      consume(e);
    }
  }
  if (overridden) evaluate_deck(deck);  // an override may have changed a variable or a value
  return 0;
}
