// Plan::build: from a parsed deck to modules that are validated, built and wired, in phases.
// Each phase collects every problem it finds; the build stops after a phase that found any, so
// the user sees all errors of that phase at once and none that follow from them.
#include "deck_layout.hpp"

#include <adaptsph/setup.hpp>

#include "../adaptivity/coarsening_driver.hpp"
#include "../adaptivity/refinement_driver.hpp"
#include "../sph/sph_scheme.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace adaptsph {

namespace fs = std::filesystem;

namespace {

int category_order(const std::string& c) {
  if (c == "geometry") return 0;
  if (c == "condition") return 1;
  return 2;
}

// Whether a module declares that it writes `field` at one of its stages.
bool writes_field(const ModuleInstance& m, const std::string& field) {
  for (const auto& use : m.declaration.stages())
    if (std::find(use.writes.begin(), use.writes.end(), field) != use.writes.end()) return true;
  return false;
}

// A module block that passed validation, waiting to be built.
struct PendingModule {
  const DeckBlock* block;
  const ModuleEntry* entry;
  Params params;
};

// The modules of `category` that implement the interface T; one that does not is an error.
template <class T>
std::vector<const T*> modules_implementing(const std::vector<ModuleInstance>& modules, const std::string& category,
                                           const char* interface, Diagnostics& diag) {
  std::vector<const T*> found;
  for (const auto& m : modules) {
    if (m.category != category) continue;
    if (auto* t = dynamic_cast<const T*>(m.module.get()))
      found.push_back(t);
    else
      diag.error(SourceLocation{}, m.label() + " does not implement " + interface);
  }
  return found;
}

// What a [Refinement] or [Coarsening] block must contain, and how to tell the user it does not.
struct AdaptivityParts {
  const char* block;            ///< "Refinement"
  const char* acted;            ///< what the criteria make happen: "refined"
  const char* criteria_example;  ///< a [Criteria] block to suggest
  const char* part;             ///< the one module that says how: "Pattern", "Strategy"
  const char* part_question;    ///< why that module is needed
  const char* part_example;
  const char* kernel_use;       ///< what the kernel is needed for
};

constexpr AdaptivityParts kRefinementParts{
    "Refinement", "refined", "add: [Criteria] [stress] type = von_mises threshold = 300 MPa [] []", "Pattern",
    "where would the children go?", "add: [Pattern] type = cubical dispersion = 0.5 smoothing_length_ratio = 0.85 []",
    "the children's density"};
constexpr AdaptivityParts kCoarseningParts{
    "Coarsening", "merged", "add: [Criteria] [calm] type = von_mises_below threshold = 30 MPa [] []", "Strategy",
    "which particles would merge?", "add: [Strategy] type = family []", "the merged smoothing length"};

void require_adaptivity_parts(const AdaptivityParts& a, const SourceLocation& where, bool has_criteria, bool has_part,
                              bool has_kernel, Diagnostics& diag) {
  const std::string block = std::string("[") + a.block + "]";
  if (!has_criteria)
    diag.error(where, block + " has no criteria, so nothing would ever be " + a.acted)
        .notes.push_back(a.criteria_example);
  if (!has_part)
    diag.error(where, block + " has no [" + a.part + "]: " + a.part_question).notes.push_back(a.part_example);
  if (!has_kernel) diag.error(where, block + " needs a [Kernel] for " + a.kernel_use);
}

}  // namespace

// The state of one build, phase by phase.
class PlanBuilder {
 public:
  PlanBuilder(const Deck& deck, Registry& registry, ModuleLoader& loader)
      : deck_(deck),
        registry_(registry),
        loader_(loader),
        plan_(std::make_unique<Plan>()),
        whole_deck_{std::make_shared<SourceFile>(SourceFile{deck.main_file.string(), ""}), 0, 0} {}

  std::unique_ptr<Plan> build() {
    read_framework_blocks();
    find_module_blocks();
    load_libraries();
    validate_module_blocks();
    stop_on_errors();
    build_modules();
    check_material_needs();
    stop_on_errors();
    wire_sph_scheme();
    stop_on_errors();
    wire_adaptivity();
    stop_on_errors();
    schedule();
    return std::move(plan_);
  }

