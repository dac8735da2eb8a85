#pragma once
// Triangle-mesh geometry for bodies and contact: generated shapes, mesh files, mass properties,
// closest points on triangles and a bounding-volume hierarchy. No VTK here (mesh_io.cpp keeps it).
#include <adaptsph/bodies.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace adaptsph::contact {

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) {
  double n = norm(a);
  return n > 0 ? (1.0 / n) * a : Vec3{0.0, 0.0, 0.0};
}

// ---- generated shapes --------------------------------------------------------------------------

/// In 2D scenes a shape is its outline extruded into a prism over z in [-depth/2, depth/2]; the
/// particles (z = 0) see only its side faces. Mass properties of 2D bodies are per unit thickness.
inline constexpr double kPrismDepth = 1.0;

/// A closed convex polygon in the xy plane, counter-clockwise.
using Polygon = std::vector<std::array<double, 2>>;

/// A rectangle of `length` x `width` through `centre` with unit `normal`, split into
/// divisions x divisions squares of two triangles. Its edges lie along in_plane_axes(normal).
TriangleMesh make_plane(const Vec3& centre, const Vec3& normal, double length, double width, int divisions);
/// The two in-plane axes of make_plane: the first is the coordinate axis least aligned with the
/// normal, made orthogonal to it; the second completes a right-handed frame (a, b, n).
std::pair<Vec3, Vec3> in_plane_axes(const Vec3& normal);
/// 2D: a segment of `length` through `centre` with in-plane `normal`, extruded in z.
TriangleMesh make_segment(const Vec3& centre, const Vec3& normal, double length, int divisions);
TriangleMesh make_box(const Vec3& lower, const Vec3& size);
/// Closed cylinder (with caps) of `radius` and `length` along unit `axis`, centred at `centre`.
TriangleMesh make_cylinder(const Vec3& centre, const Vec3& axis, double radius, double length, int segments);
TriangleMesh make_torus(const Vec3& centre, const Vec3& axis, double major_radius, double minor_radius,
                        int segments, int tube_segments);
/// A closed prism from a convex polygon: side faces plus fan-triangulated caps at z = z0, z1.
TriangleMesh extrude(const Polygon& outline, double z0, double z1);
/// The regular polygon inscribed in a circle.
Polygon circle_outline(double cx, double cy, double radius, int segments);
/// Outline of a cutting tool (orthogonal cutting) with its theoretical sharp tip at the origin,
/// cutting towards -x: the rake face rises from the tip leaning by `rake_angle` from the +y axis
/// towards +x, the clearance face runs from the tip towards +x rising by `clearance_angle`, and the
/// cutting edge is rounded with `edge_radius` (0 = sharp). Faces are `face_length` long.
Polygon cutting_tool_outline(double rake_angle, double clearance_angle, double edge_radius, double face_length,
                             int arc_segments);

// ---- mesh files --------------------------------------------------------------------------------

/// Reads an STL (ASCII or binary) or OBJ file; vertices at the same position are merged. Throws
/// std::runtime_error with the reason (no such file, not a triangle mesh, non-triangle faces).
TriangleMesh read_mesh_file(const std::filesystem::path& file);
/// Writes an ASCII STL (used by tests and to export generated shapes).
void write_stl(const TriangleMesh& mesh, const std::filesystem::path& file);

// ---- mesh properties ---------------------------------------------------------------------------

void merge_duplicate_vertices(TriangleMesh& mesh);
/// "" when every edge is shared by exactly two triangles with opposite orientation, otherwise why not.
std::string closedness_problem(const TriangleMesh& mesh);
double surface_area(const TriangleMesh& mesh);

/// Volume, centroid and inertia tensor about the centroid (row-major, for unit density) of a
/// closed mesh, by the divergence theorem (a sum of signed tetrahedra from the origin).
struct MassProperties {
  double volume = 0.0;
  Vec3 centroid{0.0, 0.0, 0.0};
  std::array<double, 9> inertia{};
};
MassProperties mass_properties(const TriangleMesh& mesh);
void flip_orientation(TriangleMesh& mesh);

