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

void add_selection_params(Schema& schema, const std::string& what) {
  add_groups_param(schema, what);
  schema.function("region", dim::none,
                  "only particles inside this region at the start: an expression of x, y, z, nonzero inside, "
                  "e.g. 'x < x_grip' with a deck variable x_grip")
      .optional();
}

ParticleSelection::ParticleSelection(const Params& params)
    : groups_(params.names("groups")), where_(params.where("groups")) {
  if (params.has("region")) region_ = params.function("region");
}

void ParticleSelection::resolve(const Particles& p) {
  groups_.resolve(p, where_);
  ids_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!groups_.contains(p.group[i])) continue;
    if (region_ && (*region_)(p.point(i), 0.0) == 0.0) continue;
    ids_.insert(p.id[i]);
  }
  indexed_revision_.reset();
}

const std::vector<std::size_t>& ParticleSelection::indices(const Particles& p) {
  if (indexed_revision_ != p.revision()) {
    // Particles were inserted or removed since the last look-up (a step may add as many as it
    // removes): find ours by id again. A descendant of one of ours is ours too, so a split clamp
    // stays clamped: its parent is its origin, and a parent split since is found among the retired
    // (a restarted run has not seen the generations between).
    auto descends = [&](std::int64_t id, std::int64_t parent) {
      while (parent != id) {
        if (ids_.count(parent)) return true;
        const auto it = p.retired.find(parent);
        if (it == p.retired.end()) return false;
        id = parent;
        parent = it->second.origin;
      }
      return false;
    };
    indices_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!ids_.count(p.id[i])) {
        if (!descends(p.id[i], p.origin[i])) continue;
        ids_.insert(p.id[i]);
      }
      indices_.push_back(i);
    }
    indexed_revision_ = p.revision();
  }
  return indices_;
}

}  // namespace adaptsph
