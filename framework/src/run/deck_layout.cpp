// The deck's block layout: which blocks exist, what each holds, the framework blocks' schemas,
// and the walk that finds the module blocks of a deck.
#include "deck_layout.hpp"

#include <adaptsph/setup.hpp>

#include "../adaptivity/coarsening_driver.hpp"
#include "../adaptivity/refinement_driver.hpp"
#include "../sph/sph_scheme.hpp"

#include <stdexcept>

namespace adaptsph {

const std::vector<BlockRule>& deck_layout() {
  using K = BlockRule::Kind;
  static const std::vector<BlockRule> rules = {
      {"Problem", K::settings, "", "spatial dimension, end time, output directory"},
      {"Plugins", K::settings, "", "extra module libraries to search"},
      {"Kernel", K::module, "kernel", "the SPH kernel"},
      {"Integrator", K::module, "integrator", "the time integration scheme"},
      {"Geometry", K::collection, "geometry", "bodies of particles, one per sub-block"},
      {"Conditions", K::collection, "condition", "initial and boundary conditions, body forces"},
      {"Materials", K::group, "", "one sub-block per material"},
      {"SPH", K::settings, "", "options of the SPH scheme: time step factor, artificial viscosity and stress"},
      {"Materials/*", K::settings, "", "a material: reference density, elastic constants, particle groups"},
      {"Materials/*/EOS", K::module, "eos", "equation of state"},
      {"Materials/*/Strength", K::module, "strength", "deviatoric strength model"},
      {"Materials/*/Damage", K::module, "damage", "damage model"},
      {"Bodies", K::collection, "body", "triangle-mesh bodies (walls, tools, rigid bodies), one per sub-block"},
      {"Contact", K::collection, "contact", "contact models, one per sub-block"},
      {"Refinement", K::settings, "", "adaptive refinement: how criteria combine, groups, limits"},
      {"Refinement/Criteria", K::collection, "refinement_criterion", "when a particle is refined"},
      {"Refinement/Pattern", K::module, "refinement_pattern", "where its children go"},
      {"Coarsening", K::settings, "", "adaptive coarsening: how criteria combine, groups, safeguards"},
      {"Coarsening/Criteria", K::collection, "coarsening_criterion", "when particles are merged"},
      {"Coarsening/Strategy", K::module, "coarsening_strategy", "which particles merge"},
      {"Outputs", K::collection, "output", "output writers, one per sub-block"},
  };
  return rules;
}

const Schema& framework_schema(const std::string& block) {
  static const Schema problem = [] {
    Schema s("framework", "Problem", "What is simulated and for how long.");
    s.integer("dimension", "spatial dimension of the problem: 2 or 3").at_least(2).at_most(3);
    s.real("end_time", dim::time, "simulated time at which the run ends").above(0);
    s.integer("max_steps", "the run also stops after this many steps").optional("1e9").at_least(1);
    s.real("speed_limit", dim::velocity,
           "the run stops as unstable when a particle moves faster than this (default: 10 times the fastest "
           "|v| + c of any particle at the start, c its sound speed): a blow-up is caught while it is still "
           "finite")
        .optional()
        .above(0);
    s.string("name", "name of the run (default: the deck file's name)").optional();
    s.string("output_directory", "where output goes (default: <name>-output in the working directory)").optional();
    return s;
  }();
  static const Schema plugins = [] {
    Schema s("framework", "Plugins", "Module libraries beyond the built-in ones.");
    s.names("paths", "directories or library files to search for modules, relative to the deck file").optional("");
    return s;
  }();
  static const Schema material = [] {
    Schema s("framework", "Material", "A material: its constants, and the particle groups made of it.");
    s.real("density", dim::density, "reference (initial) density rho0").above(0);
    s.real("youngs_modulus", dim::pressure, "Young's modulus E").optional().above(0);
    s.real("poisson_ratio", dim::none, "Poisson's ratio nu").optional().at_least(-1).below(0.5);
    s.names("groups", "particle groups of this material (geometry block names); empty means every particle")
        .optional("");
    return s;
  }();
  if (block == "Problem") return problem;
  if (block == "Plugins") return plugins;
  if (block == "SPH") return sph_schema();
  if (block == "Material") return material;
  if (block == "Refinement") return refinement_schema();
  if (block == "Coarsening") return coarsening_schema();
  throw std::logic_error("no framework schema for [" + block + "]");
}

namespace {

bool matches(const std::string& pattern, const std::string& path) {
  std::size_t a = 0, b = 0;
  for (;;) {
    std::size_t pa = pattern.find('/', a), pb = path.find('/', b);
    std::string sa = pattern.substr(a, pa == std::string::npos ? std::string::npos : pa - a);
    std::string sb = path.substr(b, pb == std::string::npos ? std::string::npos : pb - b);
    if (sa != "*" && sa != sb) return false;
    if ((pa == std::string::npos) != (pb == std::string::npos)) return false;
    if (pa == std::string::npos) return true;
    a = pa + 1;
    b = pb + 1;
  }
}

const BlockRule* rule_for(const std::string& path) {
  for (const auto& r : deck_layout())
    if (matches(r.pattern, path)) return &r;
  return nullptr;
}

// Names a block could have below `parent` ("*" rules accept any name).
std::vector<std::string> allowed_children(const std::string& parent) {
  std::vector<std::string> out;
  for (const auto& r : deck_layout()) {
    std::size_t slash = r.pattern.rfind('/');
    std::string dir = slash == std::string::npos ? "" : r.pattern.substr(0, slash);
    std::string leaf = slash == std::string::npos ? r.pattern : r.pattern.substr(slash + 1);
    if (leaf != "*" && (dir.empty() ? parent.empty() : !parent.empty() && matches(dir, parent))) out.push_back(leaf);
  }
  return out;
}

}  // namespace

void collect_module_blocks(const DeckBlock& b, std::vector<ModuleBlock>& found, Diagnostics& diag) {
  for (const auto& child : b.children) {
    const BlockRule* r = rule_for(child.path);
    const BlockRule* parent = b.path.empty() ? nullptr : rule_for(b.path);
    if (parent && parent->kind == BlockRule::Kind::collection) {
      found.push_back({&child, parent->category});
      continue;
    }
    if (!r) {
      diag.error(child.location, "unknown block [" + child.path + "]")
          .notes.push_back(suggestion_note(child.name, allowed_children(b.path),
                                           b.path.empty() ? "top-level blocks" : "blocks in [" + b.path + "]"));
      continue;
    }
    switch (r->kind) {
      case BlockRule::Kind::module:
        found.push_back({&child, r->category});
        break;
      case BlockRule::Kind::collection:
      case BlockRule::Kind::group:
        for (const auto& e : child.entries)
          diag.error(e.key_location, "[" + child.path + "] holds only sub-blocks, but sets '" + e.key + "'")
              .notes.push_back(r->kind == BlockRule::Kind::collection
                                   ? "put it inside a sub-block: [" + child.name + "] [name] type = ... " + e.key + " = ... [] []"
                                   : "allowed blocks here: " + join(allowed_children(child.path)));
        collect_module_blocks(child, found, diag);
        break;
      case BlockRule::Kind::settings:
        // Validated by Plan::build; a material block also holds its models.
        if (!allowed_children(child.path).empty()) collect_module_blocks(child, found, diag);
        break;
    }
  }
}

void reject_sub_blocks(const DeckBlock& b, Diagnostics& diag) {
  for (const auto& c : b.children)
    diag.error(c.location, "[" + b.path + "] is a module block and cannot contain [" + c.name + "]");
}

}  // namespace adaptsph
