#include <adaptsph/particles.hpp>
#include <adaptsph/parallel.hpp>

#include <atomic>
#include <algorithm>
#include <stdexcept>

namespace adaptsph {

const std::vector<FieldSpec>& standard_fields() {
  static const std::vector<FieldSpec> fields = {
      {"position", FieldKind::vector, "particle position (m)"},
      {"velocity", FieldKind::vector, "particle velocity (m/s)"},
      {"acceleration", FieldKind::vector, "acceleration summed over all forces (m/s^2)", true},
      {"mass", FieldKind::scalar, "particle mass (kg)"},
      {"h", FieldKind::scalar, "smoothing length (m)"},
      {"density", FieldKind::scalar, "mass density (kg/m^3)"},
      {"density_rate", FieldKind::scalar, "rate of density from the continuity equation (kg/m^3/s)", true},
      {"pressure", FieldKind::scalar, "pressure (Pa)"},
      {"sound_speed", FieldKind::scalar, "speed of sound (m/s), from the equation of state"},
      {"velocity_gradient", FieldKind::tensor, "SPH velocity gradient dv_a/dx_b (1/s)"},
      {"stress", FieldKind::tensor, "deviatoric Cauchy stress (Pa)"},
      {"von_mises", FieldKind::scalar, "von Mises equivalent stress (Pa)"},
      {"plastic_strain", FieldKind::scalar, "equivalent plastic strain (1)"},
      {"internal_energy", FieldKind::scalar, "specific internal energy: the stress power sigma:L / rho and the heat of artificial viscosity (J/kg)"},
      {"damage", FieldKind::scalar, "damage variable D in [0, 1]"},
      {"temperature", FieldKind::scalar, "temperature (K)"},
      {"imposed", FieldKind::scalar, "1 where a condition imposes the motion (fixed, prescribed): never adapted"},
      {"refined_at_step", FieldKind::scalar, "the step at which refinement created the particle (level > 0)"},
  };
  return fields;
}

const FieldSpec* find_standard_field(const std::string& name) {
  for (const auto& f : standard_fields())
    if (f.name == name) return &f;
  return nullptr;
}

Particles::Particles(int dimension) : dimension_(dimension) {
  if (dimension != 2 && dimension != 3) throw std::invalid_argument("particles are 2D or 3D");
  for (const char* core : {"position", "velocity", "mass", "h"}) add_field(*find_standard_field(core));
}

FieldArray& Particles::add_field(const FieldSpec& spec) {
  auto it = fields_.find(spec.name);
  if (it != fields_.end()) return it->second;
  FieldArray f;
  f.spec = spec;
  f.components = spec.kind == FieldKind::scalar ? 1 : spec.kind == FieldKind::vector ? dimension_ : dimension_ * dimension_;
  f.data.assign(size() * f.components, 0.0);
  return fields_.emplace(spec.name, std::move(f)).first->second;
}

FieldArray& Particles::field(const std::string& name) {
  auto it = fields_.find(name);
  if (it == fields_.end()) throw std::logic_error("particle field '" + name + "' was never declared by a module");
  return it->second;
}

const FieldArray& Particles::field(const std::string& name) const {
  return const_cast<Particles*>(this)->field(name);
}

std::vector<std::string> Particles::field_names() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : fields_) out.push_back(name);
  return out;
}

std::array<double, 3> Particles::point(std::size_t i) const {
  return point_at(field("position").data.data(), dimension_, i);
}

std::uint64_t Particles::new_revision() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

std::size_t Particles::append(std::size_t n) {
  touch();
  std::size_t first = size();
  for (std::size_t i = 0; i < n; ++i) {
    id.push_back(next_id_);
    origin.push_back(next_id_);
    ++next_id_;
  }
  level.resize(first + n, 0);
  group.resize(first + n, 0);
  for (auto& [name, f] : fields_) f.data.resize((first + n) * f.components, 0.0);
  return first;
}

void Particles::restore(std::size_t n, std::int64_t next, std::vector<std::string> groups) {
  touch();
  id.assign(n, 0);
  origin.assign(n, 0);
  level.assign(n, 0);
  group.assign(n, 0);
  for (auto& [name, f] : fields_) f.data.assign(n * f.components, 0.0);
  retired.clear();
  next_id_ = next;
  group_names_ = std::move(groups);
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  origin.reserve(n);
  level.reserve(n);
  group.reserve(n);
  for (auto& [name, f] : fields_) f.data.reserve(n * f.components);
}

