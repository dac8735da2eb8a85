// Triangle-mesh geometry of the contact family: closest points and their features, one contact per
// feature on a flat mesh of many triangles, the BVH against brute force and its cost, mesh files,
// and the volumes, areas and inertia of generated shapes against their analytic values.
#include "mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

using namespace adaptsph;
using namespace adaptsph::contact;

namespace {

using std::numbers::pi;
namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("adaptsph-contact-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
}  // namespace

TEST(ClosestPoint, FaceEdgeAndVertexRegions) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto face = closest_point_on_triangle({0.25, 0.25, 2}, a, b, c);
  EXPECT_EQ(face.kind, FeatureKind::face);
  EXPECT_NEAR(norm(face.point - Vec3{0.25, 0.25, 0}), 0, 1e-15);
  auto edge = closest_point_on_triangle({0.5, -1, 1}, a, b, c);
  EXPECT_EQ(edge.kind, FeatureKind::edge);
  EXPECT_EQ(edge.local, 0);
  EXPECT_NEAR(norm(edge.point - Vec3{0.5, 0, 0}), 0, 1e-15);
  auto hyp = closest_point_on_triangle({1, 1, 0}, a, b, c);
  EXPECT_EQ(hyp.kind, FeatureKind::edge);
  EXPECT_EQ(hyp.local, 1);
  EXPECT_NEAR(norm(hyp.point - Vec3{0.5, 0.5, 0}), 0, 1e-15);
  auto vertex = closest_point_on_triangle({-1, -1, 0.5}, a, b, c);
  EXPECT_EQ(vertex.kind, FeatureKind::vertex);
  EXPECT_EQ(vertex.local, 0);
  auto vc = closest_point_on_triangle({-0.1, 2, 0}, a, b, c);
  EXPECT_EQ(vc.kind, FeatureKind::vertex);
  EXPECT_EQ(vc.local, 2);
  // Exactly above an edge: on the edge, not inside the face.
  auto above = closest_point_on_triangle({0.3, 0.0, 0.7}, a, b, c);
  EXPECT_EQ(above.kind, FeatureKind::edge);
}

TEST(ContactMesh, FlatMeshGivesOneContactAboveFacesEdgesAndVertices) {
  // 8 x 8 squares of two triangles over [-1, 1]^2: squares of 0.25, diagonals from (i, j) to (i+1, j+1).
  ContactMesh mesh(make_plane({0, 0, 0}, {0, 0, 1}, 2.0, 2.0, 8));
  const double h = 0.05, R = 0.1;
  const Vec3 points[] = {
      {0.1, 0.05, h},     // inside a triangle
      {0.0, 0.1, h},      // above a shared edge along y
      {0.1, 0.0, h},      // above a shared edge along x
      {0.125, 0.125, h},  // above a diagonal
      {0.0, 0.0, h},      // above a vertex shared by six triangles
      {0.25, 0.5, h},     // another vertex
      {0.001, 0.1, h},    // near (not on) an edge: the neighbour's edge is closer than R, but not a minimum
  };
  std::vector<SurfaceContact> found;
  for (const auto& p : points) {
    mesh.find(p, R, found);
    ASSERT_EQ(found.size(), 1u) << "at " << p[0] << ", " << p[1];
    EXPECT_NEAR(found[0].distance, h, 1e-14);
    EXPECT_NEAR(found[0].normal[2], 1.0, 1e-12);
    EXPECT_FALSE(found[0].behind);
  }
}

TEST(ContactMesh, ConvexEdgeOnceConcaveCornerTwice) {
  ContactMesh box(make_box({0, 0, 0}, {1, 1, 1}));
  std::vector<SurfaceContact> found;
  // Outside, beyond the edge x = 1, z = 1: one contact along the diagonal.
  box.find({1.03, 0.5, 1.04}, 0.1, found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].distance, 0.05, 1e-14);
  EXPECT_NEAR(found[0].normal[0], 0.6, 1e-12);
  EXPECT_NEAR(found[0].normal[2], 0.8, 1e-12);
  // Outside beyond a corner: one contact at the vertex.
  box.find({1.02, 1.02, 1.01}, 0.1, found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].distance, 0.03, 1e-14);
  // A concave corner (the inside of an open box, normals inwards): both walls push.
  TriangleMesh inside = make_box({0, 0, 0}, {1, 1, 1});
  flip_orientation(inside);
  ContactMesh cup(inside);
  cup.find({0.04, 0.5, 0.03}, 0.1, found);
  ASSERT_EQ(found.size(), 2u);
  double d0 = std::min(found[0].distance, found[1].distance), d1 = std::max(found[0].distance, found[1].distance);
  EXPECT_NEAR(d0, 0.03, 1e-14);
  EXPECT_NEAR(d1, 0.04, 1e-14);
}

