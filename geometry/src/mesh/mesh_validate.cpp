// validate_mesh: combinatorics (border / non-manifold edges, fans around vertices,
// orientation) from the face list; geometry (degenerate faces, self-intersections,
// connected components) with CGAL's exact predicates and Polygon_mesh_processing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <numeric>
#include <sstream>

#include "internal/edge_sides.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace strata {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};

// Border, non-manifold and misoriented edges; the total edge count for Euler's formula.
void count_edges(const TriangleMesh& mesh, MeshReport& r, std::size_t& edges) {
  const std::vector<detail::EdgeSide> sides = detail::sorted_edge_sides(mesh.faces);
  edges = 0;
  detail::for_each_edge(sides, [&](std::size_t i, std::size_t j) {
    if (sides[i].lo == sides[i].hi) return true;  // collapsed corner of a combinatorially degenerate face
    const std::size_t n = j - i;
    ++edges;
    if (n == 1) ++r.border_edges;
    else if (n > 2) ++r.non_manifold_edges;
    else if (sides[i].forward(mesh.faces) == sides[i + 1].forward(mesh.faces)) ++r.misoriented_edges;
    return true;
  });
}

// A vertex is manifold if its incident faces form one fan (connected through edges at the vertex).
std::size_t count_non_manifold_vertices(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<int> start(nv + 1, 0);
  for (const auto& f : mesh.faces)
    for (int v : f) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> incident(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    for (int v : mesh.faces[f]) incident[fill[v]++] = f;
  std::size_t count = 0;
  std::vector<std::pair<int, int>> spokes;  // (other vertex, local face index)
  for (std::size_t v = 0; v < nv; ++v) {
    const int n = start[v + 1] - start[v];
    if (n <= 1) continue;
    spokes.clear();
    for (int i = 0; i < n; ++i) {
      const auto& f = mesh.faces[incident[start[v] + i]];
      for (int w : f)
        if (w != static_cast<int>(v)) spokes.emplace_back(w, i);
    }
    std::sort(spokes.begin(), spokes.end());
    UnionFind uf(n);
    int fans = n;
    for (std::size_t k = 1; k < spokes.size(); ++k)
      if (spokes[k].first == spokes[k - 1].first && uf.unite(spokes[k].second, spokes[k - 1].second)) --fans;
    if (fans > 1) ++count;
  }
  return count;
}

// A CGAL Surface_mesh of the triangles; non-manifold or misoriented soups are first made
// orientable by CGAL (orient_polygon_soup duplicates the offending vertices). `oriented`: the
// edge and fan counts already show a manifold, consistently oriented soup, so CGAL's own check
// (a set of every edge: 60 % of validation on 832k faces) is skipped.
// kept[i] is the index in `mesh` of the surface mesh's face i (faces with a repeated vertex are
// left out).
SurfaceMesh to_surface_mesh(const TriangleMesh& mesh, bool oriented, std::vector<int>& kept) {
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(mesh.faces.size());
  kept.clear();
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    if (f[0] != f[1] && f[1] != f[2] && f[2] != f[0]) {
      polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
      kept.push_back(static_cast<int>(i));
    }
  }
  const bool all_kept = kept.size() == mesh.faces.size();
  if (!(oriented && all_kept) && !PMP::is_polygon_soup_a_polygon_mesh(polygons))
    PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  return sm;
}

}  // namespace

MeshReport validate_mesh(const TriangleMesh& mesh) {
  // The messages are built only on failure (built for every face and vertex, they were ~4 % of
  // validation on armadillo).
  require(!mesh.faces.empty(), "mesh has no faces; validation needs at least one triangle");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f])
      if (!(v >= 0 && v < nv))
        throw Error("face " + std::to_string(f) + " references vertex " + std::to_string(v) + " but the mesh has " +
                    std::to_string(nv) + " vertices (index out of range)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    if (!p.allFinite()) throw Error("vertex " + std::to_string(i) + " has a non-finite coordinate");
    // Beyond the limit squared distances overflow and the distance tree's float boxes become
    // infinite (a 1e308 triangle crashed Embree's build); see kMaxCoordinate.
    if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinate))
      throw Error("vertex " + std::to_string(i) + " has a coordinate above 1e18 in magnitude, the limit for meshes; "
                  "rescale the mesh");
  }
  MeshReport r;
  r.faces = mesh.faces.size();
  r.triangulated_polygons = mesh.triangulated_polygons;
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& f : mesh.faces)
    for (int v : f) used[v] = 1;
  r.vertices = std::count(used.begin(), used.end(), 1);

  std::size_t edges = 0;
  count_edges(mesh, r, edges);
  r.non_manifold_vertices = count_non_manifold_vertices(mesh);

  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    if (CGAL::collinear(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()), Point(c.x(), c.y(), c.z())))
      ++r.degenerate_faces;
  }

  std::vector<int> kept;
  const bool oriented = r.manifold() && r.misoriented_edges == 0;
  SurfaceMesh sm = to_surface_mesh(mesh, oriented, kept);
  {
    auto component = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:component", 0).first;
    r.components = PMP::connected_components(sm, component);
  }
  {
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm, std::back_inserter(pairs));
    r.self_intersecting_pairs = pairs.size();
    // Faces are added in polygon order, so face index i of sm is kept[i]; if CGAL dropped a
    // polygon the mapping is unknown and every face is listed (users treat them as suspect).
    const bool mapped = sm.number_of_faces() == kept.size();
    for (const auto& [f, g] : pairs)
      for (auto h : {f, g})
        if (mapped) r.self_intersecting_faces.push_back(kept[static_cast<std::size_t>(h)]);
    if (!mapped && !pairs.empty())
      for (std::size_t i = 0; i < mesh.faces.size(); ++i) r.self_intersecting_faces.push_back(static_cast<int>(i));
    std::sort(r.self_intersecting_faces.begin(), r.self_intersecting_faces.end());
    r.self_intersecting_faces.erase(std::unique(r.self_intersecting_faces.begin(), r.self_intersecting_faces.end()),
                                    r.self_intersecting_faces.end());
  }

  if (r.closed() && r.manifold() && r.misoriented_edges == 0) {
    // Euler: V - E + F = sum over components of (2 - 2 g_i); report the total genus.
    const long long chi = static_cast<long long>(r.vertices) - static_cast<long long>(edges) +
                          static_cast<long long>(r.faces);
    r.genus = static_cast<int>((2 * static_cast<long long>(r.components) - chi) / 2);
  }
  return r;
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << faces << " triangles, " << vertices << " vertices, ";
  s << (closed() ? "closed" : "open (" + std::to_string(border_edges) + " border edges)") << ", ";
  if (manifold()) {
    s << "manifold";
  } else {
    s << "non-manifold (" << non_manifold_edges << " edges, " << non_manifold_vertices << " vertices)";
  }
  if (misoriented_edges > 0) s << ", " << misoriented_edges << " inconsistently oriented edges";
  if (genus >= 0) s << ", genus " << genus;
  s << ", " << components << (components == 1 ? " component" : " components");
  if (degenerate_faces > 0) s << ", " << degenerate_faces << " degenerate faces";
  if (self_intersecting_pairs > 0) s << ", " << self_intersecting_pairs << " self-intersecting face pairs";
  if (triangulated_polygons > 0) s << ", " << triangulated_polygons << " polygons triangulated on load";
  return s.str();
}

}  // namespace strata
