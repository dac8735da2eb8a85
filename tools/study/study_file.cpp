// Reading a study file: its blocks against their schemas, the cases expanded from their sweeps,
// every case's plan built from the base deck, and every expression checked for its names and
// its unit, so that a mistake is reported before the first case runs.
#include "study.hpp"

#include "estimate.hpp"
#include "series.hpp"

#include <adaptsph/module_loader.hpp>
#include <adaptsph/registry.hpp>
#include <adaptsph/schema.hpp>
#include <adaptsph/setup.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace adaptsph::study {

namespace fs = std::filesystem;

std::vector<std::string> Case::override_arguments() const {
  std::vector<std::string> out;
  for (const auto& o : overrides) out.push_back(o.path + "=" + o.value);
  return out;
}

namespace {

const std::vector<std::string> kBlocks = {"Study", "Overrides", "Cases", "Columns", "Series", "Quantities"};

Schema study_schema() {
  Schema s("study", "Study", "the base deck and how its cases run");
  s.string("deck", "the base deck, relative to the study file");
  s.string("output_directory", "where the cases' outputs and the results go, relative to the study file")
      .optional();
  s.string("history", "the history file each case writes in its output directory").optional("history.csv");
  s.integer("threads", "OpenMP threads per case").optional("1").at_least(1);
  s.string("spacing", "the resolution of a case: an expression over the deck's variables, a length")
      .optional("dx");
  return s;
}

const std::vector<std::string> kMeasures = {"final", "max", "min", "at_time", "crossing", "drop", "expression"};

Schema quantity_schema() {
  Schema s("study", "Quantity", "a value read from each case's history");
  s.choice("type", kMeasures, "how the value is read");
  s.string("unit", "the unit it is reported in (1 for a pure number)");
  s.string("of", "a series expression (final, max, min, at_time, crossing, drop)").optional();
  s.string("where", "only the rows where this condition holds (max, min)").optional();
  s.real("time", dim::time, "at_time: the time of the value").optional();
  s.string("at", "crossing, drop: the series expression reported at the event").optional("time");
  s.string("level", "crossing: the level `of` crosses, in its unit").optional("0");
  s.boolean("from_start", "crossing: `of` less its value in the first row").optional("false");
  s.integer("count", "crossing: which crossing").optional("1").at_least(1);
  s.real("fraction", dim::none, "drop: the share of the running peak").optional("0.5").above(0).below(1);
  s.string("after", "drop: only once the running peak has passed this, in the unit of `of`").optional("0");
  s.string("value", "expression: over earlier quantities and the case's deck variables").optional();
  s.string("reference", "an analytic or published value (an expression over the deck's variables), or "
                        "'extrapolated'").optional();
  s.string("uncertainty", "of a published reference, in the quantity's unit").optional();
  s.string("from", "reference = extrapolated: the case block whose uniform sweep is extrapolated").optional();
  return s;
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// Splits a sweep's alternatives at the commas outside parentheses.
std::vector<std::string> split_alternatives(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : text) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) s = trimmed(s);
  return out;
}

/// "0.4 mm" -> "0.4mm": a case's name keeps the value as written, without blanks.
std::string compact(const std::string& s) {
  std::string out;
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c))) out += c;
  return out;
}

std::string directory_name(const std::string& case_name) {
  std::string out;
  for (char c : case_name) {
    if (c == '/') out += '.';
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '=' || c == '+')
      out += c;
    else out += '_';
  }
  return out;
}

SourceLocation shifted(SourceLocation where, int column, int length) {
  if (column >= 0) {
    where.column += column;
    where.length = std::max(1, length);
  }
  return where;
}

class StudyReader {
 public:
  StudyReader(const fs::path& file, Registry& registry, ModuleLoader& loader, const ReadOptions& options)
      : registry_(registry), loader_(loader), options_(options) {
    study_.file = file;
  }

