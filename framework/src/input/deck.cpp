#include <adaptsph/deck.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <utility>

namespace adaptsph {

const DeckEntry* DeckBlock::find(const std::string& key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}
DeckEntry* DeckBlock::find(const std::string& key) {
  return const_cast<DeckEntry*>(std::as_const(*this).find(key));
}
const DeckBlock* DeckBlock::child(const std::string& n) const {
  for (const auto& c : children)
    if (c.name == n) return &c;
  return nullptr;
}
DeckBlock* DeckBlock::child(const std::string& n) {
  return const_cast<DeckBlock*>(std::as_const(*this).child(n));
}
std::vector<std::string> DeckBlock::child_names() const {
  std::vector<std::string> out;
  for (const auto& c : children) out.push_back(c.name);
  return out;
}
std::vector<std::string> DeckBlock::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries) out.push_back(e.key);
  return out;
}

namespace {

namespace fs = std::filesystem;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

class Parser {
 public:
  Parser(Deck& deck, const DeckLimits& limits) : deck_(deck), limits_(limits) {}

  void parse_file(const fs::path& path, const SourceLocation& included_from) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(path, ec);
    if (ec) canonical = path;
    if (std::find(include_stack_.begin(), include_stack_.end(), canonical) != include_stack_.end()) {
      auto& d = diag_.error(included_from, "include cycle: '" + path.string() + "' is already being read");
      for (auto it = include_stack_.rbegin(); it != include_stack_.rend(); ++it)
        d.notes.push_back("included from " + it->string());
      return;
    }
    if (static_cast<int>(include_stack_.size()) >= limits_.max_include_depth) {
      diag_.error(included_from, "includes nested deeper than " + std::to_string(limits_.max_include_depth));
      return;
    }
    if (!fs::is_regular_file(path, ec)) {
      diag_.error(included_from, fs::exists(path, ec) ? "'" + path.string() + "' is not a regular file"
                                                      : "cannot open deck file '" + path.string() + "': no such file");
      return;
    }
    auto too_large = [&] {
      // Limits below 1 MiB printed as "0 MiB"; say bytes unless the limit is whole MiB.
      std::size_t mib = limits_.max_file_size >> 20;
      std::string limit = mib > 0 && (mib << 20) == limits_.max_file_size
                              ? std::to_string(mib) + " MiB"
                              : std::to_string(limits_.max_file_size) + " bytes";
      diag_.error(included_from, "deck file '" + path.string() + "' is larger than " + limit);
    };
    auto size = fs::file_size(path, ec);
    if (ec || size > limits_.max_file_size) return too_large();
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      diag_.error(included_from, "cannot read deck file '" + path.string() + "'");
      return;
    }
    // Read at most one byte past the limit: files such as those in /proc report size 0.
    std::string text(limits_.max_file_size + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (text.size() > limits_.max_file_size) return too_large();
    include_stack_.push_back(canonical);
    deck_.files.push_back(path.string());
    parse_text(std::move(text), path.string(), path.parent_path());
    include_stack_.pop_back();
  }

  void parse_text(std::string text, const std::string& name, const fs::path& dir) {
    auto file = std::make_shared<SourceFile>(SourceFile{name, std::move(text)});
    const std::string& t = file->text;
    std::size_t pos = 0;
    int line_no = 0;
    const std::size_t opened_here = stack_.size();
    while (pos <= t.size() && !stopped_) {
      std::size_t end = t.find('\n', pos);
      if (end == std::string::npos) end = t.size();
      ++line_no;
      pos = parse_line(file, t, pos, end, line_no, dir);
      if (pos >= t.size()) break;
    }
    if (stopped_) return;
    // Blocks opened in this file must close in it, so errors point at the right file.
    while (stack_.size() > opened_here) {
      DeckBlock* b = stack_.back();
      diag_.error(b->location, "block [" + b->name + "] is never closed").notes.push_back("close it with '[]'");
      stack_.pop_back();
    }
  }

  Diagnostics& diagnostics() { return diag_; }
  void start() { stack_ = {&deck_.root}; }

