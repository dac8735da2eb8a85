#pragma once
// A study: one base deck run as several cases (named overrides and sweeps), each measured by the
// same quantities of interest and compared with a reference, so that error can be set against
// cost (docs/study.md). This header is the study file as read and checked; running the cases is
// runner.hpp, the numbers results.hpp.
#include <adaptsph/deck.hpp>
#include <adaptsph/units.hpp>
#include <adaptsph/values.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace adaptsph {
class Registry;
class ModuleLoader;
}  // namespace adaptsph

namespace adaptsph::study {

/// [Columns]: a name for a column of the runs' history file, with the unit its values are in.
struct Column {
  std::string name;    ///< as written in expressions
  std::string column;  ///< as in the history file's header
  Dimension dimension;
  SourceLocation where;
};

/// [Series]: a named expression over columns, earlier series and the case's deck variables,
/// evaluated at every row of the history.
struct Series {
  std::string name;
  std::string expression;
  SourceLocation where;
};

/// How a quantity is read from a run's series.
enum class Measure {
  final,       ///< `of` at the last row
  max,         ///< the largest `of` over the rows (where `where` holds)
  min,
  at_time,     ///< `of` at `time`, interpolated between rows
  crossing,    ///< `at` when `of` crosses `level` for the `count`-th time
  drop,        ///< `at` where `of` first falls below `fraction` of its running peak
  expression,  ///< over earlier quantities and the case's deck variables
};

/// How a quantity's error is measured.
struct Reference {
  enum class Kind {
    none,          ///< reported, not judged
    value,         ///< analytic or published: `value` +- `uncertainty`
    extrapolated,  ///< Richardson extrapolation over the uniform cases of `cases`
  };
  Kind kind = Kind::none;
  double value = 0.0;
  double uncertainty = 0.0;  ///< SI; 0 when not stated
  std::string cases;         ///< the case block whose sweep is extrapolated
  SourceLocation where;
};

/// [Quantities/<name>]
struct Quantity {
  std::string name;
  Measure measure = Measure::final;
  std::string unit_text;  ///< as it is reported ("mm")
  Unit unit;
  std::string of;         ///< a series expression
  std::string where;      ///< a condition over the series; empty: every row
  double time = 0.0;      ///< at_time
  std::string at;         ///< crossing, drop: the series expression reported
  double level = 0.0;     ///< crossing, SI
  bool from_start = false;  ///< crossing: `of` less its value in the first row
  int count = 1;            ///< crossing
  double fraction = 0.5;    ///< drop
  double after = 0.0;       ///< drop: only once the running peak has passed this (SI)
  std::string value;        ///< expression
  Reference reference;
  SourceLocation location;  ///< the block's header
  std::map<std::string, SourceLocation> written_at;  ///< where each expression's text starts
};

/// One run of the base deck.
struct Case {
  std::string name;       ///< "uniform/n=12"
  std::string block;      ///< its block in [Cases]: "uniform"
  bool uniform = false;   ///< kind = uniform: a point of the resolution sweep
  std::filesystem::path deck;  ///< the study's deck, or the case block's own `deck`
  std::string directory;  ///< under the study's output directory: "uniform.n=12"
  std::vector<DeckOverride> overrides;  ///< the study's [Overrides], then the case's own
  DeckVariables variables;              ///< the base deck's variables with the overrides applied
  double spacing = 0.0;                 ///< [Study] spacing, evaluated for this case (m)
  double estimated_particle_steps = 0.0;  ///< from its first time step (adaptsph check)

  /// "Block/key=value" for the command line of `adaptsph run`.
  std::vector<std::string> override_arguments() const;
};

struct Study {
  std::filesystem::path file;              ///< the study file
  std::filesystem::path deck;              ///< the base deck
  std::filesystem::path output_directory;  ///< the cases' outputs and the results
  std::string history = "history.csv";     ///< the history file a case writes
  int threads = 1;                         ///< OpenMP threads per case
  std::string spacing;                     ///< an expression over the deck's variables (a length)
  std::vector<Column> columns;
  std::vector<Series> series;
  std::vector<Quantity> quantities;
  std::vector<Case> cases;
  DeckVariables base_variables;  ///< for the references' expressions
};

struct ReadOptions {
  /// Set each case up and take its first step (as `adaptsph check` does) for its cost estimate
  /// and to find input errors that only set-up shows. Off: only the plans are built.
  bool estimate = true;
  /// Where the outputs go when the study file does not say: "<file stem>-study" beside it.
  std::optional<std::filesystem::path> output_directory;
};

/// Reads and checks a study file: its blocks, every case's plan (the overrides applied to the
/// base deck), every expression and unit. Throws InputError with every problem found,
/// file:line:column, before anything runs.
Study read_study(const std::filesystem::path& file, Registry& registry, ModuleLoader& loader,
                 const ReadOptions& options = {});

}  // namespace adaptsph::study
