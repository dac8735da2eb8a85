#include "mesh.hpp"

#include <algorithm>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace adaptsph::contact {

namespace {

// An orthonormal frame (a, b, axis) for a unit axis.
std::pair<Vec3, Vec3> frame_around(const Vec3& axis) { return in_plane_axes(axis); }

void add_quad(TriangleMesh& m, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
  // a-b-c-d counter-clockwise seen from outside.
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}
}  // namespace

std::pair<Vec3, Vec3> in_plane_axes(const Vec3& normal) {
  const Vec3 n = normalized(normal);
  int least = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(n[d]) < std::abs(n[least])) least = d;
  Vec3 e{0.0, 0.0, 0.0};
  e[least] = 1.0;
  Vec3 a = normalized(e - dot(e, n) * n);
  Vec3 b = cross(n, a);
  return {a, b};
}

TriangleMesh make_plane(const Vec3& centre, const Vec3& normal, double length, double width, int divisions) {
  auto [a, b] = in_plane_axes(normal);
  TriangleMesh m;
  const int n = std::max(divisions, 1);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double u = (static_cast<double>(i) / n - 0.5) * length, v = (static_cast<double>(j) / n - 0.5) * width;
      m.vertices.push_back(centre + u * a + v * b);
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) add_quad(m, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return m;
}

TriangleMesh make_segment(const Vec3& centre, const Vec3& normal, double length, int divisions) {
  const Vec3 n = normalized(Vec3{normal[0], normal[1], 0.0});
  const Vec3 t{-n[1], n[0], 0.0};  // (t, z, n) is right-handed, so the faces point along n
  TriangleMesh m;
  const int k = std::max(divisions, 1);
  for (int i = 0; i <= k; ++i) {
    Vec3 p = centre + ((static_cast<double>(i) / k - 0.5) * length) * t;
    m.vertices.push_back({p[0], p[1], -0.5 * kPrismDepth});
    m.vertices.push_back({p[0], p[1], 0.5 * kPrismDepth});
  }
  for (int i = 0; i < k; ++i) {
    std::int32_t a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1;
    // Seen from +n: t to the left? Orientation fixed by checking the normal below.
    add_quad(m, a, d, c, b);
  }
  // Make the faces point along n whatever the handedness above.
  const auto& tri = m.triangles.front();
  Vec3 fn = cross(m.vertices[tri[1]] - m.vertices[tri[0]], m.vertices[tri[2]] - m.vertices[tri[0]]);
  if (dot(fn, n) < 0) flip_orientation(m);
  return m;
}

TriangleMesh make_box(const Vec3& lo, const Vec3& size) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({lo[0] + (k & 1 ? size[0] : 0.0), lo[1] + (k & 2 ? size[1] : 0.0), lo[2] + (k & 4 ? size[2] : 0.0)});
  // Corner k has bits (x, y, z); each face counter-clockwise seen from outside.
  add_quad(m, 0, 2, 3, 1);  // z = lo
  add_quad(m, 4, 5, 7, 6);  // z = hi
  add_quad(m, 0, 1, 5, 4);  // y = lo
  add_quad(m, 2, 6, 7, 3);  // y = hi
  add_quad(m, 0, 4, 6, 2);  // x = lo
  add_quad(m, 1, 3, 7, 5);  // x = hi
  return m;
}

TriangleMesh make_cylinder(const Vec3& centre, const Vec3& axis, double radius, double length, int segments) {
  const Vec3 n = normalized(axis);
  auto [a, b] = frame_around(n);
  TriangleMesh m;
  const int s = std::max(segments, 3);
  for (int end = 0; end < 2; ++end) {
    Vec3 c = centre + ((end - 0.5) * length) * n;
    for (int i = 0; i < s; ++i) {
      double phi = 2 * std::numbers::pi * i / s;
      m.vertices.push_back(c + (radius * std::cos(phi)) * a + (radius * std::sin(phi)) * b);
    }
  }
  const std::int32_t bottom = static_cast<std::int32_t>(m.vertices.size());
  m.vertices.push_back(centre + (-0.5 * length) * n);
  m.vertices.push_back(centre + (0.5 * length) * n);
  for (int i = 0; i < s; ++i) {
    std::int32_t i0 = i, i1 = (i + 1) % s;
    add_quad(m, i0, i1, s + i1, s + i0);
    m.triangles.push_back({bottom, i1, i0});
    m.triangles.push_back({bottom + 1, s + i0, s + i1});
  }
  return m;
}

