#include <adaptsph/bodies.hpp>

#include <stdexcept>

namespace adaptsph {

BodyRegistry::BodyRegistry() = default;
BodyRegistry::~BodyRegistry() = default;

Body& BodyRegistry::add(const std::string& name) {
  if (find(name)) throw std::logic_error("body '" + name + "' registered twice");
  Body& b = bodies_.emplace_back();
  b.name = name;
  return b;
}

Body* BodyRegistry::find(const std::string& name) {
  for (auto& b : bodies_)
    if (b.name == name) return &b;
  return nullptr;
}

const Body* BodyRegistry::find(const std::string& name) const {
  for (const auto& b : bodies_)
    if (b.name == name) return &b;
  return nullptr;
}

std::vector<std::string> BodyRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& b : bodies_) out.push_back(b.name);
  return out;
}

}  // namespace adaptsph