// ---- closest points and contact search ---------------------------------------------------------

/// Which part of a triangle a closest point lies on, by dimension: vertex, edge or face.
enum class FeatureKind : std::uint8_t { vertex = 0, edge = 1, face = 2 };
struct ClosestPoint {
  Vec3 point;
  FeatureKind kind;
  int local = 0;  ///< vertex 0, 1, 2; edge 0 = (0,1), 1 = (1,2), 2 = (2,0)
};
/// The point of triangle (a, b, c) closest to p. A point within a relative tolerance of an edge or
/// vertex is classified as on it, so neighbouring triangles agree on shared features.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Bounding-volume hierarchy over the triangles (axis-aligned boxes, median splits).
class TriangleBvh {
 public:
  void build(const TriangleMesh& mesh);
  /// Calls visit(triangle) for each triangle whose box is within `radius` of p; returns how many.
  template <class Visit>
  std::size_t query(const Vec3& p, double radius, Visit&& visit) const;

 private:
  struct Node {
    Vec3 lo, hi;
    std::int32_t left = -1, right = -1;  ///< children; leaves have left < 0
    std::int32_t first = 0, count = 0;   ///< leaf: range in order_
  };
  std::vector<Node> nodes_;
  std::vector<std::int32_t> order_;
  std::vector<Vec3> lo_, hi_;  ///< per-triangle boxes
};

/// One contact of a point with a mesh: the closest point of one feature, the outward direction
/// from the surface to the point, and the distance (0 for a point behind the surface).
struct SurfaceContact {
  Vec3 point;
  Vec3 normal;
  double distance;
  std::int32_t triangle;
  bool behind;
  double depth = 0.0;  ///< behind: how far behind the surface the point is
};

/// A mesh prepared for contact: normals, the triangles around each edge and vertex, a BVH.
class ContactMesh {
 public:
  explicit ContactMesh(const TriangleMesh& mesh);
  const TriangleMesh& mesh() const { return mesh_; }
  const Vec3& normal(std::size_t t) const { return normals_[t]; }

  /// Every contact of p within `range`, one per surface feature at which the distance is locally
  /// smallest: a point above an edge shared by two triangles gets one contact, a point in a
  /// concave corner one per wall. Contacts from behind a face count only without any from the front.
  /// `brute_force` tests every triangle (the reference the BVH is tested against).
  /// Returns the number of triangles tested.
  std::size_t find(const Vec3& p, double range, std::vector<SurfaceContact>& out, bool brute_force = false) const;

 private:
  struct Candidate {
    std::int32_t triangle;
    ClosestPoint cp;
    double distance;
  };
  void consider(const Vec3& p, std::int32_t t, double range, std::vector<Candidate>& c) const;

  TriangleMesh mesh_;
  std::vector<Vec3> normals_;
  std::vector<std::int32_t> vertex_start_, vertex_triangles_;  ///< triangles around each vertex (CSR)
  TriangleBvh bvh_;
  double tolerance_ = 0.0;  ///< distances this close are equal
};

template <class Visit>
std::size_t TriangleBvh::query(const Vec3& p, double radius, Visit&& visit) const {
  if (nodes_.empty()) return 0;
  std::size_t tested = 0;
  const double r2 = radius * radius;
  auto box_distance2 = [&](const Vec3& lo, const Vec3& hi) {
    double s = 0.0;
    for (int d = 0; d < 3; ++d) {
      double e = p[d] < lo[d] ? lo[d] - p[d] : (p[d] > hi[d] ? p[d] - hi[d] : 0.0);
      s += e * e;
    }
    return s;
  };
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_distance2(n.lo, n.hi) > r2) continue;
    if (n.left < 0) {
      for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
        std::int32_t t = order_[k];
        if (box_distance2(lo_[t], hi_[t]) > r2) continue;
        ++tested;
        visit(t);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return tested;
}

}  // namespace adaptsph::contact
