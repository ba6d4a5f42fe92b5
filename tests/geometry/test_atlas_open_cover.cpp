// The atlas is an open cover across every interior edge: the two faces of each edge lie in some
// common chart, and that chart is continuous across the edge (both faces give the edge's ends the
// same (u, v)), so a path on the surface can cross any edge inside one chart. Counted here from
// the charts' own face lists (global_face), not from the atlas's per-face bookkeeping, and every
// chart is checked again for bijectivity (MeshChart::check). Also measured, not asserted: the
// vertices whose whole fan lies in no single chart. Figures: docs/mesh-charts.md, "Atlas".
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>

#include <tbb/global_control.h>

#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "test_mesh_chart_support.hpp"

namespace strata {
namespace {

using test_chart::mesh_path;

bool zero_area(const TriangleMesh& m, int f) {
  const auto& t = m.faces[f];
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm() == 0;
}

// The barycentric coordinates of face f's corner at vertex v.
Vec3 corner_of(const TriangleMesh& m, int f, int v) {
  Vec3 b = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    if (m.faces[f][k] == v) b[k] = 1;
  return b;
}

struct CoverCounts {
  int interior_edges = 0;  // two faces, opposite directions, both of nonzero area
  int separated = 0;       // ... whose faces share no chart
  int torn = 0;            // ... whose common charts give an end of the edge two (u, v)
  int inner_vertices = 0;  // every edge around it interior
  int split_fans = 0;      // ... whose faces lie in no single chart
};

CoverCounts count_cover(const TriangleMesh& mesh, const MeshAtlas& atlas) {
  const int nf = static_cast<int>(mesh.faces.size());
  std::vector<std::vector<int>> charts(nf);  // per face, ascending (ids are visited in order)
  for (int id = 0; id < atlas.size(); ++id)
    for (std::size_t l = 0; l < atlas.chart(id).faces(); ++l) charts[atlas.global_face(id, static_cast<int>(l))].push_back(id);
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;  // undirected -> (face, forward)
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].emplace_back(f, a < b);
    }
  CoverCounts c;
  std::vector<char> vertex_inner(mesh.vertices.size(), 1);
  std::vector<std::vector<int>> fan(mesh.vertices.size());
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f]) fan[v].push_back(f);
  for (const auto& [e, sides] : edges) {
    const bool interior = sides.size() == 2 && sides[0].second != sides[1].second && sides[0].first != sides[1].first &&
                          !zero_area(mesh, sides[0].first) && !zero_area(mesh, sides[1].first);
    if (!interior) {
      vertex_inner[e.first] = vertex_inner[e.second] = 0;
      continue;
    }
    ++c.interior_edges;
    const int f = sides[0].first, g = sides[1].first;
    std::vector<int> common;
    std::set_intersection(charts[f].begin(), charts[f].end(), charts[g].begin(), charts[g].end(),
                          std::back_inserter(common));
    if (common.empty()) ++c.separated;
    for (int id : common)
      for (int v : {e.first, e.second})
        if ((atlas.uv(id, f, corner_of(mesh, f, v)) - atlas.uv(id, g, corner_of(mesh, g, v))).norm() > 1e-12) {
          ++c.torn;
          break;
        }
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!vertex_inner[v] || fan[v].empty()) continue;
    ++c.inner_vertices;
    std::vector<int> common = charts[fan[v][0]];
    for (int f : fan[v]) {
      std::vector<int> keep;
      std::set_intersection(common.begin(), common.end(), charts[f].begin(), charts[f].end(), std::back_inserter(keep));
      common.swap(keep);
    }
    c.split_fans += common.empty();
  }
  return c;
}

class AtlasOpenCover : public ::testing::TestWithParam<std::string> {};

TEST_P(AtlasOpenCover, EveryInteriorEdgeLiesInsideSomeChart) {
  const TriangleMesh mesh = load_mesh(mesh_path(GetParam()));
  const auto t0 = std::chrono::steady_clock::now();
  const MeshAtlas atlas(mesh, {}, GetParam());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CoverCounts c = count_cover(mesh, atlas);
  std::cout << GetParam() << ": " << atlas.size() << " charts, " << atlas.stats().mean_charts_per_face
            << " charts per face (" << atlas.stats().cover_faces_added << " faces added across edges, "
            << atlas.stats().cover_charts_added << " charts added, " << atlas.stats().cover_fans_closed
            << " fans closed), built in " << seconds << " s; " << c.separated << " of " << c.interior_edges
            << " interior edges in no common chart, " << c.torn << " torn; " << c.split_fans << " of "
            << c.inner_vertices << " inner vertex fans in no single chart\n";
  EXPECT_EQ(c.separated, 0);
  EXPECT_EQ(c.torn, 0);
  for (int id = 0; id < atlas.size(); ++id) {
    const ChartCheck check = MeshChart::check(atlas.chart(id).corner_uv(), atlas.chart(id).domain());
    EXPECT_TRUE(check.ok()) << "chart " << id << ": " << check.summary();
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, AtlasOpenCover, ::testing::ValuesIn(test_chart::kAtlasMeshes),
                         test_chart::MeshFileName{});

// The closing step is sequential and the maps are taken in seeding order: the same atlas, to the
// bit, on one thread as on all (femur: faces taken across edges, small charts added, fans closed).
TEST(AtlasOpenCover, IsTheSameOnOneThreadAsOnAll) {
  const TriangleMesh mesh = load_mesh(mesh_path("femur.off"));
  const MeshAtlas all(mesh);
  const MeshAtlas one = [&] {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    return MeshAtlas(mesh);
  }();
  ASSERT_GT(all.stats().cover_charts_added, 0u);
  ASSERT_EQ(one.size(), all.size());
  for (int id = 0; id < all.size(); ++id) {
    ASSERT_EQ(one.chart(id).faces(), all.chart(id).faces()) << "chart " << id;
    for (std::size_t l = 0; l < all.chart(id).faces(); ++l) {
      EXPECT_EQ(one.global_face(id, static_cast<int>(l)), all.global_face(id, static_cast<int>(l)));
      for (int k = 0; k < 3; ++k) EXPECT_EQ(one.chart(id).corner_uv()[l][k], all.chart(id).corner_uv()[l][k]);
    }
  }
}

}  // namespace
}  // namespace strata