TEST(ContactMesh, BehindAFacePushesOutAlongTheNormal) {
  ContactMesh floor(make_plane({0, 0, 0}, {0, 0, 1}, 2.0, 2.0, 4));
  std::vector<SurfaceContact> found;
  floor.find({0.1, 0.2, -0.02}, 0.1, found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_TRUE(found[0].behind);
  EXPECT_EQ(found[0].distance, 0.0);
  EXPECT_NEAR(found[0].normal[2], 1.0, 1e-15);
}

TEST(ContactMesh, BvhFindsWhatBruteForceFinds) {
  ContactMesh torus(make_torus({0, 0, 0}, {0, 0, 1}, 1.0, 0.3, 48, 24));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<SurfaceContact> fast, slow;
  int with_contacts = 0;
  for (int k = 0; k < 4000; ++k) {
    Vec3 p{u(rng), u(rng), 0.4 * u(rng)};
    std::size_t tested = torus.find(p, 0.08, fast);
    torus.find(p, 0.08, slow, true);
    ASSERT_EQ(fast.size(), slow.size());
    for (std::size_t i = 0; i < fast.size(); ++i) {
      EXPECT_EQ(fast[i].triangle, slow[i].triangle);
      EXPECT_EQ(fast[i].distance, slow[i].distance);
    }
    EXPECT_LT(tested, 200u);  // of 2304 triangles
    with_contacts += !fast.empty();
  }
  EXPECT_GT(with_contacts, 200);
}

TEST(ContactMesh, CostPerQueryDoesNotGrowWithTheMesh) {
  // Triangles tested per point above a plane: bounded while the mesh grows 256-fold; a point far
  // from the mesh tests none.
  std::vector<SurfaceContact> found;
  std::size_t coarse = 0, fine = 0;
  for (int divisions : {8, 128}) {
    ContactMesh plane(make_plane({0, 0, 0}, {0, 0, 1}, 2.0, 2.0, divisions));
    const double R = 2.0 / divisions;  // the range shrinks with the triangles, as R ~ dx ~ mesh size
    std::size_t tested = 0;
    for (int k = 0; k < 100; ++k) tested += plane.find({-0.9 + 0.018 * k, 0.3, 0.5 * R}, R, found);
    (divisions == 8 ? coarse : fine) = tested;
    EXPECT_EQ(plane.find({0.0, 0.0, 5.0}, R, found), 0u);
  }
  std::printf("[ cost     ] triangles tested per query: %.1f (128 triangles), %.1f (32768 triangles)\n", coarse / 100.0,
              fine / 100.0);
  EXPECT_LT(fine, 2 * coarse);
}

TEST(GeneratedMeshes, ClosedVolumesAndAreasMatchTheShapes) {
  TriangleMesh box = make_box({1, 2, 3}, {2, 3, 4});
  EXPECT_EQ(closedness_problem(box), "");
  MassProperties b = mass_properties(box);
  EXPECT_NEAR(b.volume, 24.0, 1e-12);
  EXPECT_NEAR(surface_area(box), 2 * (6 + 8 + 12), 1e-12);
  EXPECT_NEAR(b.centroid[0], 2.0, 1e-12);
  EXPECT_NEAR(b.centroid[2], 5.0, 1e-12);
  EXPECT_NEAR(b.inertia[0], 24.0 * (9 + 16) / 12, 1e-10);  // M (b^2 + c^2) / 12
  EXPECT_NEAR(b.inertia[8], 24.0 * (4 + 9) / 12, 1e-10);
  EXPECT_NEAR(b.inertia[1], 0.0, 1e-10);

  // A cylinder of s sides is a prism on the inscribed polygon: exact against that, and within the
  // polygon's deficit 1 - sin(2 pi / s) s / (2 pi) ~ 2 pi^2 / (3 s^2) of the round cylinder.
  const int s = 64;
  const double r = 0.5, L = 2.0;
  TriangleMesh cyl = make_cylinder({0, 0, 0}, {1, 1, 0}, r, L, s);
  EXPECT_EQ(closedness_problem(cyl), "");
  MassProperties c = mass_properties(cyl);
  const double polygon = 0.5 * s * r * r * std::sin(2 * pi / s);
  EXPECT_NEAR(c.volume, polygon * L, 1e-12);
  EXPECT_NEAR(c.volume / (pi * r * r * L), 1.0, 2e-3);
  EXPECT_NEAR(surface_area(cyl) / (2 * pi * r * L + 2 * pi * r * r), 1.0, 2e-3);

  // Torus, 96 x 48 segments: volume 2 pi^2 R r^2 less the polygons' deficit, about
  // (2 pi^2 / 3) (1 / S^2 + 1 / T^2) = 0.36 %; area 4 pi^2 R r within 0.2 %.
  const double Rm = 1.0, rm = 0.25;
  TriangleMesh torus = make_torus({0, 0, 1}, {0, 0, 1}, Rm, rm, 96, 48);
  EXPECT_EQ(closedness_problem(torus), "");
  MassProperties t = mass_properties(torus);
  EXPECT_NEAR(t.volume / (2 * pi * pi * Rm * rm * rm), 1.0 - 2 * pi * pi / 3 * (1.0 / (96 * 96) + 1.0 / (48 * 48)), 3e-4);
  EXPECT_NEAR(surface_area(torus) / (4 * pi * pi * Rm * rm), 1.0, 2e-3);
  EXPECT_NEAR(t.centroid[2], 1.0, 1e-12);
  // I_zz = M (R^2 + 3 r^2 / 4) for the ring torus.
  EXPECT_NEAR(t.inertia[8] / (t.volume * (Rm * Rm + 0.75 * rm * rm)), 1.0, 3e-3);

  // The open plane is not closed, and says why.
  EXPECT_NE(closedness_problem(make_plane({0, 0, 0}, {0, 0, 1}, 1, 1, 2)), "");
}

TEST(GeneratedMeshes, CuttingToolOutline) {
  const double gamma = 6 * pi / 180, alpha = 7 * pi / 180, r = 0.02, L = 1.0;
  Polygon p = cutting_tool_outline(gamma, alpha, r, L, 32);
  TriangleMesh tool = extrude(p, -0.5, 0.5);
  EXPECT_EQ(closedness_problem(tool), "");
  EXPECT_GT(mass_properties(tool).volume, 0);
  // Every arc point is r from the circle centre on the wedge's bisector, r / sin(beta / 2) from the tip.
  const double beta = pi / 2 - gamma - alpha;
  const double bx = std::sin(gamma) + std::cos(alpha), by = std::cos(gamma) + std::sin(alpha), bn = std::hypot(bx, by);
  const double ox = r / std::sin(beta / 2) * bx / bn, oy = r / std::sin(beta / 2) * by / bn;
  double lowest = 1e9;
  int on_arc = 0;
  for (const auto& q : p) {
    if (std::abs(std::hypot(q[0] - ox, q[1] - oy) - r) < 1e-12) ++on_arc;
    lowest = std::min(lowest, q[1]);
  }
  EXPECT_EQ(on_arc, 33);
  EXPECT_NEAR(lowest, oy - r, 2e-5);  // the lowest arc point, to the arc's polygon
  // Sharp tool: the tip itself is a vertex.
  Polygon sharp = cutting_tool_outline(gamma, alpha, 0.0, L, 8);
  EXPECT_EQ(sharp.size(), 3u);
  EXPECT_THROW(cutting_tool_outline(60 * pi / 180, 40 * pi / 180, 0, L, 8), std::invalid_argument);
}

TEST(MeshFiles, StlRoundTripAndObj) {
  TriangleMesh box = make_box({0, 0, 0}, {1, 2, 3});
  fs::path stl = temp_file("box.stl");
  write_stl(box, stl);
  TriangleMesh back = read_mesh_file(stl);
  EXPECT_EQ(back.vertices.size(), 8u);  // merged at shared corners
  EXPECT_EQ(back.triangles.size(), 12u);
  EXPECT_EQ(closedness_problem(back), "");
  EXPECT_NEAR(mass_properties(back).volume, 6.0, 1e-12);

  fs::path obj = temp_file("tet.obj");
  std::ofstream(obj) << "# a tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  TriangleMesh tet = read_mesh_file(obj);
  EXPECT_EQ(tet.triangles.size(), 4u);
  EXPECT_EQ(closedness_problem(tet), "");
  EXPECT_NEAR(mass_properties(tet).volume, 1.0 / 6.0, 1e-14);
}

TEST(MeshFiles, ClearErrors) {
  fs::path quad = temp_file("quad.obj");
  std::ofstream(quad) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  try {
    read_mesh_file(quad);
    FAIL() << "a quad was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 has 4 vertices"), std::string::npos) << e.what();
  }
  fs::path missing = temp_file("nowhere/missing.stl");
  try {
    read_mesh_file(missing);
    FAIL() << "a missing file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  fs::path ply = temp_file("mesh.ply");
  std::ofstream(ply) << "ply\n";
  EXPECT_THROW(read_mesh_file(ply), std::runtime_error);
}
