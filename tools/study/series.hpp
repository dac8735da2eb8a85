#pragma once
// A case's history as series, and its quantities read from them. Expressions are the deck's
// (values.hpp): they see the case's deck variables, the [Columns] of the current row, the
// [Series] so far and, for expression quantities, the quantities before them.
#include "study.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adaptsph::study {

/// A history CSV file: a header of column names, then rows of numbers.
struct History {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  /// The index of a column, or -1.
  int column(const std::string& name) const;
};
/// Throws std::runtime_error saying what is wrong with the file.
History read_history(const std::filesystem::path& path);

/// Checks the study's expressions against one case with probe values: every name known, every
/// result in the unit its quantity declares. Problems go into `diag`, at the study file.
class SeriesProbe {
 public:
  SeriesProbe(const Study& study, const Case& c);
  void check(Diagnostics& diag);
  /// The dimension a series expression has (none when it cannot be evaluated).
  Dimension dimension_of(const std::string& expression);

 private:
  const Study& study_;
  const Case& case_;
  DeckVariables vars_;  ///< the case's variables, the columns and the series, at probe values
  Diagnostics series_errors_;
};

/// One quantity of one case: its value in SI, or why there is none.
struct Measured {
  std::optional<double> value;
  std::string note;  ///< "no crossing", "no drop by the end" ...
};

/// Reads every quantity of the study from one case's history. `stopped`: the run ended early
/// (exit status 2), which a drop takes as the event when none was seen before. Throws
/// std::runtime_error when the history lacks a column the study names.
std::vector<Measured> measure_case(const Study& study, const Case& c, const History& history, bool stopped);

}  // namespace adaptsph::study