  Study read() {
    file_ = parse_deck_file(study_.file);  // syntax errors end it here
    check_block_names();
    read_study_block();
    if (diag_.has_errors()) throw InputError(diag_);
    read_base_deck();
    if (diag_.has_errors()) throw InputError(diag_);
    read_columns();
    read_series();
    read_quantities();
    read_cases();
    if (diag_.has_errors()) throw InputError(diag_);
    check_expressions_for_every_case();
    if (diag_.has_errors()) throw InputError(diag_);
    return std::move(study_);
  }

 private:
  void add(const InputError& e) { diag_.append(e.diagnostics()); }
  // A problem of a case's override is the same in every case of its sweep: reported once.
  void add(const Diagnostic& d) {
    if (!reported_.insert(d.location.str() + d.message).second) return;
    diag_.error(d.location, d.message).notes = d.notes;
  }
  // The case's name where the location does not say it (a problem in the base deck).
  void add_for_case(const Case& c, Diagnostic d) {
    if (!(d.location.known() && d.location.file->name == study_.file.string())) d.message = "case '" + c.name + "': " + d.message;
    add(d);
  }

  void check_block_names() {
    for (const auto& b : file_.root.children)
      if (std::find(kBlocks.begin(), kBlocks.end(), b.name) == kBlocks.end())
        diag_.error(b.location, "a study file has no block [" + b.name + "]")
            .notes.push_back(suggestion_note(b.name, kBlocks, "blocks"));
    for (const auto& e : file_.root.entries)
      diag_.error(e.key_location, "'" + e.key + "' outside a block: a study file has no variables")
          .notes.push_back("the base deck's variables are set in [Overrides] or in a case");
  }

  void read_study_block() {
    const DeckBlock* b = file_.root.child("Study");
    if (!b) {
      diag_.error(SourceLocation{}, study_.file.string() + ": a study file needs a [Study] block naming its deck");
      return;
    }
    const Params p = validate(*b, study_schema(), {}, diag_);
    if (diag_.has_errors()) return;
    const fs::path dir = study_.file.parent_path();
    study_.deck = dir / p.string("deck");
    if (!fs::exists(study_.deck))
      diag_.error(p.where("deck"), "[Study] 'deck': there is no file " + study_.deck.string());
    if (p.has("output_directory"))
      study_.output_directory = dir / p.string("output_directory");
    else if (options_.output_directory)
      study_.output_directory = *options_.output_directory;
    else
      study_.output_directory = dir / (study_.file.stem().string() + "-study");
    study_.history = p.string("history");
    study_.threads = static_cast<int>(p.integer("threads"));
    study_.spacing = p.string("spacing");
    spacing_where_ = p.where("spacing");
  }

  void read_base_deck() {
    base_ = parse_deck_file(study_.deck);
    Diagnostics vars_diag;
    study_.base_variables = DeckVariables::from_deck(base_.root, vars_diag);
    diag_.append(vars_diag);
  }

  // Names an expression may use must not shadow one another.
  void claim_name(const std::string& name, const SourceLocation& where) {
    if (study_.base_variables.find(name)) {
      diag_.error(where, "'" + name + "' is a variable of the deck " + study_.deck.filename().string() +
                             "; give the " + "column, series or quantity another name");
      return;
    }
    if (!names_.insert(name).second) diag_.error(where, "'" + name + "' is defined twice in the study file");
  }

  void read_columns() {
    study_.columns.push_back({"time", "time", dim::time, {}});
    names_.insert("time");
    const DeckBlock* b = file_.root.child("Columns");
    if (!b) return;
    for (const auto& child : b->children)
      diag_.error(child.location, "[Columns] holds 'name = \"history column, unit\"' lines, not blocks");
    for (const auto& e : b->entries) {
      claim_name(e.key, e.key_location);
      const auto comma = e.value.rfind(',');
      if (comma == std::string::npos) {
        diag_.error(e.value_location, "[Columns] '" + e.key + "': write 'history column, unit', such as "
                                      "'mean:position_y:tip, m' (1 for a pure number)");
        continue;
      }
      Column c;
      c.name = e.key;
      c.column = trimmed(e.value.substr(0, comma));
      const std::string unit_text = trimmed(e.value.substr(comma + 1));
      std::string why;
      const auto unit = unit_text == "1" ? std::optional<Unit>(Unit{}) : parse_unit(unit_text, &why);
      if (!unit) {
        diag_.error(shifted(e.value_location, static_cast<int>(comma) + 1, static_cast<int>(e.value.size() - comma - 1)),
                    "[Columns] '" + e.key + "': '" + unit_text + "' is not a unit" + (why.empty() ? "" : ": " + why));
        continue;
      }
      c.dimension = unit->dimension;
      c.where = e.value_location;
      study_.columns.push_back(c);
    }
  }

