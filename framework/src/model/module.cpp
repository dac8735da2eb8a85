#include <adaptsph/module.hpp>

#include <stdexcept>

namespace adaptsph {

Module::~Module() = default;

const char* to_string(Stage s) { return kStages[static_cast<std::size_t>(s)].name; }

ModuleDeclaration& ModuleDeclaration::runs_at(Stage s) {
  stages_.push_back({s, {}, {}});
  return *this;
}

void ModuleDeclaration::use(const std::string& field, std::optional<FieldKind> kind, Use how) {
  if (how == Use::initialise) {
    initialised_.push_back(field);
  } else if (stages_.empty()) {
    if (how != Use::read)
      throw std::logic_error("ModuleDeclaration: '" + field + "' written before runs_at(): at which stage?");
    reads_when_called_.push_back(field);
  } else {
    auto& use = stages_.back();
    if (how != Use::write) use.reads.push_back(field);
    if (how != Use::read) use.writes.push_back(field);
  }
  if (kind) typed_.push_back({field, *kind, false});
}

ModuleDeclaration& ModuleDeclaration::initialises(std::vector<std::string>) {
  throw std::logic_error("ModuleDeclaration::initialises(names) is module ABI 1");
}
ModuleDeclaration& ModuleDeclaration::reads(std::vector<std::string>) {
  throw std::logic_error("ModuleDeclaration::reads(names) is module ABI 1");
}
ModuleDeclaration& ModuleDeclaration::writes(std::vector<std::string>) {
  throw std::logic_error("ModuleDeclaration::writes(names) is module ABI 1");
}

ModuleDeclaration& ModuleDeclaration::defines(FieldSpec spec) {
  defined_.push_back(std::move(spec));
  return *this;
}

void FieldHandle::resolve(const Particles& p) const {
  if (name_.empty()) throw std::logic_error("a field handle that no ModuleDeclaration made was used");
  if (if_present_ && !p.has_field(name_)) {
    // Not cached: a field may still be added, and add_field does not change the revision.
    particles_ = nullptr;
    field_ = nullptr;
    return;
  }
  // Only writers hand out mutable values, and only from a mutable Particles.
  field_ = const_cast<FieldArray*>(&p.field(name_));
  particles_ = &p;
  revision_ = p.revision();
}

}  // namespace adaptsph
