#pragma once
// Parameter schemas: every module declares its parameters as plain data. The same schema
// validates decks, prints `adaptsph describe`, and generates docs/modules.md.
#include <adaptsph/diagnostics.hpp>
#include <adaptsph/units.hpp>
#include <adaptsph/values.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace adaptsph {

enum class ParamType {
  real,             ///< a number with a unit dimension
  integer,
  boolean,
  string,
  choice,           ///< one name out of a fixed list
  vector,           ///< one number per spatial dimension (or a fixed count)
  name_list,        ///< names separated by spaces or commas
  function,         ///< a scalar expression of x, y, z, t
  vector_function,  ///< one expression of x, y, z, t per spatial dimension
};

ADAPTSPH_API std::string to_string(ParamType t);

struct ADAPTSPH_API ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  std::string doc;
  bool required = true;
  std::optional<std::string> default_value;  ///< as deck text ("1.2", "0 0 0", "true")
  Dimension dimension;                       ///< for real, vector, function
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true, max_inclusive = true;
  std::vector<std::string> choices;
  int size = 0;  ///< vector: 0 = the deck's spatial dimension, otherwise a fixed count

  // Fluent setters, so a schema reads like a table.
  ParamSpec& optional(std::string default_text) { required = false; default_value = std::move(default_text); return *this; }
  ParamSpec& optional() { required = false; default_value.reset(); return *this; }
  ParamSpec& unit(Dimension d) { dimension = d; return *this; }
  ParamSpec& at_least(double v) { min = v; min_inclusive = true; return *this; }
  ParamSpec& above(double v) { min = v; min_inclusive = false; return *this; }
  ParamSpec& at_most(double v) { max = v; max_inclusive = true; return *this; }
  ParamSpec& below(double v) { max = v; max_inclusive = false; return *this; }
  ParamSpec& components(int n) { size = n; return *this; }

  bool has_range() const { return std::isfinite(min) || std::isfinite(max); }
  std::string range_text() const;  ///< "> 0", "[0, 1]", ""
  std::string type_text() const;   ///< "real (pressure)", "choice {a, b}"
};

/// The schema of one module (or of a framework block such as [Problem]).
struct ADAPTSPH_API Schema {
  std::string category;
  std::string name;
  std::string doc;
  std::vector<ParamSpec> params;

  Schema() = default;
  Schema(std::string category, std::string name, std::string doc)
      : category(std::move(category)), name(std::move(name)), doc(std::move(doc)) {}

  ParamSpec& real(const std::string& n, Dimension d, const std::string& doc);
  ParamSpec& integer(const std::string& n, const std::string& doc);
  ParamSpec& boolean(const std::string& n, const std::string& doc);
  ParamSpec& string(const std::string& n, const std::string& doc);
  ParamSpec& choice(const std::string& n, std::vector<std::string> choices, const std::string& doc);
  ParamSpec& vector(const std::string& n, Dimension d, const std::string& doc);
  ParamSpec& names(const std::string& n, const std::string& doc);
  ParamSpec& function(const std::string& n, Dimension d, const std::string& doc);
  ParamSpec& vector_function(const std::string& n, Dimension d, const std::string& doc);

  const ParamSpec* find(const std::string& n) const;
  std::vector<std::string> param_names() const;
  std::string full_name() const { return category + "/" + name; }
};

/// Validated parameter values of one block, in SI units.
class ADAPTSPH_API Params {
 public:
  using Value = std::variant<double, long long, bool, std::string, std::vector<double>, std::vector<std::string>,
                             Expression, VectorExpression>;

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  double real(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;  ///< also for choices
  const std::vector<double>& vector(const std::string& name) const;
  const std::vector<std::string>& names(const std::string& name) const;
  const Expression& function(const std::string& name) const;
  const VectorExpression& vector_function(const std::string& name) const;
  /// Where the value was written (the deck, an override, or the schema's default).
  const SourceLocation& where(const std::string& name) const;
  /// The names that have a value, in order.
  std::vector<std::string> value_names() const;
  /// A value as text, in SI: numbers with 17 digits, expressions as written (with ${...} expanded).
  std::string text(const std::string& name) const;

  void set(const std::string& name, Value v, SourceLocation where);

  std::string block_path;  ///< "Outputs/vtk"
  std::string module;      ///< "output/vtk"
  SourceLocation location;  ///< the block's header in the deck

  /// An input error about parameter `name`: "[block] 'name': message", at the place in the deck
  /// that set it, or at the block when the value is a default. Modules throw it from their
  /// constructors; BlockErrors makes the same after construction.
  InputError param_error(const std::string& name, const std::string& message, std::vector<std::string> notes = {}) const;
  /// An input error about the block as a whole: "[block] message", at the block's header.
  InputError block_error(const std::string& message, std::vector<std::string> notes = {}) const;

 private:
  template <class T> const T& get(const std::string& name) const;
  std::map<std::string, Value> values_;
  std::map<std::string, SourceLocation> where_;
  friend class BlockErrors;
};

/// What a module keeps of its block to report input errors after construction (in setup, when
/// the particles or the bodies it names turn out wrong): the same errors as Params makes, without
/// the values.
class ADAPTSPH_API BlockErrors {
 public:
  BlockErrors() = default;
  explicit BlockErrors(const Params& params)
      : block_path_(params.block_path), location_(params.location), where_(params.where_) {}
  InputError param_error(const std::string& name, const std::string& message, std::vector<std::string> notes = {}) const;
  InputError block_error(const std::string& message, std::vector<std::string> notes = {}) const;
  const std::string& block_path() const { return block_path_; }

 private:
  std::string block_path_;
  SourceLocation location_;
  std::map<std::string, SourceLocation> where_;
};

/// What validation needs to know about the whole deck.
struct ValidationContext {
  const DeckVariables* variables = nullptr;
  int dimension = 3;  ///< spatial dimension of the problem
};

/// Checks `block` against `schema`: unknown keys (with suggestions), missing required values,
/// wrong types, wrong units, out-of-range values. Every problem goes into `diag`.
/// `ignored_keys` are handled by the caller (such as "type").
ADAPTSPH_API Params validate(const DeckBlock& block, const Schema& schema, const ValidationContext& ctx,
                             Diagnostics& diag, const std::vector<std::string>& ignored_keys = {});

}  // namespace adaptsph
