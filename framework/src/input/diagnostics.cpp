#include <adaptsph/diagnostics.hpp>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace adaptsph {

std::string SourceFile::line(int line_number) const {
  if (line_number < 1) return {};
  std::size_t start = 0;
  for (int i = 1; i < line_number; ++i) {
    start = text.find('\n', start);
    if (start == std::string::npos) return {};
    ++start;
  }
  std::size_t end = text.find('\n', start);
  std::string l = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
  if (!l.empty() && l.back() == '\r') l.pop_back();
  return l;
}

std::string SourceLocation::str() const {
  if (!file) return "<unknown>";
  if (line <= 0) return file->name;
  return file->name + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {

// Control bytes and overlong lines are shown tamed, so garbage input cannot wreck the terminal.
std::string printable(const std::string& s, std::size_t max_len = 200) {
  std::string out;
  for (char c : s) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    unsigned char u = static_cast<unsigned char>(c);
    out += (u < 0x20 && c != '\t') || u == 0x7f ? '?' : c;
  }
  return out;
}

}  // namespace

std::string Diagnostic::format() const {
  std::ostringstream os;
  const char* sev = severity == Severity::error ? "error" : severity == Severity::warning ? "warning" : "note";
  if (location.file) os << location.str() << ": ";
  os << sev << ": " << message << '\n';
  if (location.known()) {
    std::string text = location.file->line(location.line);
    if (!text.empty() && text.size() < 10000) {
      std::string num = std::to_string(location.line);
      std::string shown = printable(text);
      os << ' ' << std::string(std::max<std::size_t>(4, num.size()) - num.size(), ' ') << num << " | "
         << shown << '\n';
      os << ' ' << std::string(std::max<std::size_t>(4, num.size()), ' ') << " | ";
      int col = std::clamp(location.column, 1, static_cast<int>(shown.size()) + 1);
      for (int i = 1; i < col; ++i) os << (shown[i - 1] == '\t' ? '\t' : ' ');
      int len = std::clamp(location.length, 1, std::max(1, static_cast<int>(shown.size()) - col + 1));
      os << '^' << std::string(len - 1, '~') << '\n';
    }
  }
  for (const auto& n : notes) os << "note: " << n << '\n';
  return os.str();
}

Diagnostic& Diagnostics::error(SourceLocation where, std::string message) {
  ++error_count_;
  list_.push_back({Diagnostic::Severity::error, std::move(where), std::move(message), {}});
  return list_.back();
}

Diagnostic& Diagnostics::warning(SourceLocation where, std::string message) {
  list_.push_back({Diagnostic::Severity::warning, std::move(where), std::move(message), {}});
  return list_.back();
}

std::string Diagnostics::format(const std::string& closing) const {
  std::string out;
  for (const auto& d : list_) out += d.format();
  if (error_count_ > 0)
    out += std::to_string(error_count_) + (error_count_ == 1 ? " error" : " errors") + "; " + closing + ".\n";
  return out;
}

void Diagnostics::append(const Diagnostics& other) {
  for (const auto& d : other.list_) list_.push_back(d);
  error_count_ += other.error_count_;
}

InputError::InputError(Diagnostics d) : std::runtime_error(d.format()), diagnostics_(std::move(d)) {}
InputError::~InputError() = default;

namespace {
Diagnostics single(SourceLocation where, std::string message, std::vector<std::string> notes) {
  Diagnostics d;
  d.error(std::move(where), std::move(message)).notes = std::move(notes);
  return d;
}
}  // namespace

InputError::InputError(SourceLocation where, std::string message, std::vector<std::string> notes)
    : InputError(single(std::move(where), std::move(message), std::move(notes))) {}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t subst = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
      // adjacent transposition counts as one edit ("yeild" -> "yield")
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        cur[j] = std::min(cur[j], prev[j - 1]);  // approximation of Damerau distance
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return {};
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept up to a third of the word's length in edits (at least 1, at most 3).
  std::size_t limit = std::clamp<std::size_t>(std::max(word.size(), best.size()) / 3, 1, 3);
  return best_d <= limit ? best : std::string{};
}

std::string with_article(const std::string& noun) {
  if (noun.empty()) return noun;
  return (std::string("aeiou").find(noun[0]) != std::string::npos ? "an " : "a ") + noun;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string suggestion_note(const std::string& word, const std::vector<std::string>& candidates,
                            const std::string& valid_label) {
  std::string n = nearest(word, candidates);
  std::string out = n.empty() ? "" : "did you mean '" + n + "'? ";
  if (candidates.empty()) return out + "there is nothing " + valid_label + " here";
  return out + valid_label + ": " + join(candidates);
}

}  // namespace adaptsph
