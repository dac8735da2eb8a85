#include <adaptsph/schema.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace adaptsph {

std::string to_string(ParamType t) {
  switch (t) {
    case ParamType::real: return "real";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::string: return "string";
    case ParamType::choice: return "choice";
    case ParamType::vector: return "vector";
    case ParamType::name_list: return "name list";
    case ParamType::function: return "function of x,y,z,t";
    case ParamType::vector_function: return "vector function of x,y,z,t";
  }
  return "?";
}

namespace {
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
bool has_unit(ParamType t) {
  return t == ParamType::real || t == ParamType::vector || t == ParamType::function ||
         t == ParamType::vector_function;
}
}  // namespace

std::string ParamSpec::range_text() const {
  bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    return std::string(min_inclusive ? "[" : "(") + num(min) + ", " + num(max) + (max_inclusive ? "]" : ")");
  if (lo) return (min_inclusive ? ">= " : "> ") + num(min);
  if (hi) return (max_inclusive ? "<= " : "< ") + num(max);
  return {};
}

std::string ParamSpec::type_text() const {
  std::string t = to_string(type);
  if (type == ParamType::choice) t += " {" + join(choices) + "}";
  if (type == ParamType::vector && size > 0) t += " of " + std::to_string(size);
  if (has_unit(type) && !dimension.dimensionless()) t += " (" + dimension.name() + ", " + dimension.si_unit() + ")";
  return t;
}

namespace {
ParamSpec& add(Schema& s, const std::string& n, ParamType t, const std::string& doc) {
  ParamSpec p;
  p.name = n;
  p.type = t;
  p.doc = doc;
  s.params.push_back(std::move(p));
  return s.params.back();
}
}  // namespace

ParamSpec& Schema::real(const std::string& n, Dimension d, const std::string& doc) {
  return add(*this, n, ParamType::real, doc).unit(d);
}
ParamSpec& Schema::integer(const std::string& n, const std::string& doc) { return add(*this, n, ParamType::integer, doc); }
ParamSpec& Schema::boolean(const std::string& n, const std::string& doc) { return add(*this, n, ParamType::boolean, doc); }
ParamSpec& Schema::string(const std::string& n, const std::string& doc) { return add(*this, n, ParamType::string, doc); }
ParamSpec& Schema::choice(const std::string& n, std::vector<std::string> c, const std::string& doc) {
  auto& p = add(*this, n, ParamType::choice, doc);
  p.choices = std::move(c);
  return p;
}
ParamSpec& Schema::vector(const std::string& n, Dimension d, const std::string& doc) {
  return add(*this, n, ParamType::vector, doc).unit(d);
}
ParamSpec& Schema::names(const std::string& n, const std::string& doc) { return add(*this, n, ParamType::name_list, doc); }
ParamSpec& Schema::function(const std::string& n, Dimension d, const std::string& doc) {
  return add(*this, n, ParamType::function, doc).unit(d);
}
ParamSpec& Schema::vector_function(const std::string& n, Dimension d, const std::string& doc) {
  return add(*this, n, ParamType::vector_function, doc).unit(d);
}

const ParamSpec* Schema::find(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

std::vector<std::string> Schema::param_names() const {
  std::vector<std::string> out;
  for (const auto& p : params) out.push_back(p.name);
  return out;
}

// ---- Params ----

template <class T>
const T& Params::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error(module + ": parameter '" + name + "' has no value (is it declared and optional?)");
  if (const T* v = std::get_if<T>(&it->second)) return *v;
  throw std::logic_error(module + ": parameter '" + name + "' read as the wrong type");
}

double Params::real(const std::string& n) const { return get<double>(n); }
long long Params::integer(const std::string& n) const { return get<long long>(n); }
bool Params::boolean(const std::string& n) const { return get<bool>(n); }
const std::string& Params::string(const std::string& n) const { return get<std::string>(n); }
const std::vector<double>& Params::vector(const std::string& n) const { return get<std::vector<double>>(n); }
const std::vector<std::string>& Params::names(const std::string& n) const { return get<std::vector<std::string>>(n); }
const Expression& Params::function(const std::string& n) const { return get<Expression>(n); }
const VectorExpression& Params::vector_function(const std::string& n) const { return get<VectorExpression>(n); }
const SourceLocation& Params::where(const std::string& n) const {
  static const SourceLocation none;
  auto it = where_.find(n);
  return it == where_.end() ? none : it->second;
}
std::vector<std::string> Params::value_names() const {
  std::vector<std::string> out;
  for (const auto& [name, value] : values_) out.push_back(name);
  return out;
}

