#include <adaptsph/module.hpp>

#include <stdexcept>

namespace adaptsph {

Module::~Module() = default;

const char* to_string(Stage s) { return kStages[static_cast<std::size_t>(s)].name; }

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
