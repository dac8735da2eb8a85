#include <adaptsph/units.hpp>

#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

namespace adaptsph {

namespace {

struct Symbol {
  std::string_view name;
  double factor;
  Dimension dimension;
};

constexpr Symbol kSymbols[] = {
    {"m", 1.0, dim::length},         {"g", 1e-3, dim::mass},
    {"s", 1.0, dim::time},           {"min", 60.0, dim::time},
    {"K", 1.0, dim::temperature},    {"N", 1.0, dim::force},
    {"Pa", 1.0, dim::pressure},      {"bar", 1e5, dim::pressure},
    {"J", 1.0, dim::energy},         {"W", 1.0, dim::power},
    {"Hz", 1.0, dim::frequency},     {"rad", 1.0, dim::none},
    {"deg", std::numbers::pi / 180.0, dim::none},
};

struct Prefix {
  std::string_view name;
  double factor;
};

constexpr Prefix kPrefixes[] = {{"G", 1e9},  {"M", 1e6},        {"k", 1e3},
                                {"c", 1e-2}, {"m", 1e-3},       {"u", 1e-6},
                                {"\xC2\xB5", 1e-6} /* µ micro sign */,
                                {"\xCE\xBC", 1e-6} /* μ Greek mu */, {"n", 1e-9}};

const Symbol* find_symbol(std::string_view name) {
  for (const auto& s : kSymbols)
    if (s.name == name) return &s;
  return nullptr;
}

bool symbol_char(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || (static_cast<unsigned char>(c) >= 0x80);
}

class UnitParser {
 public:
  explicit UnitParser(std::string_view text) : text_(text) {}

  std::optional<Unit> parse(std::string* error) {
    skip_space();
    Unit u;
    if (!product(u)) return fail(error);
    skip_space();
    if (pos_ != text_.size()) {
      error_ = "unexpected '" + std::string(text_.substr(pos_, 1)) + "'";
      return fail(error);
    }
    return u;
  }

 private:
  std::optional<Unit> fail(std::string* error) {
    if (error) *error = error_.empty() ? "not a unit" : error_;
    return std::nullopt;
  }

  void skip_space() {
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
  }

  // product := power (('*' | '/' | ' ') power)*
  bool product(Unit& u) {
    if (!power(u)) return false;
    for (;;) {
      std::size_t save = pos_;
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] == ')') {
        pos_ = save;
        return true;
      }
      bool divide = false;
      if (text_[pos_] == '*' || text_[pos_] == '/') {
        divide = text_[pos_] == '/';
        ++pos_;
        skip_space();
      } else if (pos_ == save) {
        return true;  // no separator: let the caller report the leftover
      }
      Unit rhs;
      if (!power(rhs)) return false;
      if (!exponents_fit(u.dimension, 1, divide ? rhs.dimension.pow(-1) : rhs.dimension)) return false;
      if (divide) {
        u.factor /= rhs.factor;
        u.dimension = u.dimension / rhs.dimension;
      } else {
        u.factor *= rhs.factor;
        u.dimension = u.dimension * rhs.dimension;
      }
    }
  }

  // "((m^999)^999)^999" overflowed int (undefined behaviour, found by the deck fuzzer): every
  // exponent of the result, d * p + e, must stay within +-kMaxExponent.
  static constexpr long long kMaxExponent = 1000;
  bool exponents_fit(const Dimension& d, int p, const Dimension& e) {
    const int dd[] = {d.length, d.mass, d.time, d.temperature};
    const int ee[] = {e.length, e.mass, e.time, e.temperature};
    for (int i = 0; i < 4; ++i) {
      long long r = static_cast<long long>(dd[i]) * p + ee[i];
      if (r > kMaxExponent || r < -kMaxExponent) {
        error_ = "unit exponent beyond " + std::to_string(kMaxExponent);
        return false;
      }
    }
    return true;
  }

