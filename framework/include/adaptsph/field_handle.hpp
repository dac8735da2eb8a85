#pragma once
// Typed handles to particle fields. A module gets each handle from its declaration
// (`rho_ = d.reads<Scalar>("density")` in declare()), so the fields it touches are the ones it
// declared; the scheduler checks the kinds once at start-up. At run time `rho_.in(particles)` gives
// the field's values without looking the name up, and stays right when particles are appended or
// removed and when the module runs on another Particles object.
#include <adaptsph/particles.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace adaptsph {

/// Field kinds as types: one value per particle, D values, D x D values (row-major).
struct Scalar {
  static constexpr FieldKind kind = FieldKind::scalar;
};
struct Vector {
  static constexpr FieldKind kind = FieldKind::vector;
};
struct Tensor {
  static constexpr FieldKind kind = FieldKind::tensor;
};
/// A field the deck names (a criterion's `field = velocity_x`), whose kind only the deck decides:
/// read-only and not kind-checked.
struct AnyKind {};

template <class Kind>
constexpr std::optional<FieldKind> kind_of() {
  if constexpr (requires { Kind::kind; })
    return Kind::kind;
  else
    return std::nullopt;
}

class ModuleDeclaration;

/// What the handles share: the field's name and the field found for the particles last asked for.
/// Not for use from several threads at once: take the pointer before a parallel loop.
class ADAPTSPH_API FieldHandle {
 public:
  const std::string& name() const { return name_; }
  /// False for a handle no declaration made (a field the module does not use in this deck).
  bool declared() const { return !name_.empty(); }
  /// Values per particle in `p` (1, D or D x D); 0 when a reads_if_present field is absent.
  int components(const Particles& p) const {
    const FieldArray* f = find(p);
    return f ? f->components : 0;
  }

 protected:
  FieldHandle() = default;
  FieldHandle(std::string name, bool if_present) : name_(std::move(name)), if_present_(if_present) {}

  // The map node of a field never moves, but its data does (append, remove, reserve), so the
  // node is cached and the data pointer read at each access. The revision is unique to one
  // Particles object's state, so together with the address it tells a new object at an old one's
  // address apart.
  FieldArray* find(const Particles& p) const {
    if (&p != particles_ || p.revision() != revision_) resolve(p);
    return field_;
  }

 private:
  void resolve(const Particles& p) const;

  std::string name_;
  bool if_present_ = false;
  mutable const Particles* particles_ = nullptr;
  mutable std::uint64_t revision_ = 0;
  mutable FieldArray* field_ = nullptr;
};

/// A field the module reads: const values.
template <class Kind>
class FieldReader : public FieldHandle {
 public:
  FieldReader() = default;
  /// The values in `p`, components() per particle, contiguous; nullptr when a reads_if_present
  /// field is absent.
  const double* in(const Particles& p) const {
    const FieldArray* f = find(p);
    return f ? f->data.data() : nullptr;
  }

 private:
  friend class ModuleDeclaration;
  FieldReader(std::string name, bool if_present) : FieldHandle(std::move(name), if_present) {}
};

/// A field the module writes (or initialises, or updates): mutable values.
template <class Kind>
class FieldWriter : public FieldHandle {
  static_assert(kind_of<Kind>().has_value(), "a module writes a field of a known kind: Scalar, Vector or Tensor");

 public:
  FieldWriter() = default;
  double* in(Particles& p) const { return find(p)->data.data(); }
  /// Reading what the module writes, where it only has const particles (stable_time_step).
  const double* in(const Particles& p) const { return find(p)->data.data(); }

 private:
  friend class ModuleDeclaration;
  explicit FieldWriter(std::string name) : FieldHandle(std::move(name), false) {}
};

}  // namespace adaptsph
