#include <adaptsph/values.hpp>

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace adaptsph {

ValueError::~ValueError() = default;

namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && blank(s[a])) ++a;
  while (b > a && blank(s[b - 1])) --b;
  return s.substr(a, b - a);
}

// Deck keys may contain '-', '.' and ':', which muParser refuses in a variable name; binding such a
// name failed and spoiled every later value of the deck. They are bound under an encoded name
// ("mesh-size" -> "__mesh_2dsize"), so ${mesh-size} keeps its dimension in expressions.
std::string expression_name(const std::string& name) {
  bool plain = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
               std::all_of(name.begin(), name.end(),
                           [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (plain) return name;
  std::string out = "__";
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      out += c;
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "_%02x", static_cast<unsigned char>(c));
      out += hex;
    }
  }
  return out;
}

// Splitting a value into number and unit tries every blank, so the work grows with the square of
// the length; a megabyte-long value made `adaptsph check` hang. No real value comes near this.
constexpr std::size_t kMaxValueLength = 10000;

// "${name}" in an expression: a name no unit or function can be, so '${L} ${W}' is two variables
// even though W is also the watt.
std::string reference_name(const std::string& name) { return "__ref_" + expression_name(name); }

// "${name}" -> name (numeric variables become expression variables), or the text of `vars`.
std::string substitute(const std::string& text, const DeckVariables& vars, bool numeric_context) {
  if (text.size() > kMaxValueLength)
    throw ValueError("the value is longer than " + std::to_string(kMaxValueLength) + " characters");
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") == 0) {
      std::size_t close = text.find('}', i + 2);
      if (close == std::string::npos) throw ValueError("'${' without a closing '}'", static_cast<int>(i));
      std::string name = text.substr(i + 2, close - i - 2);
      const auto* v = vars.find(name);
      if (!v)
        throw ValueError("'${" + name + "}' names no deck variable", static_cast<int>(i),
                         {vars.names().empty() ? "the deck defines no variables"
                                               : suggestion_note(name, vars.names(), "variables")});
      out += numeric_context && v->numeric ? reference_name(name) : v->text;
      i = close + 1;
      if (out.size() > kMaxValueLength)  // references may expand a short value
        throw ValueError("the value is longer than " + std::to_string(kMaxValueLength) + " characters once its ${...} are expanded");
    } else {
      out += text[i++];
    }
  }
  return out;
}

// One muParser evaluation set-up: deck variables bound as scaled variables so the result's
// dimension can be inferred by rescaling the base units (dimensional analysis by evaluation).
struct Evaluator {
  mu::Parser parser;
  std::vector<double> values;      // what the parser reads
  std::vector<double> base;        // SI values
  std::vector<Dimension> dims;
  std::vector<std::string> names;

  void bind(const std::string& name, double si, Dimension d) {
    names.push_back(name);
    base.push_back(si);
    dims.push_back(d);
  }

  void setup(const DeckVariables& vars, bool with_coordinates, const std::string& expr) {
    for (const auto& v : vars.all())
      if (v.numeric) {
        bind(expression_name(v.name), v.quantity.value, v.quantity.dimension);
        bind(reference_name(v.name), v.quantity.value, v.quantity.dimension);
      }
    if (with_coordinates) {
      // Probe point for dimension inference; the values are arbitrary but generic.
      bind("x", 0.3117, dim::length);
      bind("y", 0.5281, dim::length);
      bind("z", 0.7349, dim::length);
      bind("t", 0.4127, dim::time);
    }
    values = base;
    parser.DefineConst("pi", std::numbers::pi);
    for (std::size_t i = 0; i < names.size(); ++i) parser.DefineVar(names[i], &values[i]);
    parser.SetExpr(expr);
  }

  double eval() {
    double r = parser.Eval();
    return r;
  }

  Quantity infer() {
    values = base;
    double f0 = eval();
    if (!std::isfinite(f0)) throw ValueError("the value is not a finite number");
    Quantity q{f0, dim::none, true};
    auto used = parser.GetUsedVar();
    bool any_dimensioned = false;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (used.count(names[i]) && !dims[i].dimensionless()) any_dimensioned = true;
    if (!any_dimensioned) return q;
    if (f0 == 0.0) return Quantity{0.0, dim::none, false};
    const double scale[4] = {2.0, 3.0, 5.0, 7.0};
    int exps[4];
    for (int b = 0; b < 4; ++b) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        int e = b == 0 ? dims[i].length : b == 1 ? dims[i].mass : b == 2 ? dims[i].time : dims[i].temperature;
        values[i] = base[i] * std::pow(scale[b], e);
      }
      double f1 = eval();
      double e = std::log(std::fabs(f1 / f0)) / std::log(scale[b]);
      if (!std::isfinite(e) || std::fabs(e - std::round(e)) > 1e-6 || f1 / f0 < 0)
        throw ValueError("the expression adds or compares quantities of different dimensions");
      exps[b] = static_cast<int>(std::round(e));
    }
    values = base;
    q.dimension = Dimension{exps[0], exps[1], exps[2], exps[3]};
    return q;
  }
};