 private:
  void stop_on_errors() const {
    if (diag_.has_errors()) throw InputError(diag_);
  }
  const Params& keep(Params p) { return plan_->block_params_.emplace_back(std::move(p)); }

  // [Problem] (first: the dimension shapes every vector parameter), [Plugins], [SPH],
  // [Refinement], [Coarsening] and the [Materials/*] blocks.
  void read_framework_blocks() {
    plan_->variables = DeckVariables::from_deck(deck_.root, diag_);
    read_problem();
    ctx_.variables = &plan_->variables;
    ctx_.dimension = plan_->settings.dimension;
    read_plugin_paths();
    const DeckBlock no_block;
    const DeckBlock* sph_block = deck_.root.child("SPH");
    sph_ = &keep(validate(sph_block ? *sph_block : no_block, sph_schema(), ctx_, diag_));
    if (sph_block) reject_sub_blocks(*sph_block, diag_);
    plan_->neighbour_skin = sph_->has("neighbour_skin") ? sph_->real("neighbour_skin") : 0.1;
    plan_->neighbour_patch = sph_->has("neighbour_patch") ? sph_->boolean("neighbour_patch") : true;
    if ((refinement_block_ = deck_.root.child("Refinement")))
      refinement_ = &keep(validate(*refinement_block_, refinement_schema(), ctx_, diag_));
    if ((coarsening_block_ = deck_.root.child("Coarsening")))
      coarsening_ = &keep(validate(*coarsening_block_, coarsening_schema(), ctx_, diag_));
    // Materials: their constants are shared by the models inside them.
    if (const DeckBlock* mats = deck_.root.child("Materials")) {
      for (const auto& m : mats->children) {
        const Params& mp = keep(validate(m, framework_schema("Material"), ctx_, diag_));
        materials_[m.path] = &mp;
        material_groups_.push_back({m.name, mp.has("groups") ? mp.names("groups") : std::vector<std::string>{}});
      }
    }
  }

  void read_problem() {
    ProblemSettings& s = plan_->settings;
    s.deck_directory = fs::path(deck_.main_file).parent_path();
    const DeckBlock* problem = deck_.root.child("Problem");
    if (!problem) {
      diag_.error(whole_deck_, "the deck has no [Problem] block").notes.push_back("add: [Problem] dimension = 2 end_time = 1 ms []");
      return;
    }
    ValidationContext ctx{&plan_->variables, 3};
    Params p = validate(*problem, framework_schema("Problem"), ctx, diag_);
    reject_sub_blocks(*problem, diag_);
    if (p.has("dimension")) s.dimension = static_cast<int>(p.integer("dimension"));
    if (p.has("end_time")) s.end_time = p.real("end_time");
    if (p.has("max_steps")) s.max_steps = p.integer("max_steps");
    if (p.has("speed_limit")) s.speed_limit = p.real("speed_limit");
    s.name = p.has("name") ? p.string("name") : fs::path(deck_.main_file).stem().string();
    s.output_directory = p.has("output_directory") ? fs::path(p.string("output_directory")) : fs::path(s.name + "-output");
  }

  void read_plugin_paths() {
    const DeckBlock* plugins = deck_.root.child("Plugins");
    if (!plugins) return;
    Params p = validate(*plugins, framework_schema("Plugins"), ctx_, diag_);
    reject_sub_blocks(*plugins, diag_);
    if (!p.has("paths")) return;
    for (const auto& path : p.names("paths")) {
      fs::path full = fs::path(path).is_absolute() ? fs::path(path) : plan_->settings.deck_directory / path;
      std::error_code ec;
      if (!fs::exists(full, ec)) {
        diag_.error(p.where("paths"), "[Plugins] 'paths': '" + full.string() + "' does not exist");
        continue;
      }
      loader_.add_path(full);
    }
  }

