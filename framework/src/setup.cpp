#include <adaptsph/setup.hpp>

#include "coarsening_driver.hpp"
#include "refinement_driver.hpp"
#include "sph_scheme.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace adaptsph {

namespace fs = std::filesystem;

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

struct ModuleBlock {
  const DeckBlock* block;
  std::string category;
};

// Walks the deck and finds each module block; layout errors go into `diag`.
void collect(const DeckBlock& b, std::vector<ModuleBlock>& found, Diagnostics& diag) {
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
        collect(child, found, diag);
        break;
      case BlockRule::Kind::settings:
        // Validated by Plan::build; a material block also holds its models.
        if (!allowed_children(child.path).empty()) collect(child, found, diag);
        break;
    }
  }
}

// Module blocks may not contain sub-blocks (a module's parameters are flat).
void reject_sub_blocks(const DeckBlock& b, Diagnostics& diag) {
  for (const auto& c : b.children)
    diag.error(c.location, "[" + b.path + "] is a module block and cannot contain [" + c.name + "]");
}

int category_order(const std::string& c) {
  if (c == "geometry") return 0;
  if (c == "condition") return 1;
  return 2;
}

}  // namespace

std::unique_ptr<Plan> Plan::build(const Deck& deck, Registry& registry, ModuleLoader& loader) {
  auto plan = std::make_unique<Plan>();
  Diagnostics diag;
  // Where errors about the deck as a whole (a missing block) point: its file, no line.
  const SourceLocation whole_deck{std::make_shared<SourceFile>(SourceFile{deck.main_file.string(), ""}), 0, 0};
  plan->variables = DeckVariables::from_deck(deck.root, diag);

  // [Problem] first: the spatial dimension shapes every vector parameter.
  ValidationContext ctx{&plan->variables, 3};
  const DeckBlock* problem = deck.root.child("Problem");
  ProblemSettings& s = plan->settings;
  std::string stem = fs::path(deck.main_file).stem().string();
  s.deck_directory = fs::path(deck.main_file).parent_path();
  if (!problem) {
    diag.error(whole_deck,
               "the deck has no [Problem] block")
        .notes.push_back("add: [Problem] dimension = 2 end_time = 1 ms []");
  } else {
    Params p = validate(*problem, framework_schema("Problem"), ctx, diag);
    reject_sub_blocks(*problem, diag);
    if (p.has("dimension")) s.dimension = static_cast<int>(p.integer("dimension"));
    if (p.has("end_time")) s.end_time = p.real("end_time");
    if (p.has("max_steps")) s.max_steps = p.integer("max_steps");
    s.name = p.has("name") ? p.string("name") : stem;
    s.output_directory = p.has("output_directory") ? fs::path(p.string("output_directory")) : fs::path(s.name + "-output");
  }
  ctx.dimension = s.dimension;

  if (const DeckBlock* plugins = deck.root.child("Plugins")) {
    Params p = validate(*plugins, framework_schema("Plugins"), ctx, diag);
    reject_sub_blocks(*plugins, diag);
    if (p.has("paths"))
      for (const auto& path : p.names("paths")) {
        fs::path full = fs::path(path).is_absolute() ? fs::path(path) : s.deck_directory / path;
        std::error_code ec;
        if (!fs::exists(full, ec)) {
          diag.error(p.where("paths"), "[Plugins] 'paths': '" + full.string() + "' does not exist");
          continue;
        }
        loader.add_path(full);
      }
  }

  const DeckBlock no_block;
  const DeckBlock* sph_block = deck.root.child("SPH");
  const Params& sph = plan->block_params_.emplace_back(validate(sph_block ? *sph_block : no_block, sph_schema(), ctx, diag));
  if (sph_block) reject_sub_blocks(*sph_block, diag);
  const DeckBlock* refinement_block = deck.root.child("Refinement");
  const Params* refinement =
      refinement_block ? &plan->block_params_.emplace_back(validate(*refinement_block, refinement_schema(), ctx, diag)) : nullptr;
  const DeckBlock* coarsening_block = deck.root.child("Coarsening");
  const Params* coarsening =
      coarsening_block ? &plan->block_params_.emplace_back(validate(*coarsening_block, coarsening_schema(), ctx, diag)) : nullptr;
  plan->neighbour_skin = sph.has("neighbour_skin") ? sph.real("neighbour_skin") : 0.1;

  // Materials: their constants are shared by the models inside them.
  std::map<std::string, const Params*> materials;
  std::vector<MaterialGroups> material_groups;
  if (const DeckBlock* mats = deck.root.child("Materials")) {
    for (const auto& m : mats->children) {
      const Params& mp = plan->block_params_.emplace_back(validate(m, framework_schema("Material"), ctx, diag));
      materials[m.path] = &mp;
      material_groups.push_back({m.name, mp.has("groups") ? mp.names("groups") : std::vector<std::string>{}});
    }
  }

  std::vector<ModuleBlock> blocks;
  collect(deck.root, blocks, diag);
  // 'enable = false' leaves a module block out of the run, so that one deck can switch a clamp or
  // an output on and off with a variable or an override.
  blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                              [&](const ModuleBlock& mb) {
                                const DeckEntry* e = mb.block->find("enable");
                                if (!e) return false;
                                try {
                                  return !parse_bool(expand_references(e->value, plan->variables));
                                } catch (const ValueError& x) {
                                  diag.error(e->value_location, "[" + mb.block->path + "] 'enable': " + x.what());
                                  return true;
                                }
                              }),
               blocks.end());

  // Load only the libraries providing the names this deck uses; a name nobody provides is
  // reported below, where its block is known, with the names that do exist.
  std::set<ModuleName> wanted;
  for (const auto& mb : blocks)
    if (const DeckEntry* t = mb.block->find("type")) wanted.insert({mb.category, expand_references(t->value, plan->variables)});
  std::map<ModuleName, std::string> available;
  try {
    loader.load_providers(wanted);
    available = loader.available();
  } catch (const InputError& e) {
    diag.append(e.diagnostics());
    throw InputError(diag);
  }

  struct Pending {
    const DeckBlock* block;
    const ModuleEntry* entry;
    Params params;
  };
  std::vector<Pending> pending;
  for (const auto& mb : blocks) {
    const DeckBlock& b = *mb.block;
    reject_sub_blocks(b, diag);
    const DeckEntry* t = b.find("type");
    if (!t) {
      std::vector<std::string> names;
      for (const auto& [n, file] : available)
        if (n.first == mb.category) names.push_back(n.second);
      diag.error(b.location, "[" + b.path + "] needs 'type = ...' naming a " + mb.category + " module")
          .notes.push_back(names.empty() ? "no " + mb.category + " module is available"
                                         : mb.category + " modules: " + join(names));
      continue;
    }
    std::string type = expand_references(t->value, plan->variables);
    const ModuleEntry* entry = registry.find(mb.category, type);
    if (!entry) {
      std::vector<std::string> names;
      for (const auto& [n, file] : available)
        if (n.first == mb.category) names.push_back(n.second);
      auto& d = diag.error(t->value_location, "[" + b.path + "] there is no " + mb.category + " module '" + type + "'");
      d.notes.push_back(names.empty() ? "no " + mb.category + " module is available on the module path"
                                      : suggestion_note(type, names, mb.category + " modules"));
      // A module of that name in another category is a likely slip.
      for (const auto& [n, file] : available)
        if (n.second == type && n.first != mb.category)
          d.notes.push_back("'" + type + "' is " + with_article(n.first) + " module (in " + fs::path(file).filename().string() +
                            "); it belongs in " + with_article(n.first) + " block");
      continue;
    }
    Params p = validate(b, entry->schema, ctx, diag, {"type", "enable"});
    pending.push_back({&b, entry, std::move(p)});
  }
  // Every run needs particles and a way to move them.
  for (const auto& [block, category] : {std::pair<const char*, const char*>{"Geometry", "geometry"},
                                        std::pair<const char*, const char*>{"Integrator", "integrator"}}) {
    bool present = std::any_of(blocks.begin(), blocks.end(), [&](const ModuleBlock& mb) { return mb.category == category; });
    if (present) continue;
    std::vector<std::string> names;
    for (const auto& [n, file] : available)
      if (n.first == category) names.push_back(n.second);
    diag.error(whole_deck,
               std::string("the deck has no [") + block + "] block")
        .notes.push_back(std::string(category) + " modules: " + (names.empty() ? "(none available)" : join(names)));
  }
  if (diag.has_errors()) throw InputError(diag);

  // Build the modules; a constructor may still refuse a combination of values.
  for (auto& pe : pending) {
    ModuleInstance mi;
    mi.block_path = pe.block->path;
    mi.category = pe.entry->schema.category;
    mi.type = pe.entry->schema.name;
    mi.params = std::move(pe.params);
    try {
      const Params* material = nullptr;
      for (const auto& [path, mp] : materials)
        if (pe.block->path.rfind(path + "/", 0) == 0) material = mp;
      mi.module = registry.create(*pe.entry, ModuleArgs{mi.params, pe.block->path, pe.block->name, s.dimension, material});
      mi.module->declare(mi.declaration);
    } catch (const InputError& e) {
      diag.append(e.diagnostics());
      continue;
    } catch (const std::exception& e) {
      diag.error(pe.block->location, "[" + pe.block->path + "] " + mi.label() + ": " + e.what());
      continue;
    }
    plan->modules.push_back(std::move(mi));
  }
  if (diag.has_errors()) throw InputError(diag);

  std::stable_sort(plan->modules.begin(), plan->modules.end(), [](const ModuleInstance& a, const ModuleInstance& b) {
    return category_order(a.category) < category_order(b.category);
  });
  // The kernel, and the SPH scheme for decks with materials.
  bool writes_stress = false, needs_neighbours = !material_groups.empty();
  for (auto& m : plan->modules) {
    for (const auto& use : m.declaration.stages())
      if (std::find(use.writes.begin(), use.writes.end(), "stress") != use.writes.end()) writes_stress = true;
    needs_neighbours = needs_neighbours || m.declaration.needs_neighbours();
    if (m.category == "kernel") {
      plan->kernel = dynamic_cast<const KernelModule*>(m.module.get());
      if (!plan->kernel)
        diag.error(SourceLocation{}, m.label() + " does not implement the kernel interface (adaptsph::KernelModule)");
    }
  }
  if (needs_neighbours && !deck.root.child("Kernel")) {
    diag.error(whole_deck,
               "the deck has no [Kernel] block, but its SPH particles need one")
        .notes.push_back("add: [Kernel] type = gaussian []");
  }
  if (diag.has_errors()) throw InputError(diag);

  // Refinement: the driver asks the deck's criteria and splits with its pattern.
  std::unique_ptr<Module> refinement_driver;
  if (refinement) {
    std::vector<const RefinementCriterion*> criteria;
    const RefinementPatternModule* pattern = nullptr;
    std::string kernel_name;
    for (auto& m : plan->modules) {
      if (m.category == "kernel") kernel_name = m.type;
      if (m.category == "refinement_criterion") {
        auto* c = dynamic_cast<const RefinementCriterion*>(m.module.get());
        if (!c) diag.error(SourceLocation{}, m.label() + " does not implement adaptsph::RefinementCriterion");
        criteria.push_back(c);
      }
      if (m.category == "refinement_pattern") {
        pattern = dynamic_cast<const RefinementPatternModule*>(m.module.get());
        if (!pattern) diag.error(SourceLocation{}, m.label() + " does not implement adaptsph::RefinementPatternModule");
      }
    }
    if (criteria.empty())
      diag.error(refinement_block->location, "[Refinement] has no criteria, so nothing would ever be refined")
          .notes.push_back("add: [Criteria] [stress] type = von_mises threshold = 300 MPa [] []");
    if (!pattern)
      diag.error(refinement_block->location, "[Refinement] has no [Pattern]: where would the children go?")
          .notes.push_back("add: [Pattern] type = cubical dispersion = 0.5 smoothing_length_ratio = 0.85 []");
    if (!plan->kernel) diag.error(refinement_block->location, "[Refinement] needs a [Kernel] for the children's density");
    if (diag.has_errors()) throw InputError(diag);
    try {
      refinement_driver = make_refinement(*refinement, std::move(criteria), *pattern, *plan->kernel, kernel_name, s.dimension);
    } catch (const InputError& e) {
      diag.append(e.diagnostics());
      throw InputError(diag);
    }
  }

  // Coarsening: the driver asks the deck's criteria and merges the sets its strategy chooses.
  std::unique_ptr<Module> coarsening_driver;
  if (coarsening) {
    std::vector<const CoarseningCriterion*> criteria;
    const CoarseningStrategy* strategy = nullptr;
    for (auto& m : plan->modules) {
      if (m.category == "coarsening_criterion") {
        auto* c = dynamic_cast<const CoarseningCriterion*>(m.module.get());
        if (!c) diag.error(SourceLocation{}, m.label() + " does not implement adaptsph::CoarseningCriterion");
        criteria.push_back(c);
      }
      if (m.category == "coarsening_strategy") {
        strategy = dynamic_cast<const CoarseningStrategy*>(m.module.get());
        if (!strategy) diag.error(SourceLocation{}, m.label() + " does not implement adaptsph::CoarseningStrategy");
      }
    }
    if (criteria.empty())
      diag.error(coarsening_block->location, "[Coarsening] has no criteria, so nothing would ever be merged")
          .notes.push_back("add: [Criteria] [calm] type = von_mises_below threshold = 30 MPa [] []");
    if (!strategy)
      diag.error(coarsening_block->location, "[Coarsening] has no [Strategy]: which particles would merge?")
          .notes.push_back("add: [Strategy] type = family []");
    if (!plan->kernel) diag.error(coarsening_block->location, "[Coarsening] needs a [Kernel] for the merged smoothing length");
    if (diag.has_errors()) throw InputError(diag);
    coarsening_driver = make_coarsening(*coarsening, std::move(criteria), *strategy);
  }

  for (auto& m : plan->modules) plan->scheduler.add(*m.module, m.declaration, m.label());
  // The neighbour list serves the SPH scheme, the modules that declare they use it (criteria on the
  // coordination number), and refinement and coarsening, which keep it in step with the particles.
  std::vector<const char*> labels;
  if (!material_groups.empty() || needs_neighbours || refinement_driver || coarsening_driver) {
    plan->scheme.push_back(make_neighbour_search());
    labels.push_back("framework/neighbour_search");
  }
  if (!material_groups.empty()) {
    plan->scheme.push_back(make_continuity(material_groups, sph));
    plan->scheme.push_back(make_momentum(sph, writes_stress));
    labels.push_back("framework/continuity [SPH]");
    labels.push_back("framework/momentum [SPH]");
  }
  for (std::size_t k = 0; k < plan->scheme.size(); ++k) {
    ModuleDeclaration d;
    plan->scheme[k]->declare(d);
    plan->scheduler.add(*plan->scheme[k], d, labels[k]);
  }
  if (refinement_driver) {
    ModuleDeclaration d;
    refinement_driver->declare(d);
    plan->scheduler.add(*refinement_driver, d, "framework/refinement [Refinement]");
    plan->scheme.push_back(std::move(refinement_driver));
  }
  if (coarsening_driver) {
    ModuleDeclaration d;
    coarsening_driver->declare(d);
    plan->scheduler.add(*coarsening_driver, d, "framework/coarsening [Coarsening]");
    plan->scheme.push_back(std::move(coarsening_driver));
  }
  Diagnostics fields = plan->scheduler.check_fields({"position", "velocity", "mass", "h"});
  if (fields.has_errors()) throw InputError(fields);
  return plan;
}