// Shows "${L}" again where the expression says "__ref_L".
std::string readable(const std::string& expr) {
  std::string out;
  for (std::size_t i = 0; i < expr.size();) {
    if (expr.compare(i, 6, "__ref_") == 0) {
      std::size_t j = i + 6;
      while (j < expr.size() && (std::isalnum(static_cast<unsigned char>(expr[j])) || expr[j] == '_')) ++j;
      out += "${" + expr.substr(i + 6, j - i - 6) + "}";
      i = j;
    } else {
      out += expr[i++];
    }
  }
  return out;
}

Quantity evaluate_component(const std::string& text, const DeckVariables& vars);

// Why a deck variable that should be a number is text: its value's own evaluation error.
std::string why_not_numeric(const DeckVariables::Variable& v, const DeckVariables& vars) {
  static thread_local bool explaining = false;  // a text variable may use another one
  if (explaining) return {};
  explaining = true;
  std::string why;
  try {
    evaluate_component(v.text, vars);
  } catch (const ValueError& err) {
    why = err.what();
  }
  explaining = false;
  return why;
}

ValueError from_parser_error(const mu::ParserError& e, const std::vector<std::string>& all_names,
                             const DeckVariables& vars) {
  std::vector<std::string> notes, names;
  for (const auto& n : all_names)
    if (n.rfind("__ref_", 0) != 0) names.push_back(n);
  if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
    std::string tok = e.GetToken();
    const DeckVariables::Variable* text = vars.find(tok);
    if (text && !text->numeric) {
      // A variable whose value does not evaluate is kept as text (a name, a file): say so, and why.
      std::string why = why_not_numeric(*text, vars);
      notes.push_back("the deck variable '" + tok + "' = '" + text->text + "' is not a number" +
                      (why.empty() ? std::string() : ": " + why));
    } else {
      std::string near = nearest(tok, names);
      notes.push_back("'" + tok + "' is not a variable, function or unit" +
                      (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
    }
  }
  std::string msg = e.GetMsg();
  return ValueError("cannot evaluate '" + readable(e.GetExpr()) + "': " + msg, static_cast<int>(e.GetPos()), notes);
}

// Splits "expr unit" into its parts; the unit part may be empty.
struct Split {
  std::string expr;
  std::optional<Unit> unit;
  std::string unit_text;
};

// Length of the number [+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)? at the start of `s`, or 0.
// Scanned by hand: std::regex recursed once per digit and overflowed the stack on long numbers
// (a 25000-digit value crashed `adaptsph check`; found by the deck fuzzer).
std::size_t number_length(const std::string& s) {
  auto digit = [&](std::size_t i) { return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); };
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t int_start = i;
  while (digit(i)) ++i;
  bool int_digits = i > int_start;
  if (i < s.size() && s[i] == '.') {
    std::size_t frac_start = ++i;
    while (digit(i)) ++i;
    if (!int_digits && i == frac_start) return 0;  // "." or "+." alone
  } else if (!int_digits) {
    return 0;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (digit(j)) {
      while (digit(j)) ++j;
      i = j;
    }
  }
  return i;
}

bool looks_numeric(const std::string& s) {
  std::size_t n = number_length(s);
  return n > 0 && n == s.size();
}

Split split_unit(const std::string& text) {
  std::string t = trim(text);
  // "10mm", "1.5e3Pa": a unit glued to a number.
  if (std::size_t n = number_length(t); n > 0 && n < t.size()) {
    unsigned char c = static_cast<unsigned char>(t[n]);
    if (std::isalpha(c) || c == 0xC2 || c == 0xCE || c == 0xB0)
      if (auto u = parse_unit(t.substr(n))) return {t.substr(0, n), u, t.substr(n)};
  }
  // Leftmost whitespace split whose right side is a unit and whose left side is not empty.
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!blank(t[i])) continue;
    std::string left = trim(t.substr(0, i)), right = trim(t.substr(i));
    if (left.empty() || right.empty()) continue;
    char last = left.back();
    if (last == '*' || last == '/' || last == '+' || last == '-' || last == '^' || last == '(' || last == ',') continue;
    if (auto u = parse_unit(right)) return {left, u, right};
  }
  return {t, std::nullopt, {}};
}