  void read_series() {
    const DeckBlock* b = file_.root.child("Series");
    if (!b) return;
    for (const auto& child : b->children)
      diag_.error(child.location, "[Series] holds 'name = expression' lines, not blocks");
    for (const auto& e : b->entries) {
      claim_name(e.key, e.key_location);
      study_.series.push_back({e.key, e.value, e.value_location});
    }
  }

  void read_quantities() {
    const DeckBlock* b = file_.root.child("Quantities");
    if (!b || b->children.empty()) {
      diag_.error(b ? b->location : SourceLocation{},
                  study_.file.string() + ": a study needs at least one quantity in [Quantities]");
      return;
    }
    for (const auto& e : b->entries)
      diag_.error(e.key_location, "[Quantities] holds one block per quantity, not '" + e.key + " = ...'");
    const Schema schema = quantity_schema();
    for (const auto& qb : b->children) {
      Diagnostics local;
      const Params p = validate(qb, schema, {&study_.base_variables, 3}, local);
      diag_.append(local);
      if (local.has_errors()) continue;
      claim_name(qb.name, qb.location);
      Quantity q;
      q.name = qb.name;
      q.location = qb.location;
      q.measure = static_cast<Measure>(std::find(kMeasures.begin(), kMeasures.end(), p.string("type")) - kMeasures.begin());
      q.unit_text = p.string("unit");
      std::string why;
      const auto unit = q.unit_text == "1" ? std::optional<Unit>(Unit{}) : parse_unit(q.unit_text, &why);
      if (!unit) {
        add(p.param_error("unit", "'" + q.unit_text + "' is not a unit" + (why.empty() ? "" : ": " + why)));
        continue;
      }
      q.unit = *unit;
      const bool expression = q.measure == Measure::expression;
      if (expression != p.has("value"))
        add(expression ? p.block_error("type = expression needs 'value'")
                                      : p.param_error("value", "'value' is for type = expression"));
      if (!expression && !p.has("of")) add(p.block_error("type = " + p.string("type") + " needs 'of'"));
      if (q.measure == Measure::at_time && !p.has("time")) add(p.block_error("type = at_time needs 'time'"));
      if (p.has("where") && q.measure != Measure::max && q.measure != Measure::min)
        add(p.param_error("where", "'where' is for type = max and min"));
      q.of = p.has("of") ? p.string("of") : "";
      q.where = p.has("where") ? p.string("where") : "";
      q.time = p.has("time") ? p.real("time") : 0.0;
      q.at = p.string("at");
      q.from_start = p.boolean("from_start");
      q.count = static_cast<int>(p.integer("count"));
      q.fraction = p.real("fraction");
      q.value = p.has("value") ? p.string("value") : "";
      for (const char* key : {"of", "where", "at", "value"})
        q.written_at[key] = p.has(key) && p.where(key).known() ? p.where(key) : q.location;
      level_text_[q.name] = {p.string("level"), p.where("level")};
      after_text_[q.name] = {p.string("after"), p.where("after")};
      read_reference(q, p);
      study_.quantities.push_back(q);
    }
  }

