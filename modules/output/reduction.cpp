#include "reduction.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace adaptsph::output {

namespace {

InputError reduction_error(const std::string& parameter, const SourceLocation& where, const std::string& text,
                           const std::string& why, std::vector<std::string> notes = {}) {
  return InputError(where, parameter + ": '" + text + "': " + why, std::move(notes));
}

FieldComponent resolve_field(const std::string& name, const std::string& text, const Particles& p,
                             const std::string& parameter, const SourceLocation& where) {
  try {
    return find_component(p, name);
  } catch (const std::invalid_argument& e) {
    throw reduction_error(parameter, where, text, e.what(),
                          {"fields: " + join(p.field_names()) + "; components as velocity_x, stress_xy"});
  }
}

}  // namespace

void ReductionPartial::combine(const ReductionPartial& o) {
  sum += o.sum;
  lo = std::min(lo, o.lo);
  hi = std::max(hi, o.hi);
  count += o.count;
}

double ReductionPartial::value(const std::string& op) const {
  if (count == 0) return 0.0;
  if (op == "sum") return sum;
  if (op == "mean") return sum / static_cast<double>(count);
  return op == "min" ? lo : hi;
}

Reduction parse_reduction(const std::string& text, const std::string& parameter, const SourceLocation& where) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    std::size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() < 3 || parts.size() > 4)
    throw reduction_error(parameter, where, text,
                          "write op:field:group or op:field:group:field>value, e.g. mean:velocity_x:grip");
  Reduction r;
  r.text = text;
  r.op = parts[0];
  r.value.field = parts[1];
  r.group_name = parts[2];
  const std::vector<std::string> ops = {"sum", "mean", "min", "max"};
  if (std::find(ops.begin(), ops.end(), r.op) == ops.end())
    throw reduction_error(parameter, where, text, "unknown operation '" + r.op + "'",
                          {suggestion_note(r.op, ops, "operations")});
  if (parts.size() == 4) {
    const std::string& cond = parts[3];
    std::size_t rel = cond.find_first_of("<>");
    std::size_t used = 0;
    try {
      if (rel != std::string::npos) r.threshold = std::stod(cond.substr(rel + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (rel == std::string::npos || rel == 0 || used == 0 || used != cond.size() - rel - 1)
      throw reduction_error(parameter, where, text,
                            "the filter '" + cond + "' is not field>value or field<value, e.g. plastic_strain>0.01");
    r.filtered = true;
    r.filter.field = cond.substr(0, rel);
    r.above = cond[rel] == '>';
  }
  return r;
}

void resolve_reduction(Reduction& r, const Particles& p, const std::string& parameter, const SourceLocation& where) {
  r.group = p.find_group(r.group_name);
  if (r.group < 0)
    throw reduction_error(parameter, where, r.text, "there is no particle group '" + r.group_name + "'",
                          {suggestion_note(r.group_name, p.group_names(), "groups")});
  r.value = resolve_field(r.value.field, r.text, p, parameter, where);
  if (r.filtered) r.filter = resolve_field(r.filter.field, r.text, p, parameter, where);
}

ReductionPartial reduce_partial(const Reduction& r, const Particles& p) {
  const FieldArray& f = p.field(r.value.field);
  const FieldArray* g = r.filtered ? &p.field(r.filter.field) : nullptr;
  ReductionPartial out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.group[i] != r.group) continue;
    if (g) {
      double c = g->at(i)[r.filter.component];
      if (r.above ? !(c > r.threshold) : !(c < r.threshold)) continue;
    }
    double v = f.at(i)[r.value.component];
    out.sum += v;
    out.lo = std::min(out.lo, v);
    out.hi = std::max(out.hi, v);
    ++out.count;
  }
  return out;
}

}  // namespace adaptsph::output