 private:
  SourceLocation at(const std::shared_ptr<SourceFile>& f, int line, std::size_t line_start, std::size_t p,
                    std::size_t len = 1) {
    return SourceLocation{f, line, static_cast<int>(p - line_start) + 1, static_cast<int>(std::max<std::size_t>(len, 1))};
  }

  bool too_many() {
    if (diag_.error_count() >= limits_.max_errors) {
      stopped_ = true;
      return true;
    }
    return false;
  }

  // Parses one line [start, end); returns where the next line starts (quoted values may span lines).
  std::size_t parse_line(const std::shared_ptr<SourceFile>& f, const std::string& t, std::size_t start,
                         std::size_t end, int& line_no, const fs::path& dir) {
    if (too_many()) return t.size();
    std::size_t p = start;
    // Control bytes other than tab/CR mean this is not a text deck line.
    for (std::size_t i = start; i < end; ++i) {
      unsigned char c = static_cast<unsigned char>(t[i]);
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", c);
        diag_.error(at(f, line_no, start, i), std::string("unexpected control character (byte ") + hex +
                                                  "); is this a text deck file?");
        return end + 1;
      }
    }
    while (p < end && is_space(t[p])) ++p;
    if (p == end || t[p] == '#') return end + 1;

    if (t[p] == '[') return parse_block_header(f, t, start, p, end, line_no), end + 1;
    // "!include" must end there: "!included x" is an unknown directive, not an include of "d x".
    if (t.compare(p, 8, "!include") == 0 && (p + 8 == end || is_space(t[p + 8]) || t[p + 8] == '#'))
      return parse_include(f, t, start, p, end, line_no, dir), end + 1;
    if (t[p] == '!') {
      std::size_t q = p + 1;
      while (q < end && !is_space(t[q])) ++q;
      diag_.error(at(f, line_no, start, p, q - p),
                  "unknown directive '" + t.substr(p, q - p) + "'").notes.push_back("the only directive is '!include FILE'");
      return end + 1;
    }
    return parse_entry(f, t, start, p, end, line_no);
  }

  // Only whitespace or a comment may follow on the line.
  bool rest_is_blank(const std::shared_ptr<SourceFile>& f, const std::string& t, std::size_t line_start,
                     std::size_t p, std::size_t end, int line_no) {
    while (p < end && is_space(t[p])) ++p;
    if (p < end && t[p] != '#') {
      diag_.error(at(f, line_no, line_start, p, end - p), "unexpected text '" + trim(t.substr(p, end - p)) + "'");
      return false;
    }
    return true;
  }

  static std::string trim(const std::string& s) {
    std::size_t a = 0, b = s.size();
    while (a < b && is_space(s[a])) ++a;
    while (b > a && is_space(s[b - 1])) --b;
    return s.substr(a, b - a);
  }

  void parse_block_header(const std::shared_ptr<SourceFile>& f, const std::string& t, std::size_t ls,
                          std::size_t p, std::size_t end, int line_no) {
    std::size_t close = t.find(']', p);
    if (close == std::string::npos || close >= end) {
      diag_.error(at(f, line_no, ls, p, end - p), "block header is missing its closing ']'");
      // "[Name" still opens the block when the rest is a plain name, so its '[]' does not
      // cascade into "'[]' closes no block" or a wrong block being closed.
      std::size_t stop = t.find('#', p);
      std::string inner = trim(t.substr(p + 1, std::min(stop, end) - p - 1));
      if (inner.rfind("./", 0) == 0) inner = inner.substr(2);
      if (!inner.empty() && is_name_start(inner[0]) && std::all_of(inner.begin(), inner.end(), is_name_char))
        open_block(f, line_no, ls, t.find(inner, p), inner);
      return;
    }
    std::string inner = trim(t.substr(p + 1, close - p - 1));
    // Text after the header is reported, but the header still takes effect (no cascade).
    rest_is_blank(f, t, ls, close + 1, end, line_no);
    if (inner.empty() || inner == "../") {
      if (stack_.size() <= 1) {
        diag_.error(at(f, line_no, ls, p, close - p + 1), "'[]' closes no block");
        return;
      }
      stack_.pop_back();
      return;
    }
    std::size_t name_col = t.find_first_not_of(" \t", p + 1);
    // Legacy "[./name]": point at the name, not at the "./".
    if (inner.rfind("./", 0) == 0) {
      inner = inner.substr(2);
      name_col += 2;
    }
    if (!is_name_start(inner[0]) || !std::all_of(inner.begin(), inner.end(), is_name_char)) {
      SourceLocation loc = at(f, line_no, ls, name_col, inner.size());
      diag_.error(loc, "'" + inner + "' is not a valid block name")
          .notes.push_back("block names start with a letter or '_' and contain letters, digits, '_', '-', '.'");
      // Still open it, so the matching '[]' does not cascade into more errors.
    }
    open_block(f, line_no, ls, name_col, inner);
  }

  void open_block(const std::shared_ptr<SourceFile>& f, int line_no, std::size_t ls, std::size_t name_col,
                  const std::string& inner) {
    SourceLocation loc = at(f, line_no, ls, name_col, inner.size());
    if (static_cast<int>(stack_.size()) > limits_.max_depth) {
      diag_.error(loc, "blocks nested deeper than " + std::to_string(limits_.max_depth));
      stopped_ = true;
      return;
    }
    DeckBlock* parent = stack_.back();
    if (const DeckBlock* twin = parent->child(inner)) {
      diag_.error(loc, "block [" + inner + "] appears twice in " + (parent->path.empty() ? "the deck" : "[" + parent->path + "]"))
          .notes.push_back("first defined at " + twin->location.str());
    }
    DeckBlock b;
    b.name = inner;
    b.path = parent->path.empty() ? inner : parent->path + "/" + inner;
    b.location = loc;
    parent->children.push_back(std::move(b));
    stack_.push_back(&parent->children.back());
  }

  void parse_include(const std::shared_ptr<SourceFile>& f, const std::string& t, std::size_t ls,
                     std::size_t p, std::size_t end, int line_no, const fs::path& dir) {
    std::size_t q = p + 8;
    std::string arg = trim(t.substr(q, end - q));
    if (auto hash = arg.find(" #"); hash != std::string::npos) arg = trim(arg.substr(0, hash));
    if (arg.size() >= 2 && (arg.front() == '\'' || arg.front() == '"') && arg.back() == arg.front())
      arg = arg.substr(1, arg.size() - 2);
    SourceLocation loc = at(f, line_no, ls, p, end - p);
    if (arg.empty()) {
      diag_.error(loc, "'!include' needs a file name");
      return;
    }
    fs::path target = fs::path(arg).is_absolute() ? fs::path(arg) : dir / arg;
    parse_file(target, loc);
  }

  std::size_t parse_entry(const std::shared_ptr<SourceFile>& f, const std::string& t, std::size_t ls,
                          std::size_t p, std::size_t end, int& line_no) {
    std::size_t k = p;
    // '/' for the "Block/key = value" overrides of a study file's cases; a deck's variables and
    // blocks refuse such keys (DeckVariables::from_deck, the schemas).
    while (k < end && (is_name_char(t[k]) || t[k] == ':' || t[k] == '/')) ++k;
    std::size_t eq = k;
    while (eq < end && is_space(t[eq])) ++eq;
    if (k == p || !is_name_start(t[p]) || eq >= end || t[eq] != '=') {
      std::size_t word_end = p;
      while (word_end < end && !is_space(t[word_end])) ++word_end;
      auto& d = diag_.error(at(f, line_no, ls, p, word_end - p),
                            "expected 'key = value', '[Block]' or '[]', got '" + trim(t.substr(p, std::min<std::size_t>(end - p, 60))) + "'");
      if (k > p && is_name_start(t[p]) && (eq >= end || t[eq] != '='))
        d.notes.push_back("a parameter is written 'key = value'");
      return end + 1;
    }
    DeckEntry e;
    e.key = t.substr(p, k - p);
    e.key_location = at(f, line_no, ls, p, k - p);
    std::size_t v = eq + 1;
    while (v < end && is_space(t[v])) ++v;
    std::size_t next = end + 1;
    if (v < end && (t[v] == '\'' || t[v] == '"')) {
      // Quoted values may span lines; their newlines become spaces.
      char quote = t[v];
      std::size_t close = t.find(quote, v + 1);
      if (close == std::string::npos) {
        diag_.error(at(f, line_no, ls, v, end - v), "unterminated string: missing closing " + std::string(1, quote));
        stopped_ = true;  // everything after would be swallowed by the string
        return t.size();
      }
      std::string raw = t.substr(v + 1, close - v - 1);
      int extra_lines = static_cast<int>(std::count(raw.begin(), raw.end(), '\n'));
      std::replace(raw.begin(), raw.end(), '\n', ' ');
      std::replace(raw.begin(), raw.end(), '\r', ' ');
      e.value = trim(raw);
      e.quoted = true;
      e.value_location = at(f, line_no, ls, v + 1, close - v - 1);
      if (extra_lines > 0) e.value_location.length = static_cast<int>(end - v);
      std::size_t close_line_end = t.find('\n', close);
      if (close_line_end == std::string::npos) close_line_end = t.size();
      std::size_t close_line_start = t.rfind('\n', close);
      close_line_start = close_line_start == std::string::npos ? 0 : close_line_start + 1;
      line_no += extra_lines;
      rest_is_blank(f, t, close_line_start, close + 1, close_line_end, line_no);
      next = close_line_end + 1;
    } else {
      std::size_t stop = v;
      while (stop < end && t[stop] != '#') ++stop;
      std::string raw = trim(t.substr(v, stop - v));
      e.value = raw;
      e.value_location = at(f, line_no, ls, v, raw.size());
      if (raw.empty()) {
        diag_.error(at(f, line_no, ls, p, k - p), "'" + e.key + "' has no value");
        return next;
      }
    }
    DeckBlock* b = stack_.back();
    if (const DeckEntry* twin = b->find(e.key)) {
      diag_.error(e.key_location, "'" + e.key + "' is set twice in " + (b->path.empty() ? "the deck's variables" : "[" + b->path + "]"))
          .notes.push_back("first set at " + twin->key_location.str());
      return next;
    }
    b->entries.push_back(std::move(e));
    return next;
  }

  Deck& deck_;
  DeckLimits limits_;
  Diagnostics diag_;
  std::vector<DeckBlock*> stack_;
  std::vector<fs::path> include_stack_;
  bool stopped_ = false;
};

