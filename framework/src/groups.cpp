#include <adaptsph/groups.hpp>

namespace adaptsph {

ParamSpec& add_groups_param(Schema& schema, const std::string& what) {
  return schema.names("groups", "particle groups " + what + " (geometry block names); empty means every particle")
      .optional("");
}

void GroupSelection::resolve(const Particles& particles, const SourceLocation& where) {
  all_ = names_.empty();
  member_.assign(particles.group_names().size(), 0);
  for (const auto& n : names_) {
    int g = particles.find_group(n);
    if (g < 0)
      throw InputError(where, "there is no particle group '" + n + "'",
                       {suggestion_note(n, particles.group_names(), "groups")});
    member_[g] = 1;
  }
}

}  // namespace adaptsph
