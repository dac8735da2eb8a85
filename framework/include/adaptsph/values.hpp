#pragma once
// Deck values: numbers with unit suffixes, arithmetic expressions over deck variables, vectors,
// and compiled functions of x, y, z, t for initial conditions and prescribed motions.
#include <adaptsph/deck.hpp>
#include <adaptsph/units.hpp>

#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptsph {

/// A value in SI units. `dimension_known` is false for a zero, which fits any dimension.
struct ADAPTSPH_API Quantity {
  double value = 0.0;
  Dimension dimension;
  bool dimension_known = true;
};

/// A value that cannot be read; `column` is an offset into the value text (or -1).
class ADAPTSPH_API ValueError : public std::runtime_error {
 public:
  explicit ValueError(const std::string& what, int column = -1, std::vector<std::string> notes = {})
      : std::runtime_error(what), column(column), notes(std::move(notes)) {}
  ~ValueError() override;  // out of line: see InputError
  int column;
  std::vector<std::string> notes;
};

/// The deck's top-level variables ("L = 50 mm"), evaluated in order, each in SI with its dimension.
class ADAPTSPH_API DeckVariables {
 public:
  /// Evaluates the root block's entries; reports bad ones into `diag`.
  static DeckVariables from_deck(const DeckBlock& root, Diagnostics& diag);

  struct Variable {
    std::string name;
    std::string text;          ///< as written, with ${...} expanded
    bool numeric = false;
    Quantity quantity;         ///< when numeric
  };
  const Variable* find(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::vector<Variable>& all() const { return vars_; }
  void add(Variable v) { vars_.push_back(std::move(v)); }

 private:
  std::vector<Variable> vars_;
};

/// Replaces ${name} with the variable's text (for non-numeric values such as names).
ADAPTSPH_API std::string expand_references(const std::string& text, const DeckVariables& vars);

/// "210 GPa", "2*${L}", "sqrt(E/rho)": evaluated to SI with its dimension inferred.
ADAPTSPH_API Quantity evaluate_scalar(const std::string& text, const DeckVariables& vars);
/// "'0 0 -9.81 m/s^2'" (a trailing unit applies to every plain number) or "'L/2, 10 mm'".
ADAPTSPH_API std::vector<Quantity> evaluate_vector(const std::string& text, const DeckVariables& vars);
/// Splits a vector value into its components: at commas if there are any, else at whitespace.
ADAPTSPH_API std::vector<std::string> split_components(const std::string& text);

/// A compiled scalar expression of x, y, z (lengths, m) and t (time, s) and the deck's variables.
/// Evaluation is not thread-safe; each thread uses its own copy.
class ADAPTSPH_API Expression {
 public:
  Expression(const std::string& text, const DeckVariables& vars);
  Expression(const Expression&);
  Expression& operator=(const Expression&);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  double operator()(double x, double y, double z, double t) const;
  double operator()(const std::array<double, 3>& x, double t) const { return (*this)(x[0], x[1], x[2], t); }
  const std::string& text() const;
  /// The result's dimension, inferred from those of x, y, z, t and the variables used.
  Quantity probe() const;
  bool uses_space() const;
  bool uses_time() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A vector of expressions, one per component ("'v0 * x / L, 0'").
struct ADAPTSPH_API VectorExpression {
  std::vector<Expression> components;
  std::array<double, 3> operator()(const std::array<double, 3>& x, double t) const;
};

/// Parses "true/false/yes/no/on/off/1/0".
ADAPTSPH_API bool parse_bool(const std::string& text);
/// Splits a list of names at whitespace or commas.
ADAPTSPH_API std::vector<std::string> split_names(const std::string& text);

}  // namespace adaptsph
