#include <adaptsph/scheduler.hpp>
#include <adaptsph/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>

namespace adaptsph {

void Scheduler::add(Module& module, const ModuleDeclaration& decl, std::string label) {
  entries_.push_back({&module, decl, label});
  for (const auto& use : decl.stages()) tasks_.push_back({use.stage, &module, label});
  std::stable_sort(tasks_.begin(), tasks_.end(), [](const Task& a, const Task& b) { return a.stage < b.stage; });
}

Diagnostics Scheduler::check_fields(const std::vector<std::string>& always_present) const {
  std::set<std::string> provided(always_present.begin(), always_present.end());
  for (const auto& e : entries_) {
    provided.insert(e.declaration.initialised().begin(), e.declaration.initialised().end());
    for (const auto& use : e.declaration.stages()) provided.insert(use.writes.begin(), use.writes.end());
  }
  Diagnostics diag;
  auto unprovided = [&](const Entry& e, const std::string& f, const std::string& when) {
    if (provided.count(f)) return;
    diag.error({}, when + e.label + " reads particle field '" + f + "', but no module writes it")
        .notes.push_back("add a module that provides '" + f + "', or remove " + e.label);
  };
  for (const auto& e : entries_) {
    for (const auto& use : e.declaration.stages())
      for (const auto& f : use.reads) unprovided(e, f, std::string("stage '") + to_string(use.stage) + "': ");
    for (const auto& f : e.declaration.reads_when_called()) unprovided(e, f, "");
  }

  // Each typed handle against the field's kind: a module's definition, else the standard one.
  struct Known {
    FieldKind kind;
    std::string source;
  };
  std::map<std::string, Known> known;
  for (const auto& f : standard_fields()) known[f.name] = {f.kind, "a standard field"};
  for (const auto& e : entries_)
    for (const auto& spec : e.declaration.defined()) known[spec.name] = {spec.kind, "defined by " + e.label};
  auto kind_name = [](FieldKind k) {
    return k == FieldKind::scalar ? "a scalar" : k == FieldKind::vector ? "a vector" : "a tensor";
  };
  auto kind_type = [](FieldKind k) {
    return k == FieldKind::scalar ? "Scalar" : k == FieldKind::vector ? "Vector" : "Tensor";
  };
  for (const auto& e : entries_) {
    std::set<std::pair<std::string, FieldKind>> seen;  // a field used at two stages is reported once
    for (const auto& t : e.declaration.typed_fields()) {
      if (!seen.insert({t.field, t.kind}).second) continue;
      auto it = known.find(t.field);
      if (it == known.end()) {
        if (t.if_present) continue;
        diag.error({}, e.label + " declares particle field '" + t.field + "' as " + kind_name(t.kind) +
                           ", but no module defines it and it is not a standard field")
            .notes.push_back("a module that introduces a field declares it with ModuleDeclaration::defines()");
      } else if (it->second.kind != t.kind) {
        diag.error({}, e.label + " declares particle field '" + t.field + "' as " + kind_name(t.kind) + ", but it is " +
                           kind_name(it->second.kind) + " field (" + it->second.source + ")")
            .notes.push_back(std::string("declare it with <") + kind_type(it->second.kind) + ">");
      }
    }
  }
  return diag;
}

std::vector<FieldSpec> Scheduler::fields() const {
  std::map<std::string, FieldSpec> out;
  auto note = [&](const std::string& name) {
    if (out.count(name)) return;
    if (const FieldSpec* s = find_standard_field(name)) out[name] = *s;
  };
  for (const auto& e : entries_)
    for (const auto& spec : e.declaration.defined()) out[spec.name] = spec;
  for (const auto& e : entries_) {
    for (const auto& f : e.declaration.initialised()) note(f);
    for (const auto& f : e.declaration.reads_when_called()) note(f);
    for (const auto& use : e.declaration.stages()) {
      for (const auto& f : use.reads) note(f);
      for (const auto& f : use.writes) note(f);
    }
  }
  std::vector<FieldSpec> v;
  for (auto& [n, s] : out) v.push_back(s);
  return v;
}

bool Scheduler::has_stage(Stage stage) const {
  return std::any_of(tasks_.begin(), tasks_.end(), [&](const Task& t) { return t.stage == stage; });
}

void Scheduler::run_stage(Stage stage, Simulation& sim) {
  for (auto& t : tasks_) {
    if (t.stage != stage) continue;
    auto start = std::chrono::steady_clock::now();
    t.module->run(stage, sim);
    t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++t.calls;
  }
}

void Scheduler::report_timing(std::ostream& out, const std::filesystem::path& csv) const {
  double total = 0.0;
  for (const auto& t : tasks_) total += t.seconds;
  std::map<Stage, double> per_stage;
  for (const auto& t : tasks_) per_stage[t.stage] += t.seconds;
  auto pct = [&](double s) { return total > 0 ? 100.0 * s / total : 0.0; };
  out << "\nWall time per stage and module:\n";
  out << "  " << std::left << std::setw(20) << "stage" << std::setw(36) << "module" << std::right << std::setw(10)
      << "calls" << std::setw(12) << "seconds" << std::setw(8) << "%" << '\n';
  for (const auto& [stage, s] : per_stage) {
    out << "  " << std::left << std::setw(20) << to_string(stage) << std::setw(36) << "(stage total)" << std::right
        << std::setw(10) << "" << std::setw(12) << std::fixed << std::setprecision(4) << s << std::setw(8)
        << std::setprecision(1) << pct(s) << '\n';
    for (const auto& t : tasks_)
      if (t.stage == stage)
        out << "  " << std::left << std::setw(20) << "" << std::setw(36) << t.label << std::right << std::setw(10)
            << t.calls << std::setw(12) << std::setprecision(4) << t.seconds << std::setw(8) << std::setprecision(1)
            << pct(t.seconds) << '\n';
  }
  out << "  total " << std::setprecision(4) << total << " s in modules\n" << std::defaultfloat;
  if (csv.empty()) return;
  // Through a temporary renamed into place: a run killed meanwhile leaves no half file.
  const std::filesystem::path tmp = csv.parent_path() / ("." + csv.filename().string() + ".tmp");
  {
    std::ofstream f(tmp);
    f << "stage,module,calls,seconds\n";
    for (const auto& t : tasks_) f << to_string(t.stage) << ",\"" << t.label << "\"," << t.calls << ',' << t.seconds << '\n';
  }
  std::error_code ec;
  std::filesystem::rename(tmp, csv, ec);
}

}  // namespace adaptsph
