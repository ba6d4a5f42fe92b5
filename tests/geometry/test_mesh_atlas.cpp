// MeshAtlas on real meshes of every topology: coverage, disk charts (topology counted here from
// scratch), round trips face point -> (chart, u, v) -> face point, and transitions between charts.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <set>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "test_mesh_chart_support.hpp"

namespace strata {
namespace {

using test_chart::mesh_path;
using test_chart::point_on;

double diagonal(const TriangleMesh& m) {
  Box3 b;
  for (const Vec3& p : m.vertices) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  return b.diagonal();
}

// Euler characteristic and border cycles of a set of faces, counted independently of the atlas:
// a topological disk has V - E + F == 1 and exactly one border cycle.
struct Topology {
  long chi = 0;
  int border_cycles = 0;
  bool manifold_edges = true;
};

Topology topology_of(const TriangleMesh& m, const std::vector<int>& faces) {
  std::map<std::pair<int, int>, int> edges;  // undirected edge -> face count
  std::set<int> vertices;
  std::map<int, std::vector<int>> border_next;  // directed border edges a -> b
  std::map<std::pair<int, int>, int> directed;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces[f][k], b = m.faces[f][(k + 1) % 3];
      vertices.insert(a);
      ++edges[{std::min(a, b), std::max(a, b)}];
      ++directed[{a, b}];
    }
  Topology t;
  for (const auto& [e, n] : edges) t.manifold_edges &= n <= 2;
  t.chi = static_cast<long>(vertices.size()) - static_cast<long>(edges.size()) + static_cast<long>(faces.size());
  std::set<std::pair<int, int>> border;
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) border.insert(e);
  // Border cycles: follow a -> b; a disk's border visits each border vertex once.
  std::map<int, int> next;
  for (const auto& [a, b] : border) next[a] = b;
  std::set<int> seen;
  for (const auto& [a, b] : border) {
    if (seen.count(a)) continue;
    ++t.border_cycles;
    for (int v = a; !seen.count(v) && next.count(v); v = next[v]) seen.insert(v);
  }
  return t;
}

class AtlasOnMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(AtlasOnMesh, CoversEveryFaceWithDiskChartsThatRoundTrip) {
  const TriangleMesh mesh = load_mesh(mesh_path(GetParam()));
  const auto t0 = std::chrono::steady_clock::now();
  const MeshAtlas atlas(mesh, {}, GetParam());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const AtlasStats& s = atlas.stats();
  std::cout << GetParam() << ": " << s.charts << " charts, " << s.mean_charts_per_face << " charts per face, "
            << s.uncovered_faces << " uncovered (" << s.degenerate_faces << " degenerate), " << s.failed_charts
            << " failed, built in " << seconds << " s\n";
  ASSERT_GT(atlas.size(), 0);
  EXPECT_EQ(s.failed_charts, 0u);
  EXPECT_EQ(s.uncovered_faces, s.degenerate_faces);

  // Every chart is a topological disk of the mesh's faces; every face's home chart holds it.
  std::vector<int> count(mesh.faces.size(), 0);
  for (int id = 0; id < atlas.size(); ++id) {
    std::vector<int> faces;
    for (std::size_t l = 0; l < atlas.chart(id).faces(); ++l) faces.push_back(atlas.global_face(id, static_cast<int>(l)));
    for (int f : faces) ++count[f];
    const Topology t = topology_of(mesh, faces);
    EXPECT_TRUE(t.manifold_edges) << "chart " << id;
    EXPECT_EQ(t.chi, 1) << "chart " << id;
    EXPECT_EQ(t.border_cycles, 1) << "chart " << id;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<int> charts = atlas.charts_of(static_cast<int>(f));
    EXPECT_EQ(static_cast<int>(charts.size()), count[f]);
    if (charts.empty()) continue;
    EXPECT_TRUE(std::count(charts.begin(), charts.end(), atlas.home_chart(static_cast<int>(f)))) << "face " << f;
  }

  // Round trip and transitions on seeded random face points: (face, b) -> (chart, u, v) -> locate
  // gives the same 3-D point in every chart holding the face, and convert agrees with it.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(mesh.faces.size()) - 1);
  const double tol = 1e-9 * diagonal(mesh);
  double worst = 0;
  int transitions = 0;
  for (int i = 0; i < 2000; ++i) {
    const int f = pick(rng);
    const std::vector<int> charts = atlas.charts_of(f);
    if (charts.empty()) continue;
    const Vec3 b = test::random_barycentric(rng);
    const Vec3 x = point_on(mesh, f, b);
    for (int id : charts) {
      const Vec2 uv = atlas.uv(id, f, b);
      const AtlasLocation l = atlas.locate(id, uv.x(), uv.y());
      EXPECT_EQ(l.uv_distance, 0.0);
      worst = std::max(worst, (point_on(mesh, l.face, l.barycentric) - x).norm());
      for (int to : charts) {
        if (to == id) continue;
        const SurfaceCoords c = atlas.convert({uv.x(), uv.y(), 0.25, id}, to);
        EXPECT_EQ(c.chart, to);
        EXPECT_EQ(c.z, 0.25);
        const AtlasLocation k = atlas.locate(to, c.u, c.v);
        worst = std::max(worst, (point_on(mesh, k.face, k.barycentric) - x).norm());
        ++transitions;
      }
    }
  }
  std::cout << GetParam() << ": worst round trip " << worst / diagonal(mesh) << " of the diagonal, "
            << transitions << " transitions\n";
  EXPECT_LE(worst, tol);
}