  void read_reference(Quantity& q, const Params& p) {
    if (!p.has("reference")) {
      if (p.has("uncertainty")) add(p.param_error("uncertainty", "there is no 'reference' it belongs to"));
      if (p.has("from")) add(p.param_error("from", "'from' is for reference = extrapolated"));
      return;
    }
    Reference& r = q.reference;
    r.where = p.where("reference");
    const std::string text = p.string("reference");
    if (text == "extrapolated") {
      r.kind = Reference::Kind::extrapolated;
      if (!p.has("from")) {
        add(p.param_error("reference", "an extrapolated reference needs 'from': the case block of "
                                                      "the uniform sweep"));
        return;
      }
      r.cases = p.string("from");
      extrapolate_where_[q.name] = p.where("from");
      if (p.has("uncertainty"))
        add(p.param_error("uncertainty", "an extrapolated reference has its uncertainty from the "
                                                        "sweep (the grid convergence index)"));
      return;
    }
    if (p.has("from")) add(p.param_error("from", "'from' is for reference = extrapolated"));
    r.kind = Reference::Kind::value;
    auto value = in_unit_of(q, text, r.where, "reference");
    if (value) r.value = *value;
    if (p.has("uncertainty")) {
      auto u = in_unit_of(q, p.string("uncertainty"), p.where("uncertainty"), "uncertainty");
      if (u) r.uncertainty = std::abs(*u);
    }
  }

  /// A value over the base deck's variables that must have the quantity's unit.
  std::optional<double> in_unit_of(const Quantity& q, const std::string& text, const SourceLocation& where,
                                   const std::string& key) {
    try {
      const adaptsph::Quantity v = evaluate_scalar(text, study_.base_variables);
      if (v.dimension_known && v.dimension != q.unit.dimension) {
        diag_.error(where, "[Quantities/" + q.name + "] '" + key + "': '" + text + "' is " +
                               with_article(v.dimension.name()) + ", but the quantity is in " + q.unit_text + " (" +
                               q.unit.dimension.name() + ")");
        return std::nullopt;
      }
      if (!v.dimension_known && !q.unit.dimension.dimensionless() && v.value != 0.0) return std::nullopt;
      return v.value;
    } catch (const ValueError& e) {
      diag_.error(shifted(where, e.column, 1), "[Quantities/" + q.name + "] '" + key + "': " + e.what()).notes = e.notes;
      return std::nullopt;
    }
  }

  void read_cases() {
    const DeckBlock* b = file_.root.child("Cases");
    if (!b || b->children.empty()) {
      diag_.error(b ? b->location : SourceLocation{}, study_.file.string() + ": a study needs at least one case in [Cases]");
      return;
    }
    for (const auto& e : b->entries)
      diag_.error(e.key_location, "[Cases] holds one block per case, not '" + e.key + " = ...'");
    std::vector<DeckOverride> common;
    if (const DeckBlock* o = file_.root.child("Overrides")) {
      for (const auto& child : o->children)
        diag_.error(child.location, "[Overrides] holds 'Block/key = value' lines, not blocks");
      for (const auto& e : o->entries) common.push_back(as_override(e));
    }
    std::set<std::string> names;
    for (const auto& cb : b->children) {
      for (Case& c : expand(cb, common)) {
        if (!names.insert(c.name).second) {
          diag_.error(cb.location, "two cases are named '" + c.name + "'");
          continue;
        }
        study_.cases.push_back(std::move(c));
      }
      case_blocks_[cb.name] = &cb;
    }
    for (const auto& q : study_.quantities) {
      if (q.reference.kind != Reference::Kind::extrapolated) continue;
      const auto it = case_blocks_.find(q.reference.cases);
      std::vector<std::string> blocks;
      for (const auto& [name, block] : case_blocks_) blocks.push_back(name);
      if (it == case_blocks_.end()) {
        diag_.error(extrapolate_where_[q.name], "[Quantities/" + q.name + "] 'from': there is no case block [Cases/" +
                                                    q.reference.cases + "]")
            .notes.push_back(suggestion_note(q.reference.cases, blocks, "case blocks"));
        continue;
      }
      const auto uniform = std::count_if(study_.cases.begin(), study_.cases.end(), [&](const Case& c) {
        return c.block == q.reference.cases && c.uniform;
      });
      if (uniform < 3)
        diag_.error(extrapolate_where_[q.name], "[Quantities/" + q.name + "] 'from': Richardson extrapolation needs "
                                                    "at least 3 uniform cases, [Cases/" + q.reference.cases + "] has " +
                                                    std::to_string(uniform))
            .notes.push_back("a case block is a uniform sweep with 'kind = uniform' and a [sweep] of its resolution");
    }
    for (Case& c : study_.cases) build_case(c);
  }