// Uses the caller's limits: with DeckLimits{} here a custom max_errors never got its closing line.
void finish(Parser& p, const DeckLimits& limits) {
  if (p.diagnostics().error_count() >= limits.max_errors)
    p.diagnostics().error({}, "too many errors; stopped reading the deck");
  if (p.diagnostics().has_errors()) throw InputError(p.diagnostics());
}

}  // namespace

Deck parse_deck_file(const std::filesystem::path& path, const DeckLimits& limits) {
  Deck deck;
  deck.main_file = path;
  Parser p(deck, limits);
  p.start();
  auto cmdline = std::make_shared<SourceFile>(SourceFile{"adaptsph", ""});
  p.parse_file(path, SourceLocation{cmdline, 0, 0});
  finish(p, limits);
  return deck;
}

Deck parse_deck_text(const std::string& text, const std::string& name, const std::filesystem::path& base_dir,
                     const DeckLimits& limits) {
  Deck deck;
  deck.main_file = name;
  deck.files.push_back(name);
  Parser p(deck, limits);
  p.start();
  p.parse_text(text, name, base_dir);
  finish(p, limits);
  return deck;
}

void apply_overrides(Deck& deck, const std::vector<std::string>& overrides) {
  Diagnostics diag;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string& o = overrides[i];
    auto file = std::make_shared<SourceFile>(SourceFile{"<command line, override " + std::to_string(i + 1) + ">", o});
    auto loc = [&](std::size_t col, std::size_t len) {
      return SourceLocation{file, 1, static_cast<int>(col) + 1, static_cast<int>(std::max<std::size_t>(len, 1))};
    };
    std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      diag.error(loc(0, o.size()), "an override is written 'Block/sub/key=value', got '" + o + "'");
      continue;
    }
    std::string lhs = o.substr(0, eq);
    while (!lhs.empty() && lhs.back() == ' ') lhs.pop_back();
    std::size_t vstart = eq + 1;
    while (vstart < o.size() && o[vstart] == ' ') ++vstart;
    std::string value = o.substr(vstart);
    bool quoted = false;
    if (value.size() >= 2 && (value.front() == '\'' || value.front() == '"') && value.back() == value.front()) {
      value = value.substr(1, value.size() - 2);
      ++vstart;
      quoted = true;
    }
    if (value.empty()) {
      diag.error(loc(eq, 1), "override of '" + lhs + "' has no value");
      continue;
    }
    try {  // one at a time, so the errors come in the order of the overrides
      apply_located_overrides(deck, {{lhs, value, loc(0, lhs.size()), loc(vstart, value.size()), quoted}});
    } catch (const InputError& e) {
      diag.append(e.diagnostics());
    }
  }
  if (diag.has_errors()) throw InputError(diag);
}

