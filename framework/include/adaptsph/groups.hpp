#pragma once
// Restricting a module to named particle groups (a `groups` parameter; empty = every particle).
#include <adaptsph/particles.hpp>
#include <adaptsph/schema.hpp>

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

}  // namespace adaptsph