  static DeckOverride as_override(const DeckEntry& e) {
    return {e.key, e.value, e.key_location, e.value_location, e.quoted};
  }

  std::vector<Case> expand(const DeckBlock& cb, const std::vector<DeckOverride>& common) {
    Case base;
    base.block = cb.name;
    base.overrides = common;
    if (const DeckEntry* kind = cb.find("kind")) {
      if (kind->value != "uniform" && kind->value != "adaptive")
        diag_.error(kind->value_location, "[Cases/" + cb.name + "] 'kind' is 'uniform' (a point of the resolution "
                                          "sweep) or 'adaptive', not '" + kind->value + "'");
      base.uniform = kind->value == "uniform";
    }
    base.deck = study_.deck;
    if (const DeckEntry* deck = cb.find("deck")) {
      base.deck = study_.file.parent_path() / deck->value;
      if (!fs::exists(base.deck))
        diag_.error(deck->value_location, "[Cases/" + cb.name + "] 'deck': there is no file " + base.deck.string());
    }
    for (const auto& e : cb.entries)
      if (e.key != "kind" && e.key != "deck") base.overrides.push_back(as_override(e));
    const DeckBlock* sweep = nullptr;
    for (const auto& child : cb.children) {
      if (child.name == "sweep") sweep = &child;
      else diag_.error(child.location, "[Cases/" + cb.name + "] has no block [" + child.name + "]; a case holds "
                                       "overrides and one [sweep]");
    }
    if (!sweep || sweep->entries.empty()) {
      base.name = cb.name;
      return {base};
    }
    bool zip = false;
    std::vector<std::pair<const DeckEntry*, std::vector<std::string>>> axes;
    for (const auto& e : sweep->entries) {
      if (e.key == "combine") {
        if (e.value != "product" && e.value != "zip")
          diag_.error(e.value_location, "[Cases/" + cb.name + "/sweep] 'combine' is 'product' (every combination) "
                                        "or 'zip' (the n-th values together), not '" + e.value + "'");
        zip = e.value == "zip";
        continue;
      }
      auto values = split_alternatives(e.value);
      if (std::any_of(values.begin(), values.end(), [](const std::string& v) { return v.empty(); }))
        diag_.error(e.value_location, "[Cases/" + cb.name + "/sweep] '" + e.key + "': an empty value in the list");
      axes.push_back({&e, values});
    }
    if (zip)
      for (const auto& [e, values] : axes)
        if (values.size() != axes.front().second.size())
          diag_.error(e->value_location, "[Cases/" + cb.name + "/sweep] '" + e->key + "' has " +
                                             std::to_string(values.size()) + " values, '" + axes.front().first->key +
                                             "' " + std::to_string(axes.front().second.size()) + ": 'zip' needs as many");
    std::vector<std::vector<std::size_t>> picks;  // one index per axis
    if (zip) {
      for (std::size_t i = 0; i < axes.front().second.size(); ++i) picks.push_back(std::vector<std::size_t>(axes.size(), i));
    } else {
      picks.push_back({});
      for (const auto& axis : axes) {
        std::vector<std::vector<std::size_t>> next;
        for (const auto& p : picks)
          for (std::size_t i = 0; i < axis.second.size(); ++i) {
            auto q = p;
            q.push_back(i);
            next.push_back(q);
          }
        picks = next;
      }
    }
    std::vector<Case> out;
    for (const auto& pick : picks) {
      Case c = base;
      std::string label;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const DeckEntry& e = *axes[a].first;
        const std::size_t i = std::min(pick[a], axes[a].second.size() - 1);
        const std::string& v = axes[a].second[i];
        c.overrides.push_back({e.key, v, e.key_location, e.value_location, true});
        label += (label.empty() ? "" : ",") + e.key + "=" + compact(v);
      }
      c.name = cb.name + "/" + label;
      out.push_back(std::move(c));
    }
    return out;
  }

  // The case's plan: overrides applied, schemas checked, set up once for its estimate.
  void build_case(Case& c) {
    c.directory = directory_name(c.name);
    if (!fs::exists(c.deck)) return;
    Deck deck;
    try {
      deck = c.deck == study_.deck ? base_ : parse_deck_file(c.deck);
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics().all()) add_for_case(c, d);
      return;
    }
    std::unique_ptr<Plan> plan;
    bool overridden = true;
    try {
      apply_located_overrides(deck, c.overrides);
    } catch (const InputError& e) {  // the good ones are applied: the plan shows the other problems
      for (const Diagnostic& d : e.diagnostics().all()) add_for_case(c, d);
      overridden = false;
    }
    try {
      plan = Plan::build(deck, registry_, loader_);
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics().all()) add_for_case(c, d);
      return;
    }
    if (!overridden) return;
    c.variables = plan->variables;
    try {
      const adaptsph::Quantity h = evaluate_scalar(study_.spacing, c.variables);
      if (h.dimension_known && h.dimension != dim::length)
        diag_.error(spacing_where_, "[Study] 'spacing': '" + study_.spacing + "' is " + with_article(h.dimension.name()) +
                                        " in case '" + c.name + "', not a length");
      c.spacing = h.value;
    } catch (const ValueError& e) {
      diag_.error(shifted(spacing_where_, e.column, 1), "[Study] 'spacing' in case '" + c.name + "': " + e.what()).notes =
          e.notes;
    }
    if (!options_.estimate) return;
    try {
      c.estimated_particle_steps = cli::estimate_run(*plan).particle_steps;
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics().all()) add_for_case(c, d);
    } catch (const RunError& e) {
      diag_.error(case_blocks_.count(c.block) ? case_blocks_[c.block]->location : SourceLocation{},
                  "case '" + c.name + "' stops in its first step: " + std::string(e.what()));
    }
  }

  // Every series, quantity and condition evaluated once with probe values, for every case (the
  // deck variables a case overrides may change what an expression means).
  void check_expressions_for_every_case() {
    for (const Case& c : study_.cases) {
      SeriesProbe probe(study_, c);
      Diagnostics local;
      probe.check(local);
      for (Diagnostic d : local.all()) {
        if (study_.cases.size() > 1) d.notes.push_back("in case '" + c.name + "'");
        add(d);
      }
      if (local.has_errors()) return;  // the same mistake would be reported for every case
    }
    // Levels are in the unit of `of`, known once the probe has its dimension.
    SeriesProbe probe(study_, study_.cases.front());
    for (auto& q : study_.quantities) {
      const Dimension of_dim = q.of.empty() ? Dimension{} : probe.dimension_of(q.of);
      q.level = level_in(q, level_text_[q.name], of_dim, "level");
      q.after = level_in(q, after_text_[q.name], of_dim, "after");
    }
  }

  double level_in(const Quantity& q, const std::pair<std::string, SourceLocation>& text, Dimension want,
                  const std::string& key) {
    try {
      const adaptsph::Quantity v = evaluate_scalar(text.first, study_.base_variables);
      if (v.dimension_known && v.dimension != want && v.value != 0.0)  // a zero fits any unit
        diag_.error(text.second, "[Quantities/" + q.name + "] '" + key + "': '" + text.first + "' is " +
                                     with_article(v.dimension.name()) + ", but 'of' is " + with_article(want.name()));
      return v.value;
    } catch (const ValueError& e) {
      diag_.error(shifted(text.second, e.column, 1), "[Quantities/" + q.name + "] '" + key + "': " + e.what());
      return 0.0;
    }
  }

  Registry& registry_;
  ModuleLoader& loader_;
  ReadOptions options_;
  Study study_;
  Deck file_, base_;
  Diagnostics diag_;
  SourceLocation spacing_where_;
  std::set<std::string> names_;
  std::set<std::string> reported_;
  std::map<std::string, const DeckBlock*> case_blocks_;
  std::map<std::string, SourceLocation> extrapolate_where_;
  std::map<std::string, std::pair<std::string, SourceLocation>> level_text_, after_text_;
};

}  // namespace

Study read_study(const fs::path& file, Registry& registry, ModuleLoader& loader, const ReadOptions& options) {
  return StudyReader(file, registry, loader, options).read();
}

}  // namespace adaptsph::study