std::string Params::text(const std::string& name) const {
  auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  auto joined = [](const std::vector<std::string>& parts) {
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? "" : " ") + p;
    return out;
  };
  const Value& v = values_.at(name);
  if (auto d = std::get_if<double>(&v)) return number(*d);
  if (auto i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (auto b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (auto str = std::get_if<std::string>(&v)) return *str;
  if (auto vec = std::get_if<std::vector<double>>(&v)) {
    std::vector<std::string> parts;
    for (double x : *vec) parts.push_back(number(x));
    return joined(parts);
  }
  if (auto names = std::get_if<std::vector<std::string>>(&v)) return joined(*names);
  if (auto e = std::get_if<Expression>(&v)) return e->text();
  std::vector<std::string> parts;
  for (const auto& c : std::get<VectorExpression>(v).components) parts.push_back(c.text());
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

InputError Params::param_error(const std::string& name, const std::string& message, std::vector<std::string> notes) const {
  return BlockErrors(*this).param_error(name, message, std::move(notes));
}
InputError Params::block_error(const std::string& message, std::vector<std::string> notes) const {
  return BlockErrors(*this).block_error(message, std::move(notes));
}

InputError BlockErrors::param_error(const std::string& name, const std::string& message,
                                    std::vector<std::string> notes) const {
  auto it = where_.find(name);
  const SourceLocation& at = it != where_.end() && it->second.known() ? it->second : location_;
  return InputError(at, "[" + block_path_ + "] '" + name + "': " + message, std::move(notes));
}
InputError BlockErrors::block_error(const std::string& message, std::vector<std::string> notes) const {
  return InputError(location_, "[" + block_path_ + "] " + message, std::move(notes));
}

void Params::set(const std::string& n, Value v, SourceLocation w) {
  values_.insert_or_assign(n, std::move(v));
  where_[n] = std::move(w);
}

// ---- validation ----

namespace {

// Expands ${name} of text variables only. A vector function used to expand every reference as
// text, so "${v0} * x" became "2 m/s * x", which does not parse; numeric references now stay
// for each Expression to bind with its dimension, as in a scalar function.
std::string expand_text_references(const std::string& raw, const DeckVariables& vars) {
  std::string out;
  std::size_t i = 0;
  while (i < raw.size()) {
    std::size_t close = raw.compare(i, 2, "${") == 0 ? raw.find('}', i + 2) : std::string::npos;
    if (close == std::string::npos) {
      out += raw[i++];
      continue;
    }
    const auto* v = vars.find(raw.substr(i + 2, close - i - 2));
    out += v && !v->numeric ? v->text : raw.substr(i, close - i + 1);  // unknown: Expression reports it
    i = close + 1;
  }
  return out;
}


struct Checker {
  const Schema& schema;
  const ValidationContext& ctx;
  Diagnostics& diag;
  std::string prefix;  // "[Outputs/vtk] "

  SourceLocation shift(SourceLocation loc, int column_offset, int length) const {
    if (column_offset >= 0 && loc.known() && column_offset < loc.length) {
      loc.column += column_offset;
      loc.length = std::max(1, length);
    }
    return loc;
  }

  void value_error(const ParamSpec& p, const SourceLocation& loc, const ValueError& e) {
    auto& d = diag.error(shift(loc, e.column, 1), prefix + "'" + p.name + "': " + e.what());
    d.notes = e.notes;
  }

  // A value's dimension must match; a plain number is taken as SI in the declared dimension.
  bool dimension_ok(const ParamSpec& p, const Quantity& q, const std::string& text, const SourceLocation& loc) {
    if (!q.dimension_known || q.dimension == p.dimension) return true;
    if (q.dimension.dimensionless()) return true;
    std::string want = p.dimension.dimensionless() ? "a plain number" : with_article(p.dimension.name());
    diag.error(loc, prefix + "'" + p.name + "' expects " + want + ", got '" + text + "' (" +
                        with_article(q.dimension.name()) + ")")
        .notes.push_back(p.dimension.dimensionless() ? "remove the unit"
                                                     : "give it in " + p.dimension.si_unit() + " or a unit of " +
                                                           p.dimension.name());
    return false;
  }

  bool range_ok(const ParamSpec& p, double v, const std::string& text, const SourceLocation& loc) {
    bool ok = !(v < p.min || v > p.max || (!p.min_inclusive && v == p.min) || (!p.max_inclusive && v == p.max));
    if (!ok)
      diag.error(loc, prefix + "'" + p.name + "' = " + text + " is out of range: must be " + p.range_text() +
                          (p.dimension.dimensionless() || !has_unit(p.type) ? "" : " " + p.dimension.si_unit()));
    return ok;
  }

  std::optional<Params::Value> read(const ParamSpec& p, const std::string& raw, const SourceLocation& loc) {
    try {
      const DeckVariables& vars = *ctx.variables;
      switch (p.type) {
        case ParamType::real: {
          Quantity q = evaluate_scalar(raw, vars);
          if (!dimension_ok(p, q, raw, loc) || !range_ok(p, q.value, raw, loc)) return std::nullopt;
          return q.value;
        }
        case ParamType::integer: {
          Quantity q = evaluate_scalar(raw, vars);
          if (q.dimension_known && !q.dimension.dimensionless()) {
            diag.error(loc, prefix + "'" + p.name + "' expects an integer, got '" + raw + "' (" +
                                with_article(q.dimension.name()) + ")");
            return std::nullopt;
          }
          if (std::fabs(q.value) > 9.0e15 || q.value != std::floor(q.value)) {
            diag.error(loc, prefix + "'" + p.name + "' expects an integer, got '" + raw + "'");
            return std::nullopt;
          }
          if (!range_ok(p, q.value, raw, loc)) return std::nullopt;
          return static_cast<long long>(q.value);
        }
        case ParamType::boolean: return parse_bool(expand_references(raw, vars));
        case ParamType::string: return expand_references(raw, vars);
        case ParamType::choice: {
          std::string v = expand_references(raw, vars);
          for (const auto& c : p.choices)
            if (c == v) return v;
          diag.error(loc, prefix + "'" + p.name + "' cannot be '" + v + "'")
              .notes.push_back(suggestion_note(v, p.choices, "choices"));
          return std::nullopt;
        }
        case ParamType::vector: {
          std::vector<Quantity> qs = evaluate_vector(raw, vars);
          int want = p.size > 0 ? p.size : ctx.dimension;
          if (static_cast<int>(qs.size()) != want) {
            diag.error(loc, prefix + "'" + p.name + "' needs " + std::to_string(want) + " components" +
                                (p.size > 0 ? "" : " (the problem is " + std::to_string(ctx.dimension) + "D)") +
                                ", got " + std::to_string(qs.size()) + " in '" + raw + "'");
            return std::nullopt;
          }
          std::vector<double> v;
          for (const auto& q : qs) {
            if (!dimension_ok(p, q, raw, loc) || !range_ok(p, q.value, raw, loc)) return std::nullopt;
            v.push_back(q.value);
          }
          return v;
        }
        case ParamType::name_list: return split_names(expand_references(raw, vars));
        case ParamType::function: {
          Expression e(raw, vars);
          if (!dimension_ok(p, e.probe(), raw, loc)) return std::nullopt;
          return e;
        }
        case ParamType::vector_function: {
          std::vector<std::string> parts = split_components(expand_text_references(raw, vars));
          int want = p.size > 0 ? p.size : ctx.dimension;
          if (static_cast<int>(parts.size()) != want) {
            diag.error(loc, prefix + "'" + p.name + "' needs " + std::to_string(want) +
                                " comma-separated expressions, got " + std::to_string(parts.size()) + " in '" + raw + "'");
            return std::nullopt;
          }
          VectorExpression ve;
          for (const auto& part : parts) {
            Expression e(part, vars);
            if (!dimension_ok(p, e.probe(), raw, loc)) return std::nullopt;
            ve.components.push_back(std::move(e));
          }
          return ve;
        }
      }
    } catch (const ValueError& e) {
      value_error(p, loc, e);
    }
    return std::nullopt;
  }
};

}  // namespace

Params validate(const DeckBlock& block, const Schema& schema, const ValidationContext& ctx, Diagnostics& diag,
                const std::vector<std::string>& ignored_keys) {
  static const DeckVariables no_variables;
  ValidationContext c = ctx;
  if (!c.variables) c.variables = &no_variables;
  Checker check{schema, c, diag, "[" + block.path + "] "};
  Params params;
  params.block_path = block.path;
  params.module = schema.full_name();
  params.location = block.location;
  std::vector<std::string> misspelt;

  for (const auto& e : block.entries) {
    if (std::find(ignored_keys.begin(), ignored_keys.end(), e.key) != ignored_keys.end()) continue;
    const ParamSpec* p = schema.find(e.key);
    if (!p) {
      std::string what = schema.category == "framework" ? "[" + schema.name + "]" : schema.full_name();
      diag.error(e.key_location, check.prefix + "'" + e.key + "' is not a parameter of " + what)
          .notes.push_back(suggestion_note(e.key, schema.param_names()));
      // A misspelt required key is one mistake: its "missing required" twin would only repeat it.
      std::string meant = nearest(e.key, schema.param_names());
      if (!meant.empty()) misspelt.push_back(meant);
      continue;
    }
    if (auto v = check.read(*p, e.value, e.value_location)) params.set(p->name, std::move(*v), e.value_location);
  }
  for (const auto& p : schema.params) {
    if (block.find(p.name)) continue;
    if (p.required && std::find(misspelt.begin(), misspelt.end(), p.name) != misspelt.end()) continue;
    if (p.required) {
      diag.error(block.location, check.prefix + "missing required parameter '" + p.name + "' (" + p.type_text() + ")")
          .notes.push_back(p.name + ": " + p.doc);
    } else if (p.default_value) {
      SourceLocation none;
      if (auto v = check.read(p, *p.default_value, none)) params.set(p.name, std::move(*v), none);
    }
  }
  return params;
}

}  // namespace adaptsph
