#pragma once
// The time-step pipeline: the deck's modules ordered by stage, their field use checked at
// start-up, and their wall time measured.
#include <adaptsph/module.hpp>

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace adaptsph {

class Simulation;

class ADAPTSPH_API Scheduler {
 public:
  /// Adds a module; its stages run in stage order, modules of one stage in the order added.
  void add(Module& module, const ModuleDeclaration& declaration, std::string label);

  /// Every field read by a stage that no module writes or initialises, as errors naming the
  /// stage, the module and the field; and every field handle whose kind is not the field's (or
  /// whose field nothing defines). `always_present` are fields the framework provides.
  Diagnostics check_fields(const std::vector<std::string>& always_present) const;
  /// Every field some module reads, writes, initialises or defines, with its specification.
  std::vector<FieldSpec> fields() const;

  void run_stage(Stage stage, Simulation& sim);
  bool has_stage(Stage stage) const;

  /// Wall time per stage and per module: a table on `out` and the same as CSV in `csv`.
  void report_timing(std::ostream& out, const std::filesystem::path& csv) const;

 private:
  struct Task {
    Stage stage;
    Module* module;
    std::string label;
    double seconds = 0.0;
    long long calls = 0;
  };
  struct Entry {
    Module* module;
    ModuleDeclaration declaration;
    std::string label;
  };
  std::vector<Task> tasks_;  // sorted by stage, stable in insertion order
  std::vector<Entry> entries_;
};

}  // namespace adaptsph