TriangleMesh make_torus(const Vec3& centre, const Vec3& axis, double major, double minor, int segments, int tube) {
  const Vec3 n = normalized(axis);
  auto [a, b] = frame_around(n);
  TriangleMesh m;
  const int S = std::max(segments, 3), T = std::max(tube, 3);
  for (int i = 0; i < S; ++i) {
    double phi = 2 * std::numbers::pi * i / S;
    Vec3 radial = std::cos(phi) * a + std::sin(phi) * b;
    for (int j = 0; j < T; ++j) {
      double theta = 2 * std::numbers::pi * j / T;
      m.vertices.push_back(centre + (major + minor * std::cos(theta)) * radial + (minor * std::sin(theta)) * n);
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % S) * T + (j % T)); };
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < T; ++j) add_quad(m, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return m;
}

TriangleMesh extrude(const Polygon& outline, double z0, double z1) {
  TriangleMesh m;
  const std::int32_t k = static_cast<std::int32_t>(outline.size());
  double cx = 0, cy = 0;
  for (const auto& p : outline) {
    m.vertices.push_back({p[0], p[1], z0});
    cx += p[0] / k;
    cy += p[1] / k;
  }
  for (const auto& p : outline) m.vertices.push_back({p[0], p[1], z1});
  m.vertices.push_back({cx, cy, z0});
  m.vertices.push_back({cx, cy, z1});
  for (std::int32_t i = 0; i < k; ++i) {
    std::int32_t j = (i + 1) % k;
    add_quad(m, i, j, k + j, k + i);
    m.triangles.push_back({2 * k, j, i});
    m.triangles.push_back({2 * k + 1, k + i, k + j});
  }
  return m;
}

Polygon circle_outline(double cx, double cy, double radius, int segments) {
  Polygon p;
  const int s = std::max(segments, 3);
  for (int i = 0; i < s; ++i) {
    double phi = 2 * std::numbers::pi * i / s;
    p.push_back({cx + radius * std::cos(phi), cy + radius * std::sin(phi)});
  }
  return p;
}

Polygon cutting_tool_outline(double rake, double clearance, double r, double L, int arc_segments) {
  // Unit directions from the sharp tip along the faces.
  const double rx = std::sin(rake), ry = std::cos(rake);             // rake face, upwards
  const double cx = std::cos(clearance), cy = std::sin(clearance);   // clearance face, towards +x
  const double wedge = std::numbers::pi / 2 - rake - clearance;                   // wedge angle beta
  if (!(wedge > 0)) throw std::invalid_argument("rake_angle + clearance_angle must be below 90 degrees");
  Polygon p;
  if (r <= 0) {
    p = {{cx * L, cy * L}, {rx * L, ry * L}, {0.0, 0.0}};
  } else {
    // The edge circle touches both faces at r / tan(beta / 2) from the tip.
    const double t = r / std::tan(wedge / 2);
    if (!(t < L)) throw std::invalid_argument("edge_radius is too large for the face length");
    const double bx = rx + cx, by = ry + cy, bn = std::hypot(bx, by);
    const double dc = r / std::sin(wedge / 2);
    const double ox = dc * bx / bn, oy = dc * by / bn;  // circle centre
    // Counter-clockwise: far clearance end, far rake end, down the rake face, around the edge.
    p.push_back({cx * L, cy * L});
    p.push_back({rx * L, ry * L});
    const double a0 = std::atan2(ry * t - oy, rx * t - ox), a1 = std::atan2(cy * t - oy, cx * t - ox);
    double sweep = a1 - a0;
    while (sweep < 0) sweep += 2 * std::numbers::pi;  // counter-clockwise from the rake to the clearance tangent point
    const int s = std::max(arc_segments, 1);
    for (int i = 0; i <= s; ++i) {
      double a = a0 + sweep * i / s;
      p.push_back({ox + r * std::cos(a), oy + r * std::sin(a)});
    }
  }
  // The first two points run along the back; the polygon is counter-clockwise when its area > 0.
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& q0 = p[i];
    const auto& q1 = p[(i + 1) % p.size()];
    area += q0[0] * q1[1] - q1[0] * q0[1];
  }
  if (area < 0) std::reverse(p.begin(), p.end());
  return p;
}

