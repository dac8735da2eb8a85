// geometry/region_group: moves the particles of some groups that lie inside a region into a new
// group named after the block (the grips of a tensile specimen, a loaded face). It creates no
// particles; it relabels those of the geometry blocks before it in the deck.
#include <adaptsph/groups.hpp>
#include <adaptsph/registry.hpp>
#include <adaptsph/simulation.hpp>

#include <array>
#include <cmath>

namespace adaptsph {
namespace {

class RegionGroup : public Module {
 public:
  explicit RegionGroup(const ModuleArgs& a)
      : name_(a.block_name),
        path_(a.block_path),
        sources_(a.params.names("groups")),
        groups_where_(a.params.where("groups")),
        region_where_(a.params.where("region")),
        region_(a.params.function("region")) {
    if (region_.uses_time())
      throw InputError(region_where_, "[" + path_ + "] 'region' is evaluated once, before the run; it cannot use t");
  }

  void declare(ModuleDeclaration& d) override { d.initialises<Vector>("position"); }  // read through Particles::point()

  void setup(Simulation& sim) override {
    Particles& p = sim.particles;
    const std::string order_note =
        "geometry blocks are set up in deck order: put [" + path_ + "] after the blocks that create its particles";
    if (p.find_group(name_) >= 0)
      throw InputError(groups_where_, "[" + path_ + "] the particle group '" + name_ +
                                          "' exists already; a region group needs a new name (the block's name)",
                       {"rename the block [" + path_ + "]"});
    if (p.size() == 0)
      throw InputError(region_where_, "[" + path_ + "] there are no particles yet to put into group '" + name_ + "'",
                       {order_note});
    GroupSelection from(sources_);
    try {
      from.resolve(p, groups_where_);
    } catch (const InputError& e) {
      // Say which block asked, and why a group that is in the deck may not exist yet.
      Diagnostics out;
      for (const auto& item : e.diagnostics().all()) {
        auto& n = out.error(item.location, "[" + path_ + "] 'groups': " + item.message);
        n.notes = item.notes;
        n.notes.push_back(order_note);
      }
      throw InputError(out);
    }
    const int group = p.group_index(name_);
    std::size_t moved = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!from.contains(p.group[i])) continue;
      double r = region_(p.point(i), 0.0);
      if (!std::isfinite(r))
        throw InputError(region_where_, "[" + path_ + "] 'region' is not a finite number at particle id " +
                                            std::to_string(p.id[i]));
      if (r == 0.0) continue;
      p.group[i] = group;
      ++moved;
    }
    if (moved == 0)
      throw InputError(region_where_, "[" + path_ + "] 'region' contains no particle of " +
                                          (sources_.empty() ? std::string("any group") : "groups " + join(sources_)) +
                                          "; group '" + name_ + "' would be empty",
                       {"the region is where the expression is nonzero (x, y, z in m)", order_note});
    sim.log() << "geometry/region_group [" << path_ << "]: " << moved << " particles in group '" << name_ << "'\n";
  }

 private:
  std::string name_, path_;
  std::vector<std::string> sources_;
  SourceLocation groups_where_, region_where_;
  Expression region_;
};

}  // namespace

void register_region_group(Registrar& r) {
  Schema s("geometry", "region_group",
           "Moves the particles of 'groups' that lie inside 'region' at the start into a new particle group named "
           "after the block, e.g. the grips of a tensile specimen, for conditions and outputs to select. It "
           "creates no particles: put it after the geometry blocks that create them (geometry blocks are set up "
           "in deck order). The moved particles leave their old group, so a material's or condition's 'groups' "
           "must name the new group too (or be empty).");
  add_groups_param(s, "whose particles may move into the new group");
  s.function("region", dim::none,
             "the region: an expression of x, y, z (in m), nonzero inside, e.g. 'x < x_grip || x > L - x_grip' "
             "with deck variables x_grip, L (a unit written inside the expression is not accepted). It must contain at "
             "least one particle of 'groups'");
  r.add<RegionGroup>(std::move(s));
}

}  // namespace adaptsph
