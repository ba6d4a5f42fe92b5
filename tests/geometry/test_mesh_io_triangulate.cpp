// load_mesh triangulates quads and n-gons (CGAL's triangulate_face): the triangles cover the
// polygon with its orientation, texture coordinates follow their corners, and only a polygon
// that cannot be triangulated is refused, by face number.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "test_random.hpp"

using namespace strata;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("strata-tri-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

Vec3 area_vector(const TriangleMesh& m, const std::array<int, 3>& f) {
  return 0.5 * (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
}

// A unit square (quad, face 0) and an L-shaped hexagon (non-convex, face 1) in the plane z = 0,
// both counter-clockwise seen from +z, and one triangle (face 2).
const char* kPolygonsOff =
    "OFF\n"
    "13 3 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"                   // 0-3 square
    "2 0 0\n4 0 0\n4 1 0\n3 1 0\n3 2 0\n2 2 0\n"     // 4-9 L-hexagon (area 3)
    "5 0 0\n6 0 0\n5 1 0\n"                          // 10-12 triangle
    "4 0 1 2 3\n"
    "6 4 5 6 7 8 9\n"
    "3 10 11 12\n";

TEST(MeshTriangulate, QuadAndNonConvexHexagonBecomeTrianglesThatCoverThem) {
  const std::string path = write_file("polygons.off", kPolygonsOff);
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(m.triangulated_polygons, 2u);
  ASSERT_EQ(m.faces.size(), 2u + 4u + 1u);  // n - 2 triangles each
  double square = 0, hexagon = 0;
  for (const auto& f : m.faces) {
    const Vec3 a = area_vector(m, f);
    EXPECT_GT(a.z(), 0) << "a triangle lost the polygon's orientation";
    const int v = *std::min_element(f.begin(), f.end());
    if (v < 4) square += a.z();
    else if (v < 10) hexagon += a.z();
  }
  EXPECT_NEAR(square, 1.0, 1e-15);
  EXPECT_NEAR(hexagon, 3.0, 1e-15);  // a triangle across the notch would add area
  const MeshReport r = validate_mesh(m);
  EXPECT_EQ(r.triangulated_polygons, 2u);
  EXPECT_NE(r.summary().find("2 polygons triangulated on load"), std::string::npos) << r.summary();
}

TEST(MeshTriangulate, NonPlanarPolygonsAreTriangulatedWithoutDegenerateTriangles) {
  // A saddle quad and a crown hexagon whose corners alternate up and down.
  std::string off = "OFF\n10 2 0\n0 0 0\n1 0 1\n1 1 0\n0 1 1\n";
  for (int k = 0; k < 6; ++k) {
    const double t = k * std::numbers::pi / 3;
    off += std::to_string(3 + std::cos(t)) + " " + std::to_string(std::sin(t)) + " " + (k % 2 ? "0.8" : "0") + "\n";
  }
  off += "4 0 1 2 3\n6 4 5 6 7 8 9\n";
  const std::string path = write_file("saddle.off", off);
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  ASSERT_EQ(m.faces.size(), 2u + 4u);
  for (const auto& f : m.faces) EXPECT_GT(area_vector(m, f).norm(), 1e-3) << "degenerate triangle";
}

TEST(MeshTriangulate, ObjTextureCoordinatesFollowTheirCorners) {
  // Each corner's vt is (x + 10, y + 20) of its vertex, so every triangle corner can be checked.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 1 0\nv 2.5 2 0\nv 1.5 1.5 0\n"
      "vt 10 20\nvt 11 20\nvt 11 21\nvt 10 21\nvt 12 20\nvt 13 21\nvt 12.5 22\nvt 11.5 21.5\n"
      "f 1/1 2/2 3/3 4/4\n"
      "f 5/5 6/6 7/7 8/8 3/3\n";
  const std::string path = write_file("uv.obj", obj);
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(m.triangulated_polygons, 2u);
  ASSERT_EQ(m.faces.size(), 2u + 3u);
  ASSERT_EQ(m.corner_uv.size(), m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.vertices[m.faces[f][k]];
      EXPECT_EQ(m.corner_uv[f][k], Vec2(p.x() + 10, p.y() + 20)) << "face " << f << " corner " << k;
    }
}

TEST(MeshTriangulate, CollinearPolygonBecomesZeroAreaFan) {
  const std::string path = write_file("line.off", "OFF\n7 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n"
                                                  "0 0 1\n1 0 1\n0 1 1\n4 0 1 2 3\n3 4 5 6\n");
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  ASSERT_EQ(m.faces.size(), 3u);
  EXPECT_EQ(validate_mesh(m).degenerate_faces, 2u);
}

TEST(MeshTriangulate, PolygonWithFewerThanThreeCornersIsRefusedByFaceNumber) {
  const std::string path = write_file("segment.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n2 1 3\n");
  try {
    load_mesh(path);
    ADD_FAILURE() << "a two-corner face was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 (2 corners)"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// The data set's all-quad cube answers exactly, as the triangle meshes do.
TEST(MeshTriangulate, CubeQuadAnswersLikeBruteForce) {
  const TriangleMesh mesh = load_mesh(std::string(STRATA_MESH_DIR) + "/cube_quad.off");
  EXPECT_GT(mesh.triangulated_polygons, 0u);
  const MeshProjector proj(mesh);
  EXPECT_TRUE(proj.report().clean()) << proj.report().summary();
  const auto& m = proj.mesh();
  const double diag = proj.bounds().diagonal();
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(m.faces.size()) - 1);
  std::uniform_real_distribution<double> off(-0.2, 0.2);
  for (int i = 0; i < 400; ++i) {
    const auto& f = m.faces[pick(rng)];
    const Vec3 b = test::random_barycentric(rng);
    const Vec3 &A = m.vertices[f[0]], &B = m.vertices[f[1]], &C = m.vertices[f[2]];
    const Vec3 n = (B - A).cross(C - A).normalized();
    const Vec3 p = b[0] * A + b[1] * B + b[2] * C + off(rng) * diag * n;
    const MeshPoint r = proj.closest(p);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : m.faces) {
      // Distance to a triangle: the plane's foot if inside, else the nearest of the clamped edges.
      const Vec3 &a = m.vertices[t[0]], &bb = m.vertices[t[1]], &c = m.vertices[t[2]];
      const Vec3 nn = (bb - a).cross(c - a);
      const Vec3 q = p - nn * (nn.dot(p - a) / nn.squaredNorm());
      if (nn.dot((bb - a).cross(q - a)) >= 0 && nn.dot((c - bb).cross(q - bb)) >= 0 && nn.dot((a - c).cross(q - c)) >= 0)
        best = std::min(best, (p - q).norm());
      const Vec3* v[3] = {&a, &bb, &c};
      for (int k = 0; k < 3; ++k) {
        const Vec3 &s = *v[k], &e = *v[(k + 1) % 3];
        const double t01 = std::clamp((p - s).dot(e - s) / (e - s).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - (s + t01 * (e - s))).norm());
      }
    }
    ASSERT_NEAR(std::abs(r.signed_distance), best, 1e-12 * diag) << "point " << i;
    ASSERT_NEAR((r.point - p).norm(), best, 1e-12 * diag) << "point " << i;
  }
}

// The object's name (printed by strata plan, part of its messages) says the file was triangulated.
TEST(MeshTriangulate, ObjectNameSaysSo) {
  const MeshObject cube(std::string(STRATA_MESH_DIR) + "/cube_quad.off");
  EXPECT_NE(cube.name().find("12 triangles, 6 polygons triangulated on load"), std::string::npos) << cube.name();
}

}  // namespace