void merge_duplicate_vertices(TriangleMesh& mesh) {
  std::map<Vec3, std::int32_t> index;
  std::vector<Vec3> unique;
  std::vector<std::int32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    auto [it, fresh] = index.emplace(mesh.vertices[i], static_cast<std::int32_t>(unique.size()));
    if (fresh) unique.push_back(mesh.vertices[i]);
    remap[i] = it->second;
  }
  mesh.vertices = std::move(unique);
  for (auto& t : mesh.triangles)
    for (auto& v : t) v = remap[v];
}

std::string closedness_problem(const TriangleMesh& mesh) {
  // Each directed edge once, and its reverse once.
  std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : directed) {
    auto rev = directed.find({e.second, e.first});
    if (count > 1 || rev == directed.end() || rev->second != 1)
      return "edge between vertices " + std::to_string(e.first) + " and " + std::to_string(e.second) +
             (rev == directed.end() ? " borders only one triangle (the mesh has a hole)"
                                    : " is not shared by exactly two consistently oriented triangles");
  }
  return "";
}

double surface_area(const TriangleMesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles) {
    const auto &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    a += 0.5 * norm(cross(q - p, r - p));
  }
  return a;
}

MassProperties mass_properties(const TriangleMesh& mesh) {
  MassProperties mp;
  double second[3][3] = {};  // integral of x_i x_j over the volume, about the origin
  Vec3 first{0.0, 0.0, 0.0};
  for (const auto& t : mesh.triangles) {
    const Vec3 v[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const double vol = dot(v[0], cross(v[1], v[2])) / 6.0;  // tetrahedron (0, a, b, c)
    mp.volume += vol;
    const Vec3 sum = v[0] + v[1] + v[2];
    first = first + (vol / 4.0) * sum;
    // Tetrahedron with a vertex at the origin: V/20 (sum_k p_ki p_kj + (sum_k p_ki)(sum_k p_kj)).
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += v[k][i] * v[k][j];
        second[i][j] += vol / 20.0 * (s + sum[i] * sum[j]);
      }
  }
  if (mp.volume == 0.0) return mp;
  mp.centroid = (1.0 / mp.volume) * first;
  // Shift to the centroid, then I = tr(S) 1 - S.
  double S[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S[i][j] = second[i][j] - mp.volume * mp.centroid[i] * mp.centroid[j];
  const double trace = S[0][0] + S[1][1] + S[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) mp.inertia[3 * i + j] = (i == j ? trace : 0.0) - S[i][j];
  return mp;
}

void flip_orientation(TriangleMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the triangle (Ericson, Real-Time Collision Detection, 5.1.5), giving the
  // barycentric coordinates (u, v, w) of the closest point.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  double u, v, w;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (d1 <= 0 && d2 <= 0) {
    u = 1, v = 0, w = 0;
  } else if (d3 >= 0 && d4 <= d3) {
    u = 0, v = 1, w = 0;
  } else if (d6 >= 0 && d5 <= d6) {
    u = 0, v = 0, w = 1;
  } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double t = d1 / (d1 - d3);
    u = 1 - t, v = t, w = 0;
  } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double t = d2 / (d2 - d6);
    u = 1 - t, v = 0, w = t;
  } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    u = 0, v = 1 - t, w = t;
  } else {
    const double denom = 1.0 / (va + vb + vc);
    v = vb * denom;
    w = vc * denom;
    u = 1 - v - w;
  }
  // Snap near-boundary points onto the edge or vertex, so that two triangles sharing it agree.
  constexpr double eps = 1e-9;
  if (u < eps) u = 0;
  if (v < eps) v = 0;
  if (w < eps) w = 0;
  const double s = u + v + w;
  u /= s, v /= s, w /= s;
  ClosestPoint r;
  r.point = a + v * ab + w * ac;
  const int zeros = (u == 0) + (v == 0) + (w == 0);
  if (zeros == 0) {
    r.kind = FeatureKind::face;
  } else if (zeros == 1) {
    r.kind = FeatureKind::edge;
    r.local = w == 0 ? 0 : (u == 0 ? 1 : 2);  // (a,b), (b,c), (c,a)
  } else {
    r.kind = FeatureKind::vertex;
    r.local = u > 0 ? 0 : (v > 0 ? 1 : 2);
  }
  return r;
}