INSTANTIATE_TEST_SUITE_P(Meshes, AtlasOnMesh, ::testing::ValuesIn(test_chart::kAtlasMeshes),
                         test_chart::MeshFileName{});

TEST(MeshAtlas, RefusesBadIdsAndPointsOutsideTheTargetChart) {
  const TriangleMesh mesh = load_mesh(mesh_path("knot1.off"));
  const MeshAtlas atlas(mesh);
  ASSERT_GT(atlas.size(), 2);
  EXPECT_THROW(atlas.chart(atlas.size()), Error);
  EXPECT_THROW(atlas.chart(-1), Error);
  // A face that chart 0 does not hold cannot be given (u, v) in it, and conversion into it refuses.
  int outside = -1;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()) && outside < 0; ++f) {
    const auto c = atlas.charts_of(f);
    if (!c.empty() && std::find(c.begin(), c.end(), 0) == c.end()) outside = f;
  }
  ASSERT_GE(outside, 0);
  EXPECT_THROW(atlas.uv(0, outside, Vec3(1, 1, 1) / 3), Error);
  const int from = atlas.home_chart(outside);
  const Vec2 uv = atlas.uv(from, outside, Vec3(1, 1, 1) / 3);
  EXPECT_THROW(atlas.convert({uv.x(), uv.y(), 0, from}, 0), Error);
}

// What a refusal said: the message of the strata::Error `call` throws ("" if none).
template <class F>
std::string refusal(F&& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A (u, v) of chart `chart` in the domain [0, 1]^2 that the chart's triangles do not cover.
Vec2 gap_of(const MeshObject& object, int chart) {
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j <= 50; ++j)
      if (object.lift({i / 50.0, j / 50.0, 0, chart}).uv_distance > 1e-3) return Vec2(i / 50.0, j / 50.0);
  return Vec2(-1, -1);
}

TEST(MeshAtlas, ConvertRefusesPointsOutsideTheSourceChartsImage) {
  // A chart's domain is [0, 1]^2 but its triangles cover only part of it; locate clamps the rest
  // to the border (uv_distance > 0), which is no surface point to relabel.
  const MeshObject object(mesh_path("knot1.off"), MeshObjectOptions{ChartSource::atlas});
  const MeshAtlas& atlas = *object.atlas();
  const Vec2 gap = gap_of(object, 0);
  ASSERT_GE(gap.x(), 0) << "chart 0 covers its whole domain";
  const int other = atlas.charts_of(atlas.locate(0, gap.x(), gap.y()).face).back();
  const std::string outside = "is outside the part of chart 0's domain that the chart covers";
  EXPECT_NE(refusal([&] { atlas.convert({gap.x(), gap.y(), 0, 0}, other); }).find(outside), std::string::npos);
  EXPECT_NE(refusal([&] { object.convert({gap.x(), gap.y(), 0, 0}, other); }).find(outside), std::string::npos);
  EXPECT_NE(refusal([&] { object.charts_at({gap.x(), gap.y(), 0, 0}); }).find(outside), std::string::npos);
}

TEST(MeshAtlas, OneChartMeshRefusesPointsOutsideItsImageToo) {
  // cow's disk parameterisation fills a disk of the unit square, not its corners.
  const MeshObject object(mesh_path("cow.off"), MeshObjectOptions{ChartSource::parameterization});
  ASSERT_EQ(object.chart_count(), 1);
  const Vec2 gap = gap_of(object, 0);
  ASSERT_GE(gap.x(), 0) << "the chart covers its whole domain";
  const std::string outside = "is outside the part of chart 0's domain that the chart covers";
  EXPECT_NE(refusal([&] { object.convert({gap.x(), gap.y(), 0, 0}, 0); }).find(outside), std::string::npos);
  EXPECT_NE(refusal([&] { object.charts_at({gap.x(), gap.y(), 0, 0}); }).find(outside), std::string::npos);
  // A point the chart covers converts to itself and lies in chart 0 only.
  const Projection p = object.project(object.bounds().center() + Vec3(0, 0, object.bounds().diagonal()));
  ASSERT_TRUE(p.has_uv);
  const SurfaceCoords c = object.convert(p.coords, 0);
  EXPECT_EQ(c.u, p.coords.u);
  EXPECT_EQ(c.v, p.coords.v);
  EXPECT_EQ(object.charts_at(p.coords), std::vector<int>{0});
}

}  // namespace
}  // namespace strata