namespace {

// Times and steps in diagnoses: std::to_string would print a 1e-8 s step as 0.000000.
std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

// Stops the run at the first particle whose state is not finite, naming it.
void check_finite(const Simulation& sim) {
  const Particles& p = sim.particles;
  for (const char* name : {"position", "velocity"}) {
    const FieldArray& f = p.field(name);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int c = 0; c < f.components; ++c)
        if (!std::isfinite(f.at(i)[c]))
          throw RunError("step " + std::to_string(sim.step) + ", t = " + seconds(sim.time) + ": particle id " +
                         std::to_string(p.id[i]) + " has a non-finite " + name +
                         "; the run is unstable (reduce the time step or check the material data)");
  }
}

}  // namespace

RunSummary run(Plan& plan, std::ostream& log, const StageObserver& observer) {
  auto wall_start = std::chrono::steady_clock::now();
  Simulation sim(plan.settings, plan.variables);
  sim.set_log(log);
  for (const auto& spec : plan.scheduler.fields()) sim.particles.add_field(spec);
  std::error_code ec;
  fs::create_directories(sim.output_directory(), ec);
  if (ec) throw RunError("cannot create output directory '" + sim.output_directory().string() + "': " + ec.message());

  std::vector<FieldArray*> reset;
  auto prepare_reset = [&] {
    reset.clear();
    for (const auto& name : sim.particles.field_names()) {
      FieldArray& f = sim.particles.field(name);
      if (f.spec.reset_each_step) reset.push_back(&f);
    }
  };
  auto run_stage = [&](Stage s) {
    plan.scheduler.run_stage(s, sim);
    if (observer) observer(s, sim);
  };
  auto evaluate_forces = [&] {
    for (FieldArray* f : reset) std::fill(f->data.begin(), f->data.end(), 0.0);
    for (Stage s : {Stage::neighbour_search, Stage::density, Stage::equation_of_state, Stage::strength, Stage::damage,
                    Stage::acceleration, Stage::contact})
      run_stage(s);
  };
  auto finish_all = [&] {
    for (auto& m : plan.modules) m.module->finish(sim);
    for (auto& m : plan.scheme) m->finish(sim);
    log.flush();  // what the modules said at the end is out, also when the run stops
  };
  if (plan.kernel) {
    sim.set_kernel(std::make_shared<Kernel>(*plan.kernel, sim.dimension()));
    sim.neighbours = NeighbourList({plan.kernel->support(), plan.neighbour_skin});
  }

  try {
    for (auto& m : plan.modules) m.module->setup(sim);
    for (auto& m : plan.scheme) m->setup(sim);
    prepare_reset();
    if (sim.particles.size() == 0) throw RunError("the deck creates no particles; add a [Geometry] block");
    // Flushed, with what setup logged: the log of a run killed later shows that it started.
    log << "Running '" << plan.settings.name << "': " << sim.particles.size() << " particles, "
        << plan.settings.dimension << "D, to t = " << plan.settings.end_time << " s" << std::endl;
    evaluate_forces();
    run_stage(Stage::diagnostics);
    run_stage(Stage::output);
    const double end = plan.settings.end_time;
    double first_dt = 0.0;
    while (sim.time < end * (1.0 - 1e-12) && sim.step < plan.settings.max_steps) {
      double dt = std::numeric_limits<double>::infinity();
      std::string limiter;
      auto consider = [&](const Module& m, const std::string& label) {
        double d = m.stable_time_step(sim);
        if (d < dt) {
          dt = d;
          limiter = label;
        }
      };
      for (auto& m : plan.modules) consider(*m.module, m.label());
      for (std::size_t k = 0; k < plan.scheme.size(); ++k) consider(*plan.scheme[k], "the SPH scheme (CFL)");
      if (!std::isfinite(dt)) throw RunError("no module limits the time step; set 'dt' in [Integrator]");
      if (first_dt == 0.0) first_dt = dt;
      // A step a million times smaller than the first means the state is blowing up.
      if (!(dt > 1e-6 * first_dt))
        throw RunError("step " + std::to_string(sim.step) + ", t = " + seconds(sim.time) +
                       ": the time step collapsed to " + seconds(dt) + " (first step " + seconds(first_dt) +
                       "), limited by " + limiter +
                       "; the run is unstable (see the last output for where)");
      sim.dt = std::min(dt, end - sim.time);
      run_stage(Stage::predict);
      evaluate_forces();
      run_stage(Stage::integration);
      sim.time += sim.dt;
      ++sim.step;
      check_finite(sim);
      run_stage(Stage::refinement);
      run_stage(Stage::coarsening);
      if (plan.scheduler.has_stage(Stage::refinement) || plan.scheduler.has_stage(Stage::coarsening)) prepare_reset();
      run_stage(Stage::diagnostics);
      run_stage(Stage::output);
    }
  } catch (...) {
    finish_all();
    throw;
  }
  finish_all();
  RunSummary r;
  r.steps = sim.step;
  r.time = sim.time;
  r.particles = sim.particles.size();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  log << "Finished: " << r.steps << " steps to t = " << r.time << " s in " << r.wall_seconds << " s wall time\n";
  plan.scheduler.report_timing(log, sim.output_directory() / "timing.csv");
  log << "Timing written to " << (sim.output_directory() / "timing.csv").string() << std::endl;
  return r;
}

}  // namespace adaptsph