void TriangleBvh::build(const TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  nodes_.clear();
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  lo_.resize(n);
  hi_.resize(n);
  std::vector<Vec3> centre(n);
  for (std::size_t t = 0; t < n; ++t) {
    for (int d = 0; d < 3; ++d) {
      double a = mesh.vertices[mesh.triangles[t][0]][d], b = mesh.vertices[mesh.triangles[t][1]][d],
             c = mesh.vertices[mesh.triangles[t][2]][d];
      lo_[t][d] = std::min({a, b, c});
      hi_[t][d] = std::max({a, b, c});
      centre[t][d] = 0.5 * (lo_[t][d] + hi_[t][d]);
    }
  }
  if (n == 0) return;
  struct Task {
    std::int32_t node, first, count;
  };
  nodes_.push_back({});
  std::vector<Task> todo{{0, 0, static_cast<std::int32_t>(n)}};
  constexpr std::int32_t kLeafSize = 4;
  while (!todo.empty()) {
    Task task = todo.back();
    todo.pop_back();
    Node node;
    node.lo = lo_[order_[task.first]];
    node.hi = hi_[order_[task.first]];
    for (std::int32_t k = task.first; k < task.first + task.count; ++k)
      for (int d = 0; d < 3; ++d) {
        node.lo[d] = std::min(node.lo[d], lo_[order_[k]][d]);
        node.hi[d] = std::max(node.hi[d], hi_[order_[k]][d]);
      }
    node.first = task.first;
    node.count = task.count;
    if (task.count > kLeafSize) {
      int axis = 0;
      for (int d = 1; d < 3; ++d)
        if (node.hi[d] - node.lo[d] > node.hi[axis] - node.lo[axis]) axis = d;
      auto begin = order_.begin() + task.first, mid = begin + task.count / 2, end = begin + task.count;
      std::nth_element(begin, mid, end, [&](std::int32_t x, std::int32_t y) { return centre[x][axis] < centre[y][axis]; });
      node.left = static_cast<std::int32_t>(nodes_.size());
      node.right = node.left + 1;
      nodes_.push_back({});
      nodes_.push_back({});
      todo.push_back({node.left, task.first, task.count / 2});
      todo.push_back({node.right, task.first + task.count / 2, task.count - task.count / 2});
    }
    nodes_[task.node] = node;
  }
}

ContactMesh::ContactMesh(const TriangleMesh& mesh) : mesh_(mesh) {
  const std::size_t nt = mesh_.triangles.size(), nv = mesh_.vertices.size();
  normals_.resize(nt);
  vertex_start_.assign(nv + 1, 0);
  double extent = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh_.triangles[t];
    normals_[t] = normalized(cross(mesh_.vertices[tri[1]] - mesh_.vertices[tri[0]], mesh_.vertices[tri[2]] - mesh_.vertices[tri[0]]));
    for (auto v : tri) ++vertex_start_[v + 1];
  }
  for (const auto& v : mesh_.vertices) extent = std::max({extent, std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  for (std::size_t v = 0; v < nv; ++v) vertex_start_[v + 1] += vertex_start_[v];
  vertex_triangles_.resize(vertex_start_[nv]);
  std::vector<std::int32_t> fill(vertex_start_.begin(), vertex_start_.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (auto v : mesh_.triangles[t]) vertex_triangles_[fill[v]++] = static_cast<std::int32_t>(t);
  tolerance_ = 1e-10 * std::max(extent, 1e-30);
  bvh_.build(mesh_);
}

void ContactMesh::consider(const Vec3& p, std::int32_t t, double range, std::vector<Candidate>& c) const {
  const auto& tri = mesh_.triangles[t];
  ClosestPoint cp = closest_point_on_triangle(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]], mesh_.vertices[tri[2]]);
  double d = norm(p - cp.point);
  if (d <= range) c.push_back({t, cp, d});
}

