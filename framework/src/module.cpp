#include <adaptsph/module.hpp>

#include <stdexcept>

namespace adaptsph {

Module::~Module() = default;

const char* to_string(Stage s) {
  switch (s) {
    case Stage::predict: return "predict";
    case Stage::neighbour_search: return "neighbour_search";
    case Stage::density: return "density";
    case Stage::equation_of_state: return "equation_of_state";
    case Stage::strength: return "strength";
    case Stage::damage: return "damage";
    case Stage::acceleration: return "acceleration";
    case Stage::contact: return "contact";
    case Stage::integration: return "integration";
    case Stage::refinement: return "refinement";
    case Stage::coarsening: return "coarsening";
    case Stage::diagnostics: return "diagnostics";
    case Stage::output: return "output";
  }
  return "?";
}

ModuleDeclaration& ModuleDeclaration::initialises(std::vector<std::string> f) {
  initialised_.insert(initialised_.end(), f.begin(), f.end());
  return *this;
}
ModuleDeclaration& ModuleDeclaration::runs_at(Stage s) {
  stages_.push_back({s, {}, {}});
  return *this;
}
ModuleDeclaration& ModuleDeclaration::reads(std::vector<std::string> f) {
  if (stages_.empty()) throw std::logic_error("ModuleDeclaration: reads() before runs_at()");
  auto& r = stages_.back().reads;
  r.insert(r.end(), f.begin(), f.end());
  return *this;
}
ModuleDeclaration& ModuleDeclaration::writes(std::vector<std::string> f) {
  if (stages_.empty()) throw std::logic_error("ModuleDeclaration: writes() before runs_at()");
  auto& w = stages_.back().writes;
  w.insert(w.end(), f.begin(), f.end());
  return *this;
}
ModuleDeclaration& ModuleDeclaration::defines(FieldSpec spec) {
  defined_.push_back(std::move(spec));
  return *this;
}

}  // namespace adaptsph