Quantity evaluate_component(const std::string& text, const DeckVariables& vars) {
  Split s = split_unit(text);
  if (s.expr.empty()) throw ValueError("a number is missing");
  Evaluator ev;
  Quantity q;
  try {
    ev.setup(vars, false, s.expr);
    q = ev.infer();
  } catch (const mu::ParserError& e) {
    throw from_parser_error(e, ev.names, vars);
  }
  if (s.unit) {
    if (q.dimension_known && !q.dimension.dimensionless())
      throw ValueError("'" + readable(s.expr) + "' is already a " + q.dimension.name() + "; the unit '" + s.unit_text +
                       "' would multiply it");
    q.value = q.value * s.unit->factor + s.unit->offset;
    q.dimension = s.unit->dimension;
    q.dimension_known = true;
  }
  if (!std::isfinite(q.value)) throw ValueError("the value is not a finite number");
  return q;
}

}  // namespace

const DeckVariables::Variable* DeckVariables::find(const std::string& name) const {
  for (const auto& v : vars_)
    if (v.name == name) return &v;
  return nullptr;
}

std::vector<std::string> DeckVariables::names() const {
  std::vector<std::string> out;
  for (const auto& v : vars_) out.push_back(v.name);
  return out;
}

DeckVariables DeckVariables::from_deck(const DeckBlock& root, Diagnostics& diag) {
  DeckVariables vars;
  static const std::vector<std::string> reserved = {"x", "y", "z", "t", "pi"};
  for (const auto& e : root.entries) {
    if (std::find(reserved.begin(), reserved.end(), e.key) != reserved.end()) {
      diag.error(e.key_location, "'" + e.key + "' cannot be a deck variable: expressions use it for " +
                                     (e.key == "t" ? "time" : e.key == "pi" ? "the number pi" : "a coordinate"));
      continue;
    }
    if (e.key.find('/') != std::string::npos) {
      diag.error(e.key_location, "'" + e.key + "' cannot be a deck variable: '/' reads as a division in expressions")
          .notes.push_back("'Block/key = value' sets a block's parameter only among a study file's overrides");
      continue;
    }
    Variable v;
    v.name = e.key;
    try {
      v.text = expand_references(e.value, vars);
    } catch (const ValueError& err) {
      auto& d = diag.error(e.value_location, "[variables] '" + e.key + "': " + err.what());
      d.notes = err.notes;
      // A reference to a variable set further down used to get "the deck defines no variables"
      // or a far-fetched guess; say where it is set instead.
      std::size_t open = err.column >= 0 ? static_cast<std::size_t>(err.column) : std::string::npos;
      std::size_t close = open == std::string::npos ? open : e.value.find('}', open);
      if (close != std::string::npos && e.value.compare(open, 2, "${") == 0) {
        std::string name = e.value.substr(open + 2, close - open - 2);
        for (const auto& later : root.entries)
          if (later.key == name && &later != &e)
            d.notes = {"'" + name + "' is set later, at " + later.key_location.str() +
                       "; a variable can use only the variables above it"};
      }
      continue;
    }
    // A variable is numeric when it evaluates; otherwise it is text (a name, a file).
    try {
      v.quantity = evaluate_scalar(e.value, vars);
      v.numeric = true;
    } catch (const ValueError&) {
      v.numeric = false;
    }
    vars.add(std::move(v));
  }
  return vars;
}

std::string expand_references(const std::string& text, const DeckVariables& vars) {
  return substitute(text, vars, false);
}

Quantity evaluate_scalar(const std::string& text, const DeckVariables& vars) {
  std::string expanded = substitute(text, vars, true);
  if (trim(expanded).empty()) throw ValueError("the value is empty");
  return evaluate_component(expanded, vars);
}