std::size_t ContactMesh::find(const Vec3& p, double range, std::vector<SurfaceContact>& out, bool brute_force) const {
  out.clear();
  thread_local std::vector<Candidate> cand;
  cand.clear();
  std::size_t tested = 0;
  if (brute_force) {
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) consider(p, static_cast<std::int32_t>(t), range, cand);
    tested = mesh_.triangles.size();
  } else {
    tested = bvh_.query(p, range, [&](std::int32_t t) { consider(p, t, range, cand); });
  }
  // The same order whatever found them, so results do not depend on the search structure.
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.triangle < b.triangle; });
  auto distance_of = [&](std::int32_t t) {
    auto it = std::lower_bound(cand.begin(), cand.end(), t, [](const Candidate& c, std::int32_t v) { return c.triangle < v; });
    return it != cand.end() && it->triangle == t ? &*it : nullptr;
  };
  // Features already counted: (kind, smallest vertex, other vertex or triangle).
  thread_local std::vector<std::array<std::int32_t, 3>> seen;
  seen.clear();
  bool any_front = false;
  const std::size_t first_out = out.size();
  for (const Candidate& c : cand) {
    const auto& tri = mesh_.triangles[c.triangle];
    std::array<std::int32_t, 3> key;
    Vec3 pseudo_normal = normals_[c.triangle];
    if (c.cp.kind != FeatureKind::face) {
      // Triangles that share the feature: it counts only where the distance is locally smallest,
      // that is when none of them is closer or touches the point with a face or edge instead.
      thread_local std::vector<std::int32_t> around;
      around.clear();
      if (c.cp.kind == FeatureKind::vertex) {
        std::int32_t v = tri[c.cp.local];
        key = {0, v, -1};
        around.assign(vertex_triangles_.begin() + vertex_start_[v], vertex_triangles_.begin() + vertex_start_[v + 1]);
      } else {
        std::int32_t v0 = tri[c.cp.local], v1 = tri[(c.cp.local + 1) % 3];
        key = {1, std::min(v0, v1), std::max(v0, v1)};
        for (std::int32_t k = vertex_start_[v0]; k < vertex_start_[v0 + 1]; ++k) {
          const auto& o = mesh_.triangles[vertex_triangles_[k]];
          if (o[0] == v1 || o[1] == v1 || o[2] == v1) around.push_back(vertex_triangles_[k]);
        }
      }
      bool local_minimum = true;
      Vec3 sum{0.0, 0.0, 0.0};
      for (std::int32_t o : around) {
        sum = sum + normals_[o];
        if (o == c.triangle) continue;
        const Candidate* oc = distance_of(o);
        if (!oc) continue;
        if (oc->distance < c.distance - tolerance_ ||
            (oc->distance <= c.distance + tolerance_ && oc->cp.kind > c.cp.kind))
          local_minimum = false;
      }
      if (!local_minimum) continue;
      pseudo_normal = normalized(sum);
    } else {
      key = {2, c.triangle, -1};
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    SurfaceContact sc;
    sc.point = c.cp.point;
    sc.triangle = c.triangle;
    const Vec3 offset = p - c.cp.point;
    if (c.cp.kind == FeatureKind::face) {
      const double signed_distance = dot(offset, normals_[c.triangle]);
      sc.normal = normals_[c.triangle];
      sc.behind = signed_distance < 0;
      sc.distance = std::max(signed_distance, 0.0);
      sc.depth = std::max(-signed_distance, 0.0);
    } else {
      sc.behind = c.distance <= tolerance_ || dot(offset, pseudo_normal) < 0;
      sc.normal = sc.behind ? pseudo_normal : (1.0 / c.distance) * offset;
      sc.distance = sc.behind ? 0.0 : c.distance;
      sc.depth = sc.behind ? c.distance : 0.0;
    }
    any_front = any_front || !sc.behind;
    out.push_back(sc);
  }
  if (any_front)
    out.erase(std::remove_if(out.begin() + first_out, out.end(), [](const SurfaceContact& s) { return s.behind; }), out.end());
  return tested;
}

}  // namespace adaptsph::contact
