#include "results.hpp"

#include "progress.hpp"
#include "richardson.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace adaptsph::study {

namespace fs = std::filesystem;

namespace {

/// A value in the quantity's unit.
double in_unit(const Quantity& q, double si) { return (si - q.unit.offset) / q.unit.factor; }

std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string csv_text(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, fraction < 0.001 ? "%.2g %%" : "%.2f %%", 100.0 * fraction);
  return buf;
}

// An error as the tables show it: a percentage when relative, in the unit otherwise.
std::string error_text(const Quantity& q, const ReferenceValue& ref, double e) {
  if (ref.relative()) return percent(e);
  return num(e / q.unit.factor, 3) + (q.unit_text == "1" ? "" : " " + q.unit_text);
}

ReferenceValue reference_of(const Study& study, const Quantity& q, std::size_t qi, const Results& r) {
  ReferenceValue ref;
  ref.order = ref.coarser_order = std::nan("");
  switch (q.reference.kind) {
    case Reference::Kind::none:
      return ref;
    case Reference::Kind::value:
      ref.available = true;
      ref.value = q.reference.value;
      ref.uncertainty = q.reference.uncertainty;
      ref.source = q.reference.uncertainty > 0 ? "published" : "analytic";
      return ref;
    case Reference::Kind::extrapolated:
      break;
  }
  std::vector<std::pair<double, double>> points;
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const Case& c = study.cases[i];
    if (c.block != q.reference.cases || !c.uniform) continue;
    if (r.cases[i].values.size() > qi && r.cases[i].values[qi].value)
      points.push_back({c.spacing, *r.cases[i].values[qi].value});
  }
  const Extrapolation x = richardson(points);
  ref.source = "extrapolated from [Cases/" + q.reference.cases + "]";
  ref.warnings = x.warnings;
  if (!x.valid) return ref;
  ref.available = true;
  ref.value = x.value;
  ref.uncertainty = x.uncertainty;
  ref.order = x.order;
  ref.coarser_order = x.coarser_order;
  return ref;
}

}  // namespace

Results evaluate_results(const Study& study, std::vector<Record> records) {
  Results r;
  r.records = std::move(records);
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    CaseResult cr;
    const Record& rec = r.records[i];
    if (!rec.has_result()) {
      cr.problem = "the run failed";
    } else {
      try {
        const History h = read_history(case_output(study, study.cases[i]) / study.history);
        cr.values = measure_case(study, study.cases[i], h, rec.stopped());
      } catch (const std::exception& e) {
        cr.problem = e.what();
      }
    }
    r.cases.push_back(std::move(cr));
  }
  for (std::size_t qi = 0; qi < study.quantities.size(); ++qi)
    r.references.push_back(reference_of(study, study.quantities[qi], qi, r));
  for (auto& cr : r.cases) {
    cr.errors.assign(study.quantities.size(), std::nullopt);
    for (std::size_t qi = 0; qi < cr.values.size(); ++qi) {
      const ReferenceValue& ref = r.references[qi];
      if (!ref.available || !cr.values[qi].value) continue;
      const double d = std::abs(*cr.values[qi].value - ref.value);
      cr.errors[qi] = ref.relative() ? d / std::abs(ref.value) : d;
    }
  }
  return r;
}

namespace {

void write_csv(const Study& study, const Results& r, const fs::path& path) {
  std::ofstream out(path);
  out << "case,block,kind,status,exit_code,spacing_m,wall_s,cpu_s,peak_memory_MiB,steps,particle_steps,"
         "particles_initial,particles_peak,particles_final,diagnosis";
  for (const auto& q : study.quantities)
    out << ',' << csv_text(q.name + " [" + q.unit_text + "]") << ',' << csv_text(q.name + " error") << ','
        << csv_text(q.name + " note");
  out << '\n';
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const Case& c = study.cases[i];
    const Record& rec = r.records[i];
    const CaseResult& cr = r.cases[i];
    out << csv_text(c.name) << ',' << csv_text(c.block) << ',' << (c.uniform ? "uniform" : "adaptive") << ','
        << rec.status << ',' << rec.exit_code << ',' << num(c.spacing) << ',' << num(rec.wall_seconds) << ','
        << num(rec.cpu_seconds) << ',' << num(rec.peak_memory_mib, 4) << ',' << rec.steps << ','
        << num(rec.particle_steps) << ',' << num(rec.particles_initial) << ',' << num(rec.particles_peak) << ','
        << num(rec.particles_final) << ',' << csv_text(!rec.diagnosis.empty() ? rec.diagnosis : cr.problem);
    for (std::size_t qi = 0; qi < study.quantities.size(); ++qi) {
      const Quantity& q = study.quantities[qi];
      const bool has = qi < cr.values.size() && cr.values[qi].value;
      out << ',' << (has ? num(in_unit(q, *cr.values[qi].value), 8) : "") << ','
          << (qi < cr.errors.size() && cr.errors[qi] ? num(*cr.errors[qi] / (r.references[qi].relative() ? 1.0 : q.unit.factor))
                                                     : "")
          << ',' << csv_text(qi < cr.values.size() ? cr.values[qi].note : "");
    }
    out << '\n';
  }
}

