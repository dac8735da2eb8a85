#pragma once
// Restricting a module to named particle groups (a `groups` parameter; empty = every particle).
#include <adaptsph/particles.hpp>
#include <adaptsph/schema.hpp>

#include <optional>
#include <unordered_set>
#include <vector>

namespace adaptsph {

/// Adds the optional `groups` parameter to a schema.
ADAPTSPH_API ParamSpec& add_groups_param(Schema& schema, const std::string& what);

/// Which particles a module acts on. Resolved at setup, when the groups exist.
class ADAPTSPH_API GroupSelection {
 public:
  GroupSelection() = default;
  explicit GroupSelection(std::vector<std::string> names) : names_(std::move(names)) {}
  /// Checks every name exists; throws InputError at `where` naming the unknown group otherwise.
  void resolve(const Particles& particles, const SourceLocation& where);
  bool contains(std::int32_t group) const { return all_ || (group >= 0 && group < static_cast<int>(member_.size()) && member_[group]); }
  bool all() const { return all_; }

 private:
  std::vector<std::string> names_;
  std::vector<char> member_;
  bool all_ = true;
};

/// Adds `groups` and an optional `region` (an expression of x, y, z, nonzero inside) to a schema.
ADAPTSPH_API void add_selection_params(Schema& schema, const std::string& what);

/// A fixed set of particles: those of the groups that lie inside the region at setup, and the
/// children refinement makes of them. Followed by id, so it stays right when particles are
/// inserted or removed.
class ADAPTSPH_API ParticleSelection {
 public:
  ParticleSelection() = default;
  /// Reads `groups` and `region` from parameters declared by add_selection_params.
  explicit ParticleSelection(const Params& params);
  void resolve(const Particles& particles);
  /// Indices of the selected particles now.
  const std::vector<std::size_t>& indices(const Particles& particles);
  /// How many ids it follows: those selected at setup and the children made of them since
  /// (retired parents included).
  std::size_t size() const { return ids_.size(); }

 private:
  GroupSelection groups_;
  SourceLocation where_;
  std::optional<Expression> region_;
  std::unordered_set<std::int64_t> ids_;
  std::vector<std::size_t> indices_;
  std::optional<std::uint64_t> indexed_revision_;  ///< Particles::revision() of indices_
};

}  // namespace adaptsph