std::vector<std::string> split_components(const std::string& text) {
  std::vector<std::string> out;
  if (text.find(',') != std::string::npos) {
    std::size_t start = 0;
    int depth = 0;
    for (std::size_t i = 0; i <= text.size(); ++i) {
      if (i < text.size() && text[i] == '(') ++depth;
      if (i < text.size() && text[i] == ')') --depth;
      if (i == text.size() || (text[i] == ',' && depth == 0)) {
        out.push_back(trim(text.substr(start, i - start)));
        start = i + 1;
      }
    }
    return out;
  }
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && blank(text[i])) ++i;
    std::size_t start = i;
    while (i < text.size() && !blank(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

std::vector<Quantity> evaluate_vector(const std::string& text, const DeckVariables& vars) {
  std::string expanded = substitute(text, vars, true);
  std::vector<std::string> parts = split_components(expanded);
  std::optional<Unit> shared;
  if (expanded.find(',') == std::string::npos && parts.size() > 1) {
    // Whitespace-separated: a unit token belongs to the number before it ("1 mm 2 mm"); a single
    // unit at the very end applies to every component ("0 0 -9.81 m/s^2").
    std::vector<std::string> merged;
    int unit_tokens = 0;
    bool last_is_unit = false;
    for (const auto& tok : parts) {
      last_is_unit = !merged.empty() && !looks_numeric(tok) && parse_unit(tok).has_value();
      if (last_is_unit) {
        merged.back() += " " + tok;
        ++unit_tokens;
      } else {
        merged.push_back(tok);
      }
    }
    if (unit_tokens == 1 && last_is_unit && merged.size() > 1) {
      std::string& tail = merged.back();
      std::size_t space = tail.rfind(' ');
      shared = parse_unit(tail.substr(space + 1));
      tail = tail.substr(0, space);
    } else if (unit_tokens > 0 && unit_tokens < static_cast<int>(merged.size())) {
      throw ValueError("some components have a unit and others do not; give each its unit, or one unit at the end");
    }
    parts = merged;
  }
  std::vector<Quantity> out;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty()) throw ValueError("component " + std::to_string(k + 1) + " is empty");
    Quantity q;
    try {
      q = evaluate_component(parts[k], vars);
    } catch (const ValueError& e) {
      throw ValueError("component " + std::to_string(k + 1) + ": " + e.what(), -1, e.notes);
    }
    if (shared && (!q.dimension_known || q.dimension.dimensionless())) {
      q.value = q.value * shared->factor + shared->offset;
      q.dimension = shared->dimension;
      q.dimension_known = true;
    }
    out.push_back(q);
  }
  return out;
}

// ---- compiled expressions of x, y, z, t ----

struct Expression::Impl {
  std::string text;      // as written
  std::string expr;      // without the unit suffix
  Unit unit;
  bool has_unit = false;
  DeckVariables vars;
  Evaluator ev;
  std::size_t ix = 0;    // index of x in ev.values; y, z, t follow

  void build() {
    ev = Evaluator{};
    ev.setup(vars, true, expr);
    ix = ev.names.size() - 4;
    ev.parser.Eval();  // parse now, so errors surface when the deck is read
  }
};

Expression::Expression(const std::string& text, const DeckVariables& vars) : impl_(std::make_unique<Impl>()) {
  impl_->text = text;
  impl_->vars = vars;
  Split s = split_unit(substitute(text, vars, true));
  if (s.expr.empty()) throw ValueError("the expression is empty");
  impl_->expr = s.expr;
  if (s.unit) {
    impl_->unit = *s.unit;
    impl_->has_unit = true;
  }
  try {
    impl_->build();
    Quantity q = impl_->ev.infer();
    if (s.unit && q.dimension_known && !q.dimension.dimensionless())
      throw ValueError("'" + readable(s.expr) + "' is already a " + q.dimension.name() + "; the unit '" + s.unit_text +
                       "' would multiply it");
  } catch (const mu::ParserError& e) {
    throw from_parser_error(e, impl_->ev.names, impl_->vars);
  }
}

Expression::Expression(const Expression& o) : impl_(std::make_unique<Impl>()) {
  impl_->text = o.impl_->text;
  impl_->expr = o.impl_->expr;
  impl_->unit = o.impl_->unit;
  impl_->has_unit = o.impl_->has_unit;
  impl_->vars = o.impl_->vars;
  impl_->build();
}
Expression& Expression::operator=(const Expression& o) {
  if (this != &o) *this = Expression(o);
  return *this;
}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double x, double y, double z, double t) const {
  auto& v = impl_->ev.values;
  v[impl_->ix] = x;
  v[impl_->ix + 1] = y;
  v[impl_->ix + 2] = z;
  v[impl_->ix + 3] = t;
  double r = impl_->ev.parser.Eval();
  return impl_->has_unit ? r * impl_->unit.factor + impl_->unit.offset : r;
}

const std::string& Expression::text() const { return impl_->text; }

Quantity Expression::probe() const {
  Quantity q = impl_->ev.infer();
  if (impl_->has_unit) {
    q.value = q.value * impl_->unit.factor + impl_->unit.offset;
    q.dimension = impl_->unit.dimension;
    q.dimension_known = true;
  }
  return q;
}

bool Expression::uses_space() const {
  auto used = impl_->ev.parser.GetUsedVar();
  return used.count("x") || used.count("y") || used.count("z");
}
bool Expression::uses_time() const { return impl_->ev.parser.GetUsedVar().count("t") > 0; }

std::array<double, 3> VectorExpression::operator()(const std::array<double, 3>& x, double t) const {
  std::array<double, 3> out{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < components.size() && i < 3; ++i) out[i] = components[i](x, t);
  return out;
}

bool parse_bool(const std::string& text) {
  std::string t = trim(text);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "yes" || t == "on" || t == "1") return true;
  if (t == "false" || t == "no" || t == "off" || t == "0") return false;
  throw ValueError("'" + text + "' is not a boolean; use true or false");
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text + " ") {
    if (blank(c) || c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

}  // namespace adaptsph