  // power := factor ('^' integer)?
  bool power(Unit& u) {
    if (!factor(u)) return false;
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      std::size_t start = pos_;
      if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+')) ++pos_;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      std::string digits(text_.substr(start, pos_ - start));
      if (digits.empty() || digits == "-" || digits == "+" || digits.size() > 3) {
        error_ = "expected a small integer exponent after '^'";
        return false;
      }
      int p = std::stoi(digits);
      if (!exponents_fit(u.dimension, p, Dimension{})) return false;
      u.factor = std::pow(u.factor, p);
      u.dimension = u.dimension.pow(p);
    }
    return true;
  }

  // factor := '1' | '(' product ')' | [prefix] symbol
  bool factor(Unit& u) {
    if (pos_ >= text_.size()) {
      error_ = "a unit is missing";
      return false;
    }
    if (text_[pos_] == '1') {
      ++pos_;
      u = Unit{};
      return true;
    }
    if (text_[pos_] == '(') {
      // Each '(' recursed, so a long run of them could overflow the stack.
      if (++depth_ > 32) {
        error_ = "parentheses nested too deeply";
        return false;
      }
      ++pos_;
      skip_space();
      if (!product(u)) return false;
      --depth_;
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ')') {
        error_ = "missing ')'";
        return false;
      }
      ++pos_;
      return true;
    }
    std::size_t start = pos_;
    while (pos_ < text_.size() && symbol_char(text_[pos_])) ++pos_;
    std::string_view word = text_.substr(start, pos_ - start);
    if (word.empty()) {
      error_ = "unexpected '" + std::string(text_.substr(start, 1)) + "'";
      return false;
    }
    if (const Symbol* s = find_symbol(word)) {
      u = Unit{s->factor, 0.0, s->dimension};
      return true;
    }
    for (const auto& p : kPrefixes) {
      if (word.size() > p.name.size() && word.substr(0, p.name.size()) == p.name) {
        if (const Symbol* s = find_symbol(word.substr(p.name.size()))) {
          u = Unit{p.factor * s->factor, 0.0, s->dimension};
          return true;
        }
      }
    }
    error_ = "unknown unit '" + std::string(word) + "'";
    return false;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::string error_;
};

}  // namespace

std::optional<Unit> parse_unit(std::string_view text, std::string* error) {
  // Celsius is affine, so it is only a unit on its own.
  if (text == "degC" || text == "\xC2\xB0" "C") return Unit{1.0, 273.15, dim::temperature};
  return UnitParser(text).parse(error);
}

std::string Dimension::name() const {
  static const std::pair<Dimension, const char*> names[] = {
      {dim::none, "dimensionless"},      {dim::length, "length"},
      {dim::mass, "mass"},               {dim::time, "time"},
      {dim::temperature, "temperature"}, {dim::area, "area"},
      {dim::volume, "volume"},           {dim::velocity, "velocity"},
      {dim::acceleration, "acceleration"}, {dim::frequency, "rate"},
      {dim::density, "density"},         {dim::force, "force"},
      {dim::pressure, "pressure"},       {dim::energy, "energy"},
      {dim::power, "power"},             {dim::specific_heat, "specific heat"},
      {dim::force_per_length, "force per length"},
  };
  for (const auto& [d, n] : names)
    if (d == *this) return n;
  return "quantity in " + si_unit();
}

std::string Dimension::si_unit() const {
  static const std::pair<Dimension, const char*> named[] = {
      {dim::pressure, "Pa"}, {dim::force, "N"}, {dim::energy, "J"}, {dim::power, "W"},
      {dim::specific_heat, "J/(kg K)"}, {dim::frequency, "1/s"}};
  for (const auto& [d, n] : named)
    if (d == *this) return n;
  if (dimensionless()) return "1";
  std::ostringstream num, den;
  auto put = [](std::ostringstream& os, const char* sym, int e) {
    if (e == 0) return;
    if (os.tellp() > 0) os << ' ';
    os << sym;
    if (e != 1) os << '^' << e;
  };
  const std::pair<const char*, int> parts[] = {
      {"kg", mass}, {"m", length}, {"s", time}, {"K", temperature}};
  for (const auto& [sym, e] : parts) put(e > 0 ? num : den, sym, e > 0 ? e : -e);
  std::string n = num.str(), d = den.str();
  if (n.empty()) n = "1";
  if (d.empty()) return n;
  return n + "/" + (d.find(' ') != std::string::npos ? "(" + d + ")" : d);
}

}  // namespace adaptsph