  // Every module block of the deck, except those switched off: 'enable = false' leaves a block
  // out of the run, so one deck can switch a clamp or an output on and off with a variable.
  void find_module_blocks() {
    collect_module_blocks(deck_.root, blocks_, diag_);
    auto disabled = [&](const ModuleBlock& mb) {
      const DeckEntry* e = mb.block->find("enable");
      if (!e) return false;
      try {
        return !parse_bool(expand_references(e->value, plan_->variables));
      } catch (const ValueError& x) {
        diag_.error(e->value_location, "[" + mb.block->path + "] 'enable': " + x.what());
        return true;
      }
    };
    blocks_.erase(std::remove_if(blocks_.begin(), blocks_.end(), disabled), blocks_.end());
  }

  // Loads only the libraries providing the names this deck uses; a name nobody provides is
  // reported by validate_module_blocks(), where its block is known, with the names that exist.
  void load_libraries() {
    std::set<ModuleName> wanted;
    for (const auto& mb : blocks_)
      if (const DeckEntry* t = mb.block->find("type")) wanted.insert({mb.category, expand_references(t->value, plan_->variables)});
    try {
      loader_.load_providers(wanted);
      available_ = loader_.available();
    } catch (const InputError& e) {
      diag_.append(e.diagnostics());
      stop_on_errors();
    }
  }

  std::vector<std::string> available_names(const std::string& category) const {
    std::vector<std::string> names;
    for (const auto& [n, file] : available_)
      if (n.first == category) names.push_back(n.second);
    return names;
  }

  // Each module block against its module's schema; then the blocks every run needs.
  void validate_module_blocks() {
    for (const auto& mb : blocks_) validate_module_block(mb);
    for (const auto& [block, category] : {std::pair<const char*, const char*>{"Geometry", "geometry"},
                                          std::pair<const char*, const char*>{"Integrator", "integrator"}}) {
      bool present = std::any_of(blocks_.begin(), blocks_.end(), [&](const ModuleBlock& mb) { return mb.category == category; });
      if (present) continue;
      std::vector<std::string> names = available_names(category);
      diag_.error(whole_deck_, std::string("the deck has no [") + block + "] block")
          .notes.push_back(std::string(category) + " modules: " + (names.empty() ? "(none available)" : join(names)));
    }
  }

  void validate_module_block(const ModuleBlock& mb) {
    const DeckBlock& b = *mb.block;
    reject_sub_blocks(b, diag_);
    const DeckEntry* t = b.find("type");
    if (!t) {
      std::vector<std::string> names = available_names(mb.category);
      diag_.error(b.location, "[" + b.path + "] needs 'type = ...' naming a " + mb.category + " module")
          .notes.push_back(names.empty() ? "no " + mb.category + " module is available"
                                         : mb.category + " modules: " + join(names));
      return;
    }
    std::string type = expand_references(t->value, plan_->variables);
    const ModuleEntry* entry = registry_.find(mb.category, type);
    if (!entry) {
      std::vector<std::string> names = available_names(mb.category);
      auto& d = diag_.error(t->value_location, "[" + b.path + "] there is no " + mb.category + " module '" + type + "'");
      d.notes.push_back(names.empty() ? "no " + mb.category + " module is available on the module path"
                                      : suggestion_note(type, names, mb.category + " modules"));
      // A module of that name in another category is a likely slip.
      for (const auto& [n, file] : available_)
        if (n.second == type && n.first != mb.category)
          d.notes.push_back("'" + type + "' is " + with_article(n.first) + " module (in " + fs::path(file).filename().string() +
                            "); it belongs in " + with_article(n.first) + " block");
      return;
    }
    pending_.push_back({&b, entry, validate(b, entry->schema, ctx_, diag_, {"type", "enable"})});
  }