void write_references(const Study& study, const Results& r, const fs::path& path) {
  std::ofstream out(path);
  out << "quantity,unit,source,reference,uncertainty,error,order,coarser_order,warnings\n";
  for (std::size_t qi = 0; qi < study.quantities.size(); ++qi) {
    const Quantity& q = study.quantities[qi];
    const ReferenceValue& ref = r.references[qi];
    std::string warnings;
    for (const auto& w : ref.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    out << csv_text(q.name) << ',' << csv_text(q.unit_text) << ',' << csv_text(ref.source) << ','
        << (ref.available ? num(in_unit(q, ref.value), 8) : "") << ','
        << (ref.available ? num(ref.uncertainty / q.unit.factor, 4) : "") << ','
        << (!ref.available ? "" : ref.relative() ? "relative" : "absolute") << ',' << num(ref.order, 4) << ','
        << num(ref.coarser_order, 4) << ',' << csv_text(warnings) << '\n';
  }
}

// For one quantity: the finest uniform case against the adaptive ones.
std::string headline(const Study& study, const Results& r, std::size_t qi) {
  const Quantity& q = study.quantities[qi];
  const ReferenceValue& ref = r.references[qi];
  if (!ref.available) return "";
  int finest = -1;
  for (std::size_t i = 0; i < study.cases.size(); ++i)
    if (study.cases[i].uniform && r.cases[i].errors[qi] &&
        (finest < 0 || study.cases[i].spacing < study.cases[static_cast<std::size_t>(finest)].spacing))
      finest = static_cast<int>(i);
  if (finest < 0) return "";
  const std::size_t f = static_cast<std::size_t>(finest);
  const double fe = *r.cases[f].errors[qi], fw = r.records[f].wall_seconds;
  int cheapest_reaching = -1, best = -1;
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    if (study.cases[i].uniform || !r.cases[i].errors[qi]) continue;
    const double e = *r.cases[i].errors[qi];
    if (e <= fe && (cheapest_reaching < 0 || r.records[i].wall_seconds < r.records[static_cast<std::size_t>(cheapest_reaching)].wall_seconds))
      cheapest_reaching = static_cast<int>(i);
    if (best < 0 || e < *r.cases[static_cast<std::size_t>(best)].errors[qi]) best = static_cast<int>(i);
  }
  std::ostringstream s;
  s << "- **" << q.name << "**: the finest uniform case `" << study.cases[f].name << "` has error "
    << error_text(q, ref, fe) << " in " << cli::format_duration(fw) << ". ";
  if (best < 0) {
    s << "No adaptive case has a value.";
  } else if (cheapest_reaching >= 0) {
    const std::size_t a = static_cast<std::size_t>(cheapest_reaching);
    s << "`" << study.cases[a].name << "` reaches it (" << error_text(q, ref, *r.cases[a].errors[qi]) << ") in "
      << num(100.0 * r.records[a].wall_seconds / fw, 3) << " % of its wall time ("
      << num(100.0 * r.records[a].particle_steps / r.records[f].particle_steps, 3) << " % of its particle-steps).";
  } else {
    const std::size_t a = static_cast<std::size_t>(best);
    s << "No adaptive case reaches it; the closest, `" << study.cases[a].name << "`, has "
      << error_text(q, ref, *r.cases[a].errors[qi]) << " in " << num(100.0 * r.records[a].wall_seconds / fw, 3)
      << " % of its wall time (" << num(100.0 * r.records[a].particle_steps / r.records[f].particle_steps, 3)
      << " % of its particle-steps).";
  }
  return s.str();
}

