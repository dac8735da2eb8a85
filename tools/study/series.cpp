#include "series.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace adaptsph::study {

int History::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

History read_history(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("there is no history file " + path.string());
  History h;
  std::string line, cell;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + " is empty");
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) h.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    if (row.size() != h.names.size()) break;  // a run killed while writing: the last line is cut
    h.rows.push_back(std::move(row));
  }
  return h;
}

namespace {

DeckVariables::Variable numeric(const std::string& name, double value, Dimension d) {
  return {name, std::to_string(value), true, {value, d, true}};
}

// Probe values for dimension inference: generic, positive, not 1 (a column divided by itself
// stays finite, a logarithm defined).
constexpr double kProbe = 1.3719;

std::string in_block(const Quantity& q, const std::string& key) { return "[Quantities/" + q.name + "] '" + key + "': "; }

SourceLocation at_column(SourceLocation where, int column) {
  if (column >= 0) {
    where.column += column;
    where.length = 1;
  }
  return where;
}

}  // namespace

SeriesProbe::SeriesProbe(const Study& study, const Case& c) : study_(study), case_(c), vars_(c.variables) {
  for (const auto& col : study.columns) vars_.add(numeric(col.name, kProbe, col.dimension));
  for (const auto& s : study.series) {
    try {
      const adaptsph::Quantity v = evaluate_scalar(s.expression, vars_);
      vars_.add(numeric(s.name, v.value, v.dimension));
    } catch (const ValueError& e) {
      series_errors_.error(at_column(s.where, e.column), "[Series] '" + s.name + "': " + e.what()).notes = e.notes;
      vars_.add(numeric(s.name, kProbe, {}));
    }
  }
}

Dimension SeriesProbe::dimension_of(const std::string& expression) {
  try {
    return evaluate_scalar(expression, vars_).dimension;
  } catch (const ValueError&) {
    return {};
  }
}

void SeriesProbe::check(Diagnostics& diag) {
  diag.append(series_errors_);
  DeckVariables with_quantities = case_.variables;
  for (const auto& q : study_.quantities) {
    const Dimension want = q.unit.dimension;
    auto check = [&](const std::string& key, const std::string& text, const DeckVariables& vars,
                     std::optional<Dimension> must_be) -> std::optional<Dimension> {
      try {
        const adaptsph::Quantity v = evaluate_scalar(text, vars);
        if (must_be && v.dimension_known && v.dimension != *must_be) {
diag.error(q.written_at.at(key), in_block(q, key) + "'" + text + "' is " + with_article(v.dimension.name()) +
                                     ", but the quantity is in " + q.unit_text + " (" + must_be->name() + ")");
          return std::nullopt;
        }
        return v.dimension;
      } catch (const ValueError& e) {
        auto& d = diag.error(at_column(q.written_at.at(key), e.column), in_block(q, key) + e.what());
        d.notes = e.notes;
        return std::nullopt;
      }
    };
    switch (q.measure) {
      case Measure::final:
      case Measure::max:
      case Measure::min:
      case Measure::at_time:
        check("of", q.of, vars_, want);
        if (!q.where.empty()) check("where", q.where, vars_, Dimension{});
        break;
      case Measure::crossing:
      case Measure::drop:
        check("of", q.of, vars_, std::nullopt);
        check("at", q.at, vars_, want);
        break;
      case Measure::expression:
        check("value", q.value, with_quantities, want);
        break;
    }
    with_quantities.add(numeric(q.name, kProbe, want));
  }
}

namespace {

/// The series of one case, row by row.
class Rows {
 public:
  Rows(const Study& study, const Case& c, const History& h) {
    std::vector<int> index_;  // of each [Columns] entry in the file
    for (const auto& col : study.columns) {
      const int k = h.column(col.column);
      if (k < 0) {
        std::vector<std::string> names = h.names;
        throw std::runtime_error("[Columns] '" + col.name + "': the history has no column '" + col.column + "'; " +
                                 suggestion_note(col.column, names, "columns"));
      }
      index_.push_back(k);
    }
    // Every row's variables once: the quantities read them several times each.
    for (std::size_t r = 0; r < h.rows.size(); ++r) {
      DeckVariables v = c.variables;
      for (std::size_t i = 0; i < index_.size(); ++i)
        v.add(numeric(study.columns[i].name, h.rows[r][index_[i]], study.columns[i].dimension));
      for (const auto& s : study.series) {
        const adaptsph::Quantity q = evaluate(s.expression, v);
        v.add(numeric(s.name, q.value, q.dimension));
      }
      rows_.push_back(std::move(v));
    }
  }