void apply_located_overrides(Deck& deck, const std::vector<DeckOverride>& overrides) {
  Diagnostics diag;
  for (const DeckOverride& o : overrides) {
    // A part of the path, located within the path as written.
    auto part = [&](std::size_t col, std::size_t len) {
      SourceLocation l = o.key_location;
      l.column += static_cast<int>(col);
      l.length = static_cast<int>(std::max<std::size_t>(len, 1));
      return l;
    };
    DeckBlock* block = &deck.root;
    std::size_t seg_start = 0;
    bool ok = true;
    for (;;) {
      std::size_t slash = o.path.find('/', seg_start);
      if (slash == std::string::npos) break;
      std::string seg = o.path.substr(seg_start, slash - seg_start);
      DeckBlock* next = block->child(seg);
      // 'Outputs/checkpoint/type=hdf5_checkpoint' adds a module block (and [Outputs] when the deck
      // has none): its type names what it is, the deck's layout and the module's schema check the
      // rest (further overrides set its other keys).
      const std::size_t last_slash = o.path.rfind('/');
      const bool adds_module_block = !next && o.path.substr(last_slash + 1) == "type";
      if (adds_module_block) {
        DeckBlock added;
        added.name = seg;
        added.path = block->path.empty() ? seg : block->path + "/" + seg;
        added.location = part(seg_start, seg.size());
        block->children.push_back(std::move(added));
        next = &block->children.back();
      }
      if (!next) {
        diag.error(part(seg_start, seg.size()),
                   "the deck has no block [" + (block->path.empty() ? seg : block->path + "/" + seg) + "]")
            .notes.push_back(suggestion_note(seg, block->child_names(), "blocks here"));
        ok = false;
        break;
      }
      block = next;
      seg_start = slash + 1;
    }
    if (!ok) continue;
    std::string key = o.path.substr(seg_start);
    if (key.empty() || !is_name_start(key[0]) ||
        !std::all_of(key.begin(), key.end(), [](char c) { return is_name_char(c) || c == ':'; })) {
      diag.error(part(seg_start, key.size()), "'" + key + "' is not a valid parameter name");
      continue;
    }
    if (o.value.empty()) {
      diag.error(o.key_location, "override of '" + o.path + "' has no value");
      continue;
    }
    DeckEntry* e = block->find(key);
    if (!e && block == &deck.root) {
      // A block's schema refuses an unknown key later; a new variable would be used by nothing.
      std::vector<std::string> names = deck.root.keys();
      auto& d = diag.error(o.key_location, "the deck has no variable '" + key + "' to override");
      d.notes.push_back(names.empty() ? "the deck defines no variables" : suggestion_note(key, names, "variables"));
      continue;
    }
    if (!e) {
      block->entries.push_back({});
      e = &block->entries.back();
      e->key = key;
    }
    e->key_location = part(seg_start, key.size());
    e->value = o.value;
    e->value_location = o.value_location;
    e->quoted = o.quoted;
  }
  if (diag.has_errors()) throw InputError(diag);
}

}  // namespace adaptsph
