#pragma once
// A deck built into a Plan, with test-only modules registered beside the built-in ones, and a
// Simulation set up the way `adaptsph run` sets it up: for tests that drive single stages of the
// real modules, or run the whole plan with an observer.
#include <adaptsph/deck.hpp>
#include <adaptsph/module_loader.hpp>
#include <adaptsph/setup.hpp>
#include <adaptsph/simulation.hpp>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptsph::testing {

/// An output-category module that calls `hook` at the stages it was given (deck: `[Outputs/x]
/// type = test_hook stage = refinement`): a test's way to change the state inside a real run.
class Hook : public Module {
 public:
  inline static std::function<void(Stage, Simulation&)> hook;
  explicit Hook(const ModuleArgs& a) : stage_(a.params.string("stage")) {}
  void declare(ModuleDeclaration& d) override {
    for (const StageInfo& s : kStages)
      if (stage_ == s.name) {
        d.runs_at(s.stage);
        d.updates<Vector>("position");  // what a hook may touch; it reaches the fields by name
      }
  }
  void run(Stage s, Simulation& sim) override {
    if (hook) hook(s, sim);
  }

 private:
  std::string stage_;
};

class Session {
 public:
  /// Builds the plan; `extra` registers test-only modules (test_hook is always there).
  explicit Session(const std::string& deck_text, Registrar extra = {}) {
    {
      Schema s("output", "test_hook", "calls Hook::hook at one stage");
      s.string("stage", "the stage to run at").optional("refinement");
      extra.add<Hook>(std::move(s));
    }
    registry_.add("(test)", nullptr, std::move(extra));
    plan_ = Plan::build(parse_deck_text(deck_text, "session.deck"), registry_, loader_);
    static int count = 0;
    plan_->settings.output_directory = std::filesystem::temp_directory_path() /
                                       ("adaptsph-session-" + std::to_string(::getpid()) + "-" + std::to_string(++count));
  }
  ~Session() {
    Hook::hook = nullptr;
    sim_.reset();
    std::error_code ec;
    std::filesystem::remove_all(plan_->settings.output_directory, ec);
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  Plan& plan() { return *plan_; }

  /// The state before the first step of `adaptsph run`: fields, kernel, neighbour list, every
  /// module set up. For tests that then run single stages (stage()).
  Simulation& setup() {
    sim_ = std::make_unique<Simulation>(plan_->settings, plan_->variables);
    sim_->set_log(log_);
    for (const auto& spec : plan_->scheduler.fields()) sim_->particles.add_field(spec);
    std::filesystem::create_directories(sim_->output_directory());
    if (plan_->kernel) {
      sim_->set_kernel(std::make_shared<Kernel>(*plan_->kernel, sim_->dimension()));
      sim_->neighbours = NeighbourList({plan_->kernel->support(), plan_->neighbour_skin});
    }
    for (auto& m : plan_->modules) m.module->setup(*sim_);
    for (auto& m : plan_->framework_modules) m->setup(*sim_);
    sim_->neighbours.update(sim_->particles);
    return *sim_;
  }
  void stage(Stage s) { plan_->scheduler.run_stage(s, *sim_); }

  /// The deck's module of a category (the first), e.g. "damage".
  Module& module(const std::string& category) {
    for (auto& m : plan_->modules)
      if (m.category == category) return *m.module;
    throw std::logic_error("the deck has no module of category " + category);
  }

  /// The whole run, as `adaptsph run` does it.
  RunSummary run(const StageObserver& observer = {}) { return adaptsph::run(*plan_, log_, observer); }
  std::string log() const { return log_.str(); }

 private:
  Registry registry_;
  ModuleLoader loader_{registry_};
  std::unique_ptr<Plan> plan_;
  std::unique_ptr<Simulation> sim_;
  std::ostringstream log_;
};

}  // namespace adaptsph::testing