  std::size_t size() const { return rows_.size(); }

  std::vector<double> values(const std::string& expression) const {
    std::vector<double> out;
    for (const auto& v : rows_) out.push_back(evaluate(expression, v).value);
    return out;
  }

  static adaptsph::Quantity evaluate(const std::string& text, const DeckVariables& v) {
    try {
      return evaluate_scalar(text, v);
    } catch (const ValueError&) {
      // Not finite in this row (a division by a zero force, say): the row does not count.
      return {std::nan(""), {}, false};
    }
  }

 private:
  std::vector<DeckVariables> rows_;
};

Measured reduce(const Quantity& q, const Rows& rows, bool stopped) {
  if (rows.size() == 0) return {std::nullopt, "the history has no rows"};
  const std::vector<double> of = rows.values(q.of);
  switch (q.measure) {
    case Measure::final:
      return {of.back(), ""};
    case Measure::max:
    case Measure::min: {
      const std::vector<double> where = q.where.empty() ? std::vector<double>(of.size(), 1.0) : rows.values(q.where);
      std::optional<double> best;
      for (std::size_t i = 0; i < of.size(); ++i) {
        if (!(where[i] != 0.0) || !std::isfinite(of[i])) continue;
        if (!best || (q.measure == Measure::max ? of[i] > *best : of[i] < *best)) best = of[i];
      }
      if (!best) return {std::nullopt, "no row where '" + q.where + "'"};
      return {best, ""};
    }
    case Measure::at_time: {
      const std::vector<double> t = rows.values("time");
      if (q.time < t.front() || q.time > t.back()) return {std::nullopt, "the history does not reach t = " + std::to_string(q.time) + " s"};
      for (std::size_t i = 1; i < t.size(); ++i)
        if (t[i] >= q.time) {
          const double w = t[i] > t[i - 1] ? (q.time - t[i - 1]) / (t[i] - t[i - 1]) : 1.0;
          return {(1 - w) * of[i - 1] + w * of[i], ""};
        }
      return {of.back(), ""};
    }
    case Measure::crossing: {
      const std::vector<double> at = rows.values(q.at);
      const double base = q.from_start ? of.front() : 0.0;
      int seen = 0;
      for (std::size_t i = 1; i < of.size(); ++i) {
        const double a = of[i - 1] - base - q.level, b = of[i] - base - q.level;
        // The first row sits on the level when from_start: it is the start, not a crossing.
        if (a * b < 0 || (b == 0 && a != 0)) {
          if (++seen == q.count) {
            const double w = a / (a - b);
            return {at[i - 1] + w * (at[i] - at[i - 1]), ""};
          }
        }
      }
      return {std::nullopt, seen == 0 ? "no crossing" : "only " + std::to_string(seen) + " crossing(s)"};
    }
    case Measure::drop: {
      const std::vector<double> at = rows.values(q.at);
      double peak = -INFINITY;
      for (std::size_t i = 0; i < of.size(); ++i) {
        if (!std::isfinite(of[i])) continue;
        peak = std::max(peak, of[i]);
        if (peak > q.after && of[i] < q.fraction * peak) return {at[i], ""};
      }
      if (stopped) return {at.back(), "the run stopped"};
      return {std::nullopt, "no drop by the end"};
    }
    case Measure::expression:
      break;
  }
  return {std::nullopt, ""};
}

}  // namespace

std::vector<Measured> measure_case(const Study& study, const Case& c, const History& history, bool stopped) {
  Rows rows(study, c, history);
  std::vector<Measured> out;
  DeckVariables with_quantities = c.variables;
  for (const auto& q : study.quantities) {
    Measured m;
    if (q.measure == Measure::expression) {
      // Only when every quantity it uses has a value: an unknown one is not bound, so its
      // expression names an unknown variable and has none either.
      const adaptsph::Quantity v = Rows::evaluate(q.value, with_quantities);
      if (std::isfinite(v.value)) m.value = v.value;
      else m.note = "a quantity it uses has no value";
    } else {
      m = reduce(q, rows, stopped);
    }
    if (m.value) with_quantities.add(numeric(q.name, *m.value, q.unit.dimension));
    out.push_back(m);
  }
  return out;
}

}  // namespace adaptsph::study
