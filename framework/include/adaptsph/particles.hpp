#pragma once
// Particle storage, structure of arrays. Only the fields some module declares are allocated.
#include <adaptsph/export.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace adaptsph {

enum class FieldKind { scalar, vector, tensor };

struct ADAPTSPH_API FieldSpec {
  std::string name;
  FieldKind kind = FieldKind::scalar;
  std::string doc;
  bool reset_each_step = false;  ///< accumulated quantities (accelerations) start each step at zero
};

/// The fields the framework knows by name; modules may define more.
ADAPTSPH_API const std::vector<FieldSpec>& standard_fields();
ADAPTSPH_API const FieldSpec* find_standard_field(const std::string& name);

/// One field's values: `components` doubles per particle, contiguous.
struct ADAPTSPH_API FieldArray {
  FieldSpec spec;
  int components = 1;
  std::vector<double> data;
  double* at(std::size_t particle) { return data.data() + particle * components; }
  const double* at(std::size_t particle) const { return data.data() + particle * components; }
};

/// Particle i's coordinates in a position array of `dimension` components per particle, as three
/// (z = 0 in 2D): Particles::point without the look-up of the field.
inline std::array<double, 3> point_at(const double* position, int dimension, std::size_t i) {
  std::array<double, 3> q{0.0, 0.0, 0.0};
  for (int d = 0; d < dimension; ++d) q[d] = position[i * dimension + d];
  return q;
}

class ADAPTSPH_API Particles {
 public:
  explicit Particles(int dimension = 3);

  int dimension() const { return dimension_; }
  std::size_t size() const { return id.size(); }

  /// Allocates a field (no-op if present). Position, velocity, mass and h always exist.
  FieldArray& add_field(const FieldSpec& spec);
  bool has_field(const std::string& name) const { return fields_.count(name) > 0; }
  FieldArray& field(const std::string& name);
  const FieldArray& field(const std::string& name) const;
  std::vector<std::string> field_names() const;
  /// Particle i's position as three coordinates (z = 0 in 2D), as expressions of x, y, z take it.
  /// It looks the field up by name: a loop over the particles takes point_at() of the array.
  std::array<double, 3> point(std::size_t i) const;

  /// Appends n particles with fresh ids (origin = own id, level 0) and zeroed fields;
  /// returns the index of the first.
  std::size_t append(std::size_t n);
  /// Makes room for n particles, so appending up to n allocates nothing.
  void reserve(std::size_t n);
  /// Removes the particles whose flag is set, keeping the others in order.
  void remove(const std::vector<char>& flags);
  /// Reorders the particles: the k-th becomes the one that was at order[k] (a permutation of
  /// 0 .. size() - 1), all fields and identity vectors alike.
  void permute(const std::vector<std::uint32_t>& order);
  /// The id the next appended particle gets (ids are never reused). A checkpoint keeps it; under
  /// domain decomposition each rank will draw from its own range.
  std::int64_t next_id() const { return next_id_; }
  /// For a restart: the particle set becomes `n` particles whose identity vectors and fields the
  /// caller then fills, ids continue from `next`, and the group indices mean `groups`.
  void restore(std::size_t n, std::int64_t next, std::vector<std::string> groups);
  /// Changes whenever particles are appended, removed or reordered (unique across Particles objects, copies
  /// and moves included), so a cached look-up by index knows it must find its particles by id
  /// again, even when as many were added as removed.
  std::uint64_t revision() const { return revision_.value; }

  /// Named particle groups (a geometry block's name, a grip); index into group names.
  int group_index(const std::string& name);  ///< adds the name if new
  int find_group(const std::string& name) const;  ///< -1 if unknown
  const std::vector<std::string>& group_names() const { return group_names_; }

  // Identity, stable across insertion and removal (for adaptivity and later domain decomposition).
  std::vector<std::int64_t> id;
  std::vector<std::int64_t> origin;  ///< family: the id of the particle this one was refined from
  std::vector<std::int32_t> level;   ///< refinement level, 0 = original
  std::vector<std::int32_t> group;
  /// A particle that refinement replaced by children, as it was: merging the whole family
  /// restores it (its id, origin and h).
  struct Retired {
    std::int64_t origin;
    double h;
    std::int32_t children;
  };
  std::unordered_map<std::int64_t, Retired> retired;

 private:
  void touch() { revision_.value = new_revision(); }
  static std::uint64_t new_revision();

  // A copy or a move gets a revision of its own, and so does the object moved from: no two
  // states that can differ share one (field handles cache their look-up on it).
  struct Revision {
    std::uint64_t value = new_revision();
    Revision() = default;
    Revision(const Revision&) {}
    Revision(Revision&& from) noexcept { from.value = new_revision(); }
    Revision& operator=(const Revision&) {
      value = new_revision();
      return *this;
    }
    Revision& operator=(Revision&& from) noexcept {
      value = new_revision();
      from.value = new_revision();
      return *this;
    }
  };

  int dimension_;
  std::int64_t next_id_ = 0;
  Revision revision_;
  std::map<std::string, FieldArray> fields_;
  std::vector<std::string> group_names_;
};

/// A field or one component of it, as outputs and criteria name them: "von_mises", "velocity_x",
/// "stress_xy" (component = axis, or row * D + column for a tensor; 0 for a scalar).
struct FieldComponent {
  std::string field;
  int component = 0;
};

/// The field a name refers to, from the name alone ("velocity_x" -> "velocity"): what a module
/// declares it reads, before any field exists. A name without an axis suffix is its own field.
ADAPTSPH_API std::string component_field(const std::string& name, int dimension);

/// Resolves a name against the fields present: a field of one component, or a component of a
/// vector or tensor field. Throws std::invalid_argument saying what is wrong (no such field, a
/// field of several components named without one).
ADAPTSPH_API FieldComponent find_component(const Particles& p, const std::string& name);

}  // namespace adaptsph
