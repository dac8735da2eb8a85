// output/summary: one line at the end of a run with a reduced quantity (the peak von Mises stress in
// a group, say), in the unit the deck asks for, and its error against a reference value when the
// deck gives one (an analytic value, a finite-element result): what a newcomer reads first.
#include "reduction.hpp"

#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/units.hpp>
#include <adaptsph/values.hpp>

#include <cmath>
#include <cstdio>

namespace adaptsph {
namespace {

class Summary : public Module {
 public:
  explicit Summary(const ModuleArgs& a)
      : errors_(a.params),
        parameter_("[" + a.block_path + "] 'of'"),
        of_where_(a.params.where("of")),
        reduction_(output::parse_reduction(a.params.string("of"), parameter_, of_where_)),
        label_(a.params.has("label") ? a.params.string("label") : a.params.string("of")),
        unit_text_(a.params.has("unit") ? a.params.string("unit") : ""),
        reference_text_(a.params.has("reference") ? a.params.string("reference") : ""),
        reference_label_(a.params.has("reference_label") ? a.params.string("reference_label") : "") {
    if (!unit_text_.empty()) {
      std::string why;
      auto u = parse_unit(unit_text_, &why);
      if (!u) throw errors_.param_error("unit", "'" + unit_text_ + "' is not a unit: " + why);
      unit_ = *u;
    }
  }

  // The reduced field is looked up by name at setup (resolve_reduction).
  void declare(ModuleDeclaration& d) override { d.runs_at(Stage::monitors); }

  void setup(Simulation& sim) override {
    output::resolve_reduction(reduction_, sim.particles, parameter_, of_where_);
    if (reference_text_.empty()) return;
    Quantity q;
    try {
      q = evaluate_scalar(reference_text_, sim.variables());
    } catch (const ValueError& e) {
      throw errors_.param_error("reference", e.what(), e.notes);
    }
    if (!unit_text_.empty() && q.dimension_known && !(q.dimension == unit_.dimension))
      throw errors_.param_error("reference", "is " + with_article(q.dimension.name()) + ", but 'unit' " + unit_text_ +
                                                 " is " + with_article(unit_.dimension.name()));
    reference_ = q.value;
  }

  void run(Stage, Simulation& sim) override {
    value_ = output::reduce(reduction_, sim.particles);
    time_ = sim.time;
    measured_ = true;
  }

  void finish(Simulation& sim) override {
    if (!measured_) return;  // the run stopped before its first step's monitors
    const double shown = to_unit(value_);
    char line[512];
    std::snprintf(line, sizeof line, "%s: %.4g%s%s", label_.c_str(), shown, unit_text_.empty() ? "" : " ",
                  unit_text_.c_str());
    sim.log() << line;
    if (time_ < sim.settings().end_time * (1 - 1e-12)) sim.log() << " (at t = " << time_ << " s, where the run stopped)";
    if (reference_) {
      std::snprintf(line, sizeof line, "; reference %.4g%s%s%s%s%s", to_unit(*reference_),
                    unit_text_.empty() ? "" : " ", unit_text_.c_str(), reference_label_.empty() ? "" : " (",
                    reference_label_.c_str(), reference_label_.empty() ? "" : ")");
      sim.log() << line;
      if (*reference_ != 0.0) {
        std::snprintf(line, sizeof line, ", error %+.1f %%", 100.0 * (value_ - *reference_) / std::abs(*reference_));
        sim.log() << line;
      }
    }
    sim.log() << '\n';
  }

 private:
  double to_unit(double si) const { return unit_text_.empty() ? si : (si - unit_.offset) / unit_.factor; }

  BlockErrors errors_;
  std::string parameter_;
  SourceLocation of_where_;
  output::Reduction reduction_;
  std::string label_, unit_text_, reference_text_, reference_label_;
  Unit unit_;
  std::optional<double> reference_;
  double value_ = 0.0, time_ = 0.0;
  bool measured_ = false;
};

}  // namespace

void register_summary(Registrar& r) {
  Schema s("output", "summary",
           "One line at the end of the run: a quantity reduced over a particle group at the last step, in a chosen "
           "unit, and its error against a reference value when one is given.");
  s.string("of",
           "the quantity, op:field:group as the history's reductions write it (op sum, mean, min or max), e.g. "
           "'max:von_mises:specimen'; an optional fourth part field>value keeps only the particles passing it");
  s.string("label", "what the line calls it (default: the 'of' text)").optional();
  s.string("unit", "the unit it is printed in, e.g. MPa (default: SI)").optional();
  s.string("reference",
           "the value to compare with: a number with its unit or an expression of the deck's variables, e.g. "
           "'391 MPa'; its dimension must be that of 'unit'")
      .optional();
  s.string("reference_label", "where the reference comes from, printed with it, e.g. 'CalculiX'").optional();
  r.add<Summary>(std::move(s));
}

}  // namespace adaptsph