std::string markdown(const Study& study, const Results& r) {
  std::ostringstream md;
  md << "# Study " << study.file.filename().string() << "\n\nBase deck `" << study.deck.filename().string() << "`, "
     << study.cases.size() << " cases, " << study.threads << " thread(s) each.\n\n## References\n\n"
     << "| quantity | reference | uncertainty | source | observed order |\n|---|---|---|---|---|\n";
  for (std::size_t qi = 0; qi < study.quantities.size(); ++qi) {
    const Quantity& q = study.quantities[qi];
    const ReferenceValue& ref = r.references[qi];
    md << "| " << q.name << " [" << q.unit_text << "] | " << (ref.available ? num(in_unit(q, ref.value)) : "none")
       << " | " << (ref.available && ref.uncertainty > 0 ? num(ref.uncertainty / q.unit.factor, 3) : "") << " | "
       << ref.source << " | " << num(ref.order, 3)
       << (std::isfinite(ref.coarser_order) ? " (next three: " + num(ref.coarser_order, 3) + ")" : "") << " |\n";
  }
  for (std::size_t qi = 0; qi < study.quantities.size(); ++qi)
    for (const auto& w : r.references[qi].warnings) md << "\n**warning** (" << study.quantities[qi].name << "): " << w << '\n';
  md << "\n## Cases\n\n| case | kind | spacing | particles (start/peak/end) | steps | particle-steps | wall | CPU | memory |";
  for (const auto& q : study.quantities) md << ' ' << q.name << " [" << q.unit_text << "] |";
  md << "\n|---|---|---|---|---|---|---|---|---|";
  for (std::size_t k = 0; k < study.quantities.size(); ++k) md << "---|";
  md << '\n';
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const Case& c = study.cases[i];
    const Record& rec = r.records[i];
    const CaseResult& cr = r.cases[i];
    md << "| " << c.name << (rec.status == "finished" ? "" : " (**" + std::string(rec.stopped() ? "stopped" : "failed") + "**)")
       << " | " << (c.uniform ? "uniform" : "adaptive") << " | " << num(c.spacing * 1e3, 3) << " mm | "
       << num(rec.particles_initial) << " / " << num(rec.particles_peak) << " / " << num(rec.particles_final) << " | "
       << rec.steps << " | " << num(rec.particle_steps, 3) << " | " << cli::format_duration(rec.wall_seconds) << " | "
       << cli::format_duration(rec.cpu_seconds) << " | " << num(rec.peak_memory_mib, 3) << " MiB |";
    for (std::size_t qi = 0; qi < study.quantities.size(); ++qi) {
      const Quantity& q = study.quantities[qi];
      if (qi < cr.values.size() && cr.values[qi].value) {
        md << ' ' << num(in_unit(q, *cr.values[qi].value), 5);
        if (cr.errors[qi]) md << " (" << error_text(q, r.references[qi], *cr.errors[qi]) << ")";
      } else {
        md << " – " << (qi < cr.values.size() ? cr.values[qi].note : "");
      }
      md << " |";
    }
    md << '\n';
  }
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const std::string why = !r.records[i].diagnosis.empty() ? r.records[i].diagnosis : r.cases[i].problem;
    if (!why.empty()) md << "\n- `" << study.cases[i].name << "`: " << why;
  }
  std::string lines;
  for (std::size_t qi = 0; qi < study.quantities.size(); ++qi) {
    const std::string h = headline(study, r, qi);
    if (!h.empty()) lines += h + "\n";
  }
  if (!lines.empty()) md << "\n\n## Adaptive against the finest uniform case\n\n" << lines;
  md << "\nErrors: relative to the reference, or in the quantity's unit when the reference is 0. Wall and "
        "CPU time are those of each case's process on the machine that ran the study.\n";
  return md.str();
}

}  // namespace

std::string write_results(const Study& study, const Results& results, const fs::path& directory) {
  fs::create_directories(directory);
  write_csv(study, results, directory / "study.csv");
  write_references(study, results, directory / "references.csv");
  const std::string md = markdown(study, results);
  std::ofstream(directory / "study.md") << md;
  return md;
}

}  // namespace adaptsph::study