namespace {
constexpr std::size_t kComponentsAtOnce = 3;  // a vector field's
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  if (order.size() != size()) throw std::logic_error("Particles::permute: one index per particle is needed");
  touch();
  // Each array through a copy of at most three components at a time: a copy of a whole tensor field
  // (72 bytes per particle in 3D) was a reordering's memory peak. (In place, cycle by cycle, made
  // the 2D adaptive band's refinement and coarsening 1.8 times as long: each step of a cycle
  // waits for the load of the last.)
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  std::vector<double> doubles;
  std::vector<std::int64_t> integers;
  doubles.reserve(order.size() * kComponentsAtOnce);  // one allocation for all fields
  integers.reserve(order.size());
  auto gather = [&]<std::size_t kCount>(auto& v, std::size_t width, std::size_t first, auto& part) {
    part.resize(order.size() * kCount);
#pragma omp parallel for if (order.size() >= kMinParallelLoop)
    for (std::int64_t k = 0; k < n; ++k)
      for (std::size_t c = 0; c < kCount; ++c) part[k * kCount + c] = v[k * width + first + c];
#pragma omp parallel for if (order.size() >= kMinParallelLoop)
    for (std::int64_t k = 0; k < n; ++k)
      for (std::size_t c = 0; c < kCount; ++c) v[k * width + first + c] = part[order[k] * kCount + c];
  };
  auto apply = [&](auto& v, std::size_t width, auto& part) {
    for (std::size_t first = 0; first < width; first += kComponentsAtOnce) {
      const std::size_t count = std::min(kComponentsAtOnce, width - first);
      if (count == 1)
        gather.template operator()<1>(v, width, first, part);
      else if (count == 2)
        gather.template operator()<2>(v, width, first, part);
      else
        gather.template operator()<3>(v, width, first, part);
    }
  };
  apply(id, 1, integers);
  apply(origin, 1, integers);
  apply(level, 1, integers);
  apply(group, 1, integers);
  for (auto& [name, f] : fields_) apply(f.data, static_cast<std::size_t>(f.components), doubles);
}

void Particles::remove(const std::vector<char>& flags) {
  if (flags.size() != size()) throw std::logic_error("Particles::remove: one flag per particle is needed");
  touch();
  // One pass per array (not per particle over all arrays): each is streamed once.
  std::vector<std::size_t> keep;
  keep.reserve(size());
  for (std::size_t i = 0; i < size(); ++i)
    if (!flags[i]) keep.push_back(i);
  auto compact = [&](auto& v, std::size_t width) {
    for (std::size_t out = 0; out < keep.size(); ++out)
      if (keep[out] != out)
        for (std::size_t c = 0; c < width; ++c) v[out * width + c] = v[keep[out] * width + c];
    v.resize(keep.size() * width);
  };
  compact(id, 1);
  compact(origin, 1);
  compact(level, 1);
  compact(group, 1);
  for (auto& [name, f] : fields_) compact(f.data, static_cast<std::size_t>(f.components));
}

int Particles::group_index(const std::string& name) {
  int g = find_group(name);
  if (g >= 0) return g;
  group_names_.push_back(name);
  return static_cast<int>(group_names_.size()) - 1;
}

int Particles::find_group(const std::string& name) const {
  for (std::size_t i = 0; i < group_names_.size(); ++i)
    if (group_names_[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

int axis_index(char c, int dimension) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' && dimension == 3 ? 2 : -1; }

// "velocity_x" -> {"velocity", "x"}; a suffix of one or two axis letters, else no split.
std::pair<std::string, std::string> split_axes(const std::string& name, int dimension) {
  std::size_t u = name.rfind('_');
  if (u == std::string::npos || u == 0) return {name, ""};
  std::string axes = name.substr(u + 1);
  if (axes.empty() || axes.size() > 2) return {name, ""};
  for (char c : axes)
    if (axis_index(c, dimension) < 0) return {name, ""};
  return {name.substr(0, u), axes};
}

}  // namespace

std::string component_field(const std::string& name, int dimension) { return split_axes(name, dimension).first; }

FieldComponent find_component(const Particles& p, const std::string& name) {
  if (p.has_field(name)) {
    if (p.field(name).components != 1)
      throw std::invalid_argument("'" + name + "' has several components; name one, e.g. " + name + "_x");
    return {name, 0};
  }
  const int D = p.dimension();
  auto [base, axes] = split_axes(name, D);
  if (!axes.empty() && p.has_field(base)) {
    const FieldKind kind = p.field(base).spec.kind;
    if (kind == FieldKind::vector && axes.size() == 1) return {base, axis_index(axes[0], D)};
    if (kind == FieldKind::tensor && axes.size() == 2) return {base, axis_index(axes[0], D) * D + axis_index(axes[1], D)};
  }
  throw std::invalid_argument("this scene has no particle field or component '" + name + "'");
}

}  // namespace adaptsph
