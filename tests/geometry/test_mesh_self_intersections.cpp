// validate_mesh's self-intersection pairs and components on manifold, consistently oriented meshes
// (decided without CGAL's Surface_mesh, by a floating-point plane filter with CGAL's exact
// predicates behind it) against CGAL's own PMP::self_intersections and connected_components on a
// Surface_mesh, the reference: CGAL's data set, and crumpled meshes whose vertices sit on a small
// integer grid, so that coplanar, collinear and touching faces (the filter's undecided cases) abound.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

using namespace strata;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Expected {
  std::size_t pairs = 0, components = 0;
  std::vector<int> faces;  // sorted, each once
};

// CGAL on a Surface_mesh of the whole soup (the meshes here have no face with a repeated vertex).
Expected cgal_reference(const TriangleMesh& m) {
  std::vector<Kernel::Point_3> points;
  for (const auto& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& f : m.faces) polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  EXPECT_EQ(sm.number_of_faces(), m.faces.size());
  Expected e;
  auto component = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:component", 0).first;
  e.components = PMP::connected_components(sm, component);
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections<CGAL::Sequential_tag>(faces(sm), sm, std::back_inserter(pairs));
  e.pairs = pairs.size();
  for (const auto& [f, g] : pairs) e.faces.push_back(int(f)), e.faces.push_back(int(g));
  std::sort(e.faces.begin(), e.faces.end());
  e.faces.erase(std::unique(e.faces.begin(), e.faces.end()), e.faces.end());
  return e;
}

bool has_repeated_vertex(const TriangleMesh& m) {
  return std::any_of(m.faces.begin(), m.faces.end(),
                     [](const auto& f) { return f[0] == f[1] || f[1] == f[2] || f[2] == f[0]; });
}

// A closed torus of n x k quads split into triangles (manifold, consistently oriented, genus 1).
TriangleMesh torus_faces(int n, int k) {
  TriangleMesh m;
  m.vertices.assign(std::size_t(n) * k, Vec3::Zero());
  auto id = [&](int i, int j) { return ((i + n) % n) * k + (j + k) % k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace

TEST(MeshSelfIntersections, EqualCgalOnTheDataSet) {
  int compared = 0;
  std::size_t with_pairs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(STRATA_MESH_DIR)) {
    TriangleMesh m;
    try {
      m = load_mesh(entry.path().string());
    } catch (const Error&) {
      continue;  // files of the data set that are not meshes strata loads
    }
    if (m.faces.empty() || has_repeated_vertex(m)) continue;
    MeshReport r;
    try {
      r = validate_mesh(m);
    } catch (const Error&) {
      continue;
    }
    if (!(r.manifold() && r.misoriented_edges == 0)) continue;  // CGAL's own path, unchanged
    SCOPED_TRACE(entry.path().filename().string());
    const Expected e = cgal_reference(m);
    EXPECT_EQ(r.self_intersecting_pairs, e.pairs);
    EXPECT_EQ(r.self_intersecting_faces, e.faces);
    EXPECT_EQ(r.components, e.components);
    ++compared;
    with_pairs += e.pairs > 0;
  }
  EXPECT_GE(compared, 100);  // 143 files, of which about 110 are manifold and oriented
  EXPECT_GE(with_pairs, 5u);  // camel, cow and others self-intersect
}

TEST(MeshSelfIntersections, EqualCgalOnCrumpledMeshes) {
  std::mt19937 rng(15);
  std::size_t total_pairs = 0, degenerate = 0;
  for (int trial = 0; trial < 120; ++trial) {
    TriangleMesh m = torus_faces(3 + trial % 5, 3 + (trial / 5) % 4);
    // Vertices on a grid of 4 (then 6, then 10) values per axis: coplanar faces, shared lines,
    // touching corners and whole coincident faces are common; some triangles become collinear.
    const int side = trial < 40 ? 4 : trial < 80 ? 6 : 10;
    std::uniform_int_distribution<int> U(0, side - 1);
    for (auto& v : m.vertices) v = Vec3(U(rng), U(rng), U(rng)) * 0.25 + Vec3(1e3, -7, 0.5);
    if (trial % 2 == 1) {
      // Nearly degenerate instead: the same grid scaled by 0.1 (inexact) and nudged by an ulp or
      // two, where a plain double orientation is often wrong and only the error bound keeps the
      // filter sound.
      std::uniform_int_distribution<int> nudge(-2, 2);
      for (auto& v : m.vertices)
        for (int c = 0; c < 3; ++c) {
          v[c] = (v[c] - Vec3(1e3, -7, 0.5)[c]) * 0.4 + Vec3(1e3, -7, 0.5)[c];
          for (int s = nudge(rng); s != 0; s += s > 0 ? -1 : 1) v[c] = std::nextafter(v[c], s > 0 ? 1e300 : -1e300);
        }
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    const MeshReport r = validate_mesh(m);
    ASSERT_TRUE(r.manifold() && r.misoriented_edges == 0);
    const Expected e = cgal_reference(m);
    EXPECT_EQ(r.self_intersecting_pairs, e.pairs);
    EXPECT_EQ(r.self_intersecting_faces, e.faces);
    EXPECT_EQ(r.components, e.components);
    total_pairs += e.pairs;
    degenerate += r.degenerate_faces;
  }
  EXPECT_GT(total_pairs, 500u);
  EXPECT_GT(degenerate, 20u);
}

TEST(MeshSelfIntersections, EqualCgalOnSmoothToriWithFolds) {
  // A smooth torus whose vertices are pushed a little off it (no intersections) and then, for some,
  // through it (local folds): the filter decides most pairs, the exact predicates the folds.
  std::mt19937 rng(1515);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 40, k = 24;
    TriangleMesh m = torus_faces(n, k);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < k; ++j) {
        const double a = 2 * std::numbers::pi * i / n, b = 2 * std::numbers::pi * j / k;
        const double jitter = 0.01 * U(rng), fold = (trial % 3 != 0 && U(rng) > 0.9) ? 0.4 * U(rng) : 0.0;
        const double rho = 0.5 + jitter + fold;
        m.vertices[std::size_t(i) * k + j] = Vec3((2 + rho * std::cos(b)) * std::cos(a), (2 + rho * std::cos(b)) * std::sin(a), rho * std::sin(b));
      }
    SCOPED_TRACE("trial " + std::to_string(trial));
    const MeshReport r = validate_mesh(m);
    const Expected e = cgal_reference(m);
    EXPECT_EQ(r.self_intersecting_pairs, e.pairs);
    EXPECT_EQ(r.self_intersecting_faces, e.faces);
    EXPECT_EQ(r.components, e.components);
    EXPECT_EQ(r.components, 1u);
    if (trial % 3 == 0) EXPECT_EQ(e.pairs, 0u);
  }
}
