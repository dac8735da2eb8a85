#pragma once
// A study's numbers: every case's quantities and their errors against the references, written
// as study.csv (one row per case), references.csv (one row per quantity) and study.md (the
// tables and the headline: what an adaptive case costs to reach the finest uniform error).
#include "runner.hpp"
#include "series.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace adaptsph::study {

struct ReferenceValue {
  bool available = false;
  double value = 0.0, uncertainty = 0.0;  ///< SI
  std::string source;                     ///< "analytic", "extrapolated from [Cases/uniform]" ...
  double order = 0.0, coarser_order = 0.0;  ///< extrapolated: the observed orders (NaN: none)
  std::vector<std::string> warnings;
  /// Errors are relative to a reference that is not zero, absolute (in the unit) otherwise.
  bool relative() const { return value != 0.0; }
};

struct CaseResult {
  std::vector<Measured> values;  ///< one per quantity, SI
  std::vector<std::optional<double>> errors;  ///< |value - reference|, relative or in the unit
  std::string problem;           ///< why the case has no values (no history, a missing column)
};

struct Results {
  std::vector<Record> records;       ///< one per case, in study order
  std::vector<CaseResult> cases;
  std::vector<ReferenceValue> references;  ///< one per quantity
};

/// Reads each case's history and measures it; then the references and the errors.
Results evaluate_results(const Study& study, std::vector<Record> records);

/// study.csv, references.csv and study.md in `directory`; returns the markdown.
std::string write_results(const Study& study, const Results& results, const std::filesystem::path& directory);

}  // namespace adaptsph::study
