// A reduction of one particle field over a particle group, as the history's `reductions` and the
// summary's `of` write it: "op:field:group", op one of sum, mean, min, max; the field a scalar or a
// component such as velocity_x or stress_xy; an optional fourth part field>value or field<value
// keeps only the particles passing it ("max:position_z:rod:plastic_strain>0.01").
// Internal to the output modules.
#pragma once

#include <adaptsph/diagnostics.hpp>
#include <adaptsph/particles.hpp>

#include <cstddef>
#include <limits>
#include <string>

namespace adaptsph::output {

struct Reduction {
  std::string text, op, group_name;
  FieldComponent value;
  int group = -1;
  bool filtered = false;
  FieldComponent filter;
  bool above = true;
  double threshold = 0;
};

/// What one set of particles contributes: partial sums that combine across sets (a domain's ranks)
/// before the operation is applied.
struct ReductionPartial {
  double sum = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  std::size_t count = 0;
  void combine(const ReductionPartial& o);
  /// The operation's value; a reduction over no particle (an empty group, nothing passing the
  /// filter) is 0.
  double value(const std::string& op) const;
};

/// The form of a reduction, checked with the deck; `parameter` names it in errors ("[Outputs]
/// 'reductions'"), `where` is its place in the deck.
Reduction parse_reduction(const std::string& text, const std::string& parameter, const SourceLocation& where);
/// Looks the group and fields up, at setup.
void resolve_reduction(Reduction& r, const Particles& p, const std::string& parameter, const SourceLocation& where);
ReductionPartial reduce_partial(const Reduction& r, const Particles& p);
inline double reduce(const Reduction& r, const Particles& p) { return reduce_partial(r, p).value(r.op); }

}  // namespace adaptsph::output