  // Constructs each module (a constructor may still refuse a combination of values) and takes
  // its declaration; geometry first, then conditions, then the rest in deck order.
  void build_modules() {
    for (auto& pe : pending_) {
      ModuleInstance mi;
      mi.block_path = pe.block->path;
      mi.category = pe.entry->schema.category;
      mi.type = pe.entry->schema.name;
      mi.params = std::move(pe.params);
      try {
        const auto material = material_of(pe.block->path);
        mi.module = registry_.create(*pe.entry, ModuleArgs{mi.params, pe.block->path, pe.block->name, plan_->settings.dimension,
                                                           material == materials_.end() ? nullptr : material->second});
        mi.module->declare(mi.declaration);
      } catch (const InputError& e) {
        diag_.append(e.diagnostics());
        continue;
      } catch (const std::exception& e) {
        diag_.error(pe.block->location, "[" + pe.block->path + "] " + mi.label() + ": " + e.what());
        continue;
      }
      plan_->modules.push_back(std::move(mi));
    }
    std::stable_sort(plan_->modules.begin(), plan_->modules.end(), [](const ModuleInstance& a, const ModuleInstance& b) {
      return category_order(a.category) < category_order(b.category);
    });
  }

  // What a material's models need of each other (ModuleDeclaration::needs_from_material): a field
  // some model of the same [Materials/<name>] block writes. The field may exist for another
  // material, so the scheduler's check that it is written somewhere is not enough; a field no
  // module writes at all is left to that check, so the mistake is reported once.
  void check_material_needs() {
    for (const auto& m : plan_->modules) {
      for (const auto& need : m.declaration.material_needs()) {
        const auto& ms = plan_->modules;
        if (std::none_of(ms.begin(), ms.end(), [&](const auto& o) { return writes_field(o, need.field); })) continue;
        const auto material = material_of(m.block_path);
        if (material == materials_.end()) continue;
        const std::string& path = material->first;
        std::vector<std::string> models;
        bool written = false;
        for (const auto& other : plan_->modules) {
          if (other.block_path.rfind(path + "/", 0) != 0 || &other == &m) continue;
          models.push_back(other.category + "/" + other.type + " [" + other.block_path + "]");
          written = written || writes_field(other, need.field);
        }
        if (written) continue;
        auto& d = diag_.error(m.params.location, "[" + m.block_path + "] " + m.category + "/" + m.type + ": " + need.why +
                                              ", but no model of [" + path + "] writes '" + need.field + "'");
        d.notes.push_back(models.empty() ? "[" + path + "] has no other model"
                                         : "the models of [" + path + "]: " + join(models));
        d.notes.push_back(need.fix);
      }
    }
  }

  // The kernel, and for decks with materials the SPH scheme: neighbour search, continuity and
  // momentum. Only the neighbour search serves decks whose modules merely use neighbours.
  void wire_sph_scheme() {
    bool writes_stress = false, needs_neighbours = !material_groups_.empty();
    for (auto& m : plan_->modules) {
      writes_stress = writes_stress || writes_field(m, "stress");
      needs_neighbours = needs_neighbours || m.declaration.needs_neighbours();
      if (m.category == "kernel") {
        plan_->kernel = dynamic_cast<const KernelModule*>(m.module.get());
        if (!plan_->kernel)
          diag_.error(SourceLocation{}, m.label() + " does not implement the kernel interface (adaptsph::KernelModule)");
        kernel_name_ = m.type;
      }
    }
    if (needs_neighbours && !deck_.root.child("Kernel"))
      diag_.error(whole_deck_, "the deck has no [Kernel] block, but its SPH particles need one")
          .notes.push_back("add: [Kernel] type = gaussian []");
    // Adaptivity keeps the neighbour list in step with the particles it adds and removes.
    if (needs_neighbours || refinement_ || coarsening_) add_framework_module(make_neighbour_search(*sph_), "framework/neighbour_search");
    if (!material_groups_.empty()) {
      const auto sums = make_pair_sums();
      add_framework_module(make_continuity(material_groups_, *sph_, writes_stress, sums), "framework/continuity [SPH]");
      add_framework_module(make_momentum(*sph_, writes_stress, sums), "framework/momentum [SPH]");
    }
  }

