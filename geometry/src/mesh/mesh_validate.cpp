// validate_mesh: combinatorics (border / non-manifold edges, fans around vertices,
// orientation) from the face list; geometry (degenerate faces, self-intersections,
// connected components) with CGAL's exact predicates and Polygon_mesh_processing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

// Border, non-manifold and misoriented edges; the total edge count for Euler's formula; `faces`
// united across every edge (the components through edges).
void count_edges(const TriangleMesh& mesh, MeshReport& r, std::size_t& edges, UnionFind& faces) {
  const std::vector<detail::EdgeSide> sides = detail::sorted_edge_sides(mesh.faces);
  edges = 0;
  detail::for_each_edge(sides, [&](std::size_t i, std::size_t j) {
    if (sides[i].lo == sides[i].hi) return true;  // collapsed corner of a combinatorially degenerate face
    const std::size_t n = j - i;
    ++edges;
    for (std::size_t k = i + 1; k < j; ++k) faces.unite(sides[i].face, sides[k].face);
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

// The sign of orient3d(a, b, c, d), the side of d against the plane of a, b, c, when a plain double
// evaluation certifies it: +1 or -1; 0 when it cannot (an exact predicate decides then). The bound
// is Shewchuk's for orient3dfast ("Adaptive precision floating-point arithmetic and fast robust
// geometric predicates", 1997: errboundA = (7 + 56 eps) eps times the permanent), plus 1e-300 for
// products that underflow (coordinates are at most kMaxCoordinate = 1e18, so none overflows).
int certain_orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                           (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                           (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
  constexpr double eps = 0x1p-53;
  const double bound = (7.0 + 56.0 * eps) * eps * permanent + 1e-300;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return 0;
}

using Triangle3 = std::array<Vec3, 3>;

// Whether the n points q lie strictly on one side of the plane of t, certified.
bool strictly_one_side(const Triangle3& t, const Vec3* q, int n) {
  int side = 0;
  for (int i = 0; i < n; ++i) {
    const int s = certain_orientation(t[0], t[1], t[2], q[i]);
    if (s == 0 || (side != 0 && s != side)) return false;
    side = s;
  }
  return true;
}

Point cgal_point(const Vec3& p) { return Point(p.x(), p.y(), p.z()); }
Kernel::Triangle_3 cgal_triangle(const Triangle3& t) { return {cgal_point(t[0]), cgal_point(t[1]), cgal_point(t[2])}; }

// What CGAL's self_intersections decides for two faces of a manifold, consistently oriented mesh
// (Polygon_mesh_processing/internal do_faces_intersect, CGAL 5.5), both non-degenerate: faces
// sharing an edge intersect iff the four points are coplanar and the two opposite vertices lie
// strictly on the same side of the edge; faces sharing one vertex iff the opposite edge of either
// meets the other face; other faces iff the triangles meet. A strictly separating plane (that of
// either face, certified by certain_orientation) proves "no" at once; what it cannot prove is left
// to CGAL's exact predicates, called as CGAL calls them, so the verdict is CGAL's either way.
bool faces_intersect(const TriangleMesh& mesh, int f, int g) {
  const auto &F = mesh.faces[f], &G = mesh.faces[g];
  const Triangle3 A{mesh.vertices[F[0]], mesh.vertices[F[1]], mesh.vertices[F[2]]};
  const Triangle3 B{mesh.vertices[G[0]], mesh.vertices[G[1]], mesh.vertices[G[2]]};
  int shared = 0, fi[3], gj[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (F[i] == G[j]) fi[shared] = i, gj[shared] = j, ++shared;
  if (shared >= 2) {  // (three: the same vertices; then the opposite vertices coincide)
    const Vec3 &x = A[fi[0]], &y = A[fi[1]], &a = A[3 - fi[0] - fi[1]], &b = B[3 - gj[0] - gj[1]];
    if (certain_orientation(x, y, a, b) != 0) return false;
    const Point px = cgal_point(x), py = cgal_point(y), pa = cgal_point(a), pb = cgal_point(b);
    return CGAL::coplanar(px, py, pa, pb) && CGAL::coplanar_orientation(px, py, pa, pb) == CGAL::POSITIVE;
  }
  if (shared == 1) {
    const int i = fi[0], j = gj[0];
    const Vec3 a2[2] = {A[(i + 1) % 3], A[(i + 2) % 3]}, b2[2] = {B[(j + 1) % 3], B[(j + 2) % 3]};
    if (strictly_one_side(A, b2, 2) || strictly_one_side(B, a2, 2)) return false;
    return CGAL::do_intersect(cgal_triangle(A), Kernel::Segment_3(cgal_point(b2[0]), cgal_point(b2[1]))) ||
           CGAL::do_intersect(cgal_triangle(B), Kernel::Segment_3(cgal_point(a2[0]), cgal_point(a2[1])));
  }
  if (strictly_one_side(A, B.data(), 3) || strictly_one_side(B, A.data(), 3)) return false;
  return CGAL::do_intersect(cgal_triangle(A), cgal_triangle(B));
}

// CGAL's self_intersections on a manifold, consistently oriented mesh without repeated vertices in
// a face, without building a Surface_mesh: the same face boxes and the same box intersection
// (box_self_intersection_d, cutoff 2000), each degenerate face paired with itself as CGAL pairs it
// (and given no box), each candidate pair decided by faces_intersect. Same pairs as CGAL's.
void self_intersections_oriented(const TriangleMesh& mesh, const std::vector<char>& degenerate, MeshReport& r) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  std::vector<Box> boxes;
  boxes.reserve(mesh.faces.size());
  std::vector<int>& listed = r.self_intersecting_faces;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (degenerate[f]) {
      ++r.self_intersecting_pairs;
      listed.push_back(f);
      continue;
    }
    CGAL::Bbox_3 box;
    for (int v : mesh.faces[f]) box += cgal_point(mesh.vertices[v]).bbox();
    boxes.emplace_back(box, f);
  }
  std::vector<const Box*> pointers;
  pointers.reserve(boxes.size());
  for (const Box& b : boxes) pointers.push_back(&b);
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
      pointers.begin(), pointers.end(),
      [&](const Box* b, const Box* c) {
        if (!faces_intersect(mesh, b->info(), c->info())) return;
        ++r.self_intersecting_pairs;
        listed.push_back(b->info()), listed.push_back(c->info());
      },
      std::ptrdiff_t(2000));
  std::sort(listed.begin(), listed.end());
  listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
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
  UnionFind joined(mesh.faces.size());
  count_edges(mesh, r, edges, joined);
  r.non_manifold_vertices = count_non_manifold_vertices(mesh);

  std::vector<char> degenerate(mesh.faces.size(), 0);
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    if (CGAL::collinear(cgal_point(a), cgal_point(b), cgal_point(c)))
      degenerate[i] = 1, ++r.degenerate_faces;
  }

  const bool oriented = r.manifold() && r.misoriented_edges == 0;
  const bool repeated = std::any_of(mesh.faces.begin(), mesh.faces.end(),
                                    [](const auto& f) { return f[0] == f[1] || f[1] == f[2] || f[2] == f[0]; });
  if (oriented && !repeated) {
    // The soup is CGAL's Surface_mesh as it stands (every face kept, halfedges opposite exactly
    // where two faces share an edge), so components are the faces joined across edges and the
    // self-intersections CGAL's verdicts on its own box pairs (self_intersections_oriented), both
    // without building the Surface_mesh: on armadillo that mesh, CGAL's pair tests and their
    // interval filters were ~70 % of validation.
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
      if (joined.find(f) == f) ++r.components;
    self_intersections_oriented(mesh, degenerate, r);
  } else {
    std::vector<int> kept;
    SurfaceMesh sm = to_surface_mesh(mesh, oriented, kept);
    {
      auto component = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:component", 0).first;
      r.components = PMP::connected_components(sm, component);
    }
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