  // Refinement and coarsening: each driver asks the deck's criteria and splits with its pattern,
  // or merges the sets its strategy chooses.
  void wire_adaptivity() {
    const auto& ms = plan_->modules;
    if (refinement_) {
      auto criteria = modules_implementing<RefinementCriterion>(ms, "refinement_criterion", "adaptsph::RefinementCriterion", diag_);
      auto patterns = modules_implementing<RefinementPatternModule>(ms, "refinement_pattern", "adaptsph::RefinementPatternModule", diag_);
      require_adaptivity_parts(kRefinementParts, refinement_block_->location, !criteria.empty(), !patterns.empty(),
                               plan_->kernel != nullptr, diag_);
      if (!diag_.has_errors()) {
        try {
          add_framework_module(make_refinement(*refinement_, std::move(criteria), *patterns.front(), *plan_->kernel,
                                               kernel_name_, plan_->settings.dimension),
                               "framework/refinement [Refinement]");
        } catch (const InputError& e) {
          diag_.append(e.diagnostics());
        }
      }
    }
    if (coarsening_) {
      auto criteria = modules_implementing<CoarseningCriterion>(ms, "coarsening_criterion", "adaptsph::CoarseningCriterion", diag_);
      auto strategies = modules_implementing<CoarseningStrategy>(ms, "coarsening_strategy", "adaptsph::CoarseningStrategy", diag_);
      require_adaptivity_parts(kCoarseningParts, coarsening_block_->location, !criteria.empty(), !strategies.empty(),
                               plan_->kernel != nullptr, diag_);
      if (!diag_.has_errors())
        add_framework_module(make_coarsening(*coarsening_, std::move(criteria), *strategies.front()),
                             "framework/coarsening [Coarsening]");
    }
  }

  // The framework's own modules run after the deck's modules of the same stage.
  void add_framework_module(std::unique_ptr<Module> m, const char* label) {
    framework_labels_.push_back(label);
    plan_->framework_modules.push_back(std::move(m));
  }

  // Hands every module to the scheduler, which checks that each field read is provided.
  void schedule() {
    for (auto& m : plan_->modules) plan_->scheduler.add(*m.module, m.declaration, m.label());
    for (std::size_t k = 0; k < plan_->framework_modules.size(); ++k) {
      ModuleDeclaration d;
      plan_->framework_modules[k]->declare(d);
      plan_->scheduler.add(*plan_->framework_modules[k], d, framework_labels_[k]);
    }
    Diagnostics fields = plan_->scheduler.check_fields({"position", "velocity", "mass", "h"});
    if (fields.has_errors()) throw InputError(fields);
  }

  // The [Materials/<name>] block a module block sits in, or materials_.end().
  std::map<std::string, const Params*>::const_iterator material_of(const std::string& block_path) const {
    return std::find_if(materials_.begin(), materials_.end(),
                        [&](const auto& entry) { return block_path.rfind(entry.first + "/", 0) == 0; });
  }

  const Deck& deck_;
  Registry& registry_;
  ModuleLoader& loader_;
  std::unique_ptr<Plan> plan_;
  Diagnostics diag_;
  const SourceLocation whole_deck_;  ///< where errors about the deck as a whole point: its file, no line
  ValidationContext ctx_{nullptr, 3};
  const Params* sph_ = nullptr;
  const DeckBlock* refinement_block_ = nullptr;
  const DeckBlock* coarsening_block_ = nullptr;
  const Params* refinement_ = nullptr;
  const Params* coarsening_ = nullptr;
  std::map<std::string, const Params*> materials_;
  std::vector<MaterialGroups> material_groups_;
  std::vector<ModuleBlock> blocks_;
  std::map<ModuleName, std::string> available_;
  std::vector<PendingModule> pending_;
  std::string kernel_name_;
  std::vector<std::string> framework_labels_;
};

std::unique_ptr<Plan> Plan::build(const Deck& deck, Registry& registry, ModuleLoader& loader) {
  return PlanBuilder(deck, registry, loader).build();
}

}  // namespace adaptsph
