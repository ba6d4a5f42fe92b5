// triangulate_polygons: quads and n-gons of a polygon soup, split with CGAL's triangulate_face.
// Each polygon becomes a one-face Surface_mesh whose vertex i is the polygon's corner i, so the
// triangles come back as corner positions whatever the rest of the soup looks like.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include "internal/triangulate_polygons.hpp"
#include "strata/geometry/error.hpp"

namespace strata::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// True if every corner lies on one line (exact predicate): the polygon has no plane and no
// normal, so CGAL refuses it, but a fan of zero-area triangles covers exactly its points.
bool all_collinear(const std::vector<Kernel::Point_3>& p) {
  for (std::size_t i = 2; i < p.size(); ++i)
    if (!CGAL::collinear(p[0], p[1], p[i])) return false;
  return true;
}

// CGAL's triangulation of one polygon (corners already free of consecutive repeats), as
// corner triples; empty if CGAL could not triangulate it.
std::vector<std::array<int, 3>> cgal_triangles(const std::vector<Kernel::Point_3>& p, SurfaceMesh& sm) {
  std::vector<std::array<int, 3>> out;
  for (const bool cdt : {true, false}) {  // CDT in the polygon's plane first, then 3D hole filling
    sm.clear();
    std::vector<SurfaceMesh::Vertex_index> v;
    for (const auto& q : p) v.push_back(sm.add_vertex(q));
    const SurfaceMesh::Face_index f = sm.add_face(v);
    if (f == SurfaceMesh::null_face()) return out;
    if (!PMP::triangulate_face(f, sm, CGAL::parameters::use_delaunay_triangulation(cdt))) continue;
    for (const auto t : sm.faces()) {
      std::array<int, 3> tri{};
      int k = 0;
      for (const auto w : CGAL::vertices_around_face(sm.halfedge(t), sm)) {
        if (k == 3) return {};  // not a triangle: treat as failure
        tri[k++] = static_cast<int>(static_cast<std::size_t>(w));
      }
      if (k != 3) return {};
      out.push_back(tri);
    }
    if (out.size() == p.size() - 2) return out;
    out.clear();
  }
  return out;
}

}  // namespace

std::vector<PolygonTriangle> triangulate_polygons(const std::vector<Vec3>& points,
                                                  const std::vector<std::vector<std::size_t>>& polygons,
                                                  const std::string& label, std::size_t& split) {
  std::vector<PolygonTriangle> out;
  out.reserve(polygons.size());
  split = 0;
  SurfaceMesh sm;
  std::vector<int> corners;  // positions in the polygon, consecutive repeats removed
  std::vector<Kernel::Point_3> p;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& poly = polygons[f];
    const std::string name = label + ": face " + std::to_string(f) + " (" + std::to_string(poly.size()) + " corners)";
    if (poly.size() < 3)
      throw Error(name + " is not a polygon and cannot be triangulated; remove it or give it at least 3 corners");
    if (poly.size() == 3) {
      out.push_back({f, {0, 1, 2}});
      continue;
    }
    ++split;
    corners.clear();
    for (std::size_t k = 0; k < poly.size(); ++k)
      if (poly[k] != poly[(k + poly.size() - 1) % poly.size()]) corners.push_back(static_cast<int>(k));
    p.clear();
    for (int k : corners) {
      const Vec3& q = points[poly[k]];
      p.emplace_back(q.x(), q.y(), q.z());
    }
    if (corners.size() < 3 || all_collinear(p)) {
      // No area: a fan over the original corners (zero-area triangles, as a file may contain).
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        out.push_back({f, {0, static_cast<int>(k), static_cast<int>(k + 1)}});
      continue;
    }
    if (corners.size() == 3) {
      out.push_back({f, {corners[0], corners[1], corners[2]}});
      continue;
    }
    const std::vector<std::array<int, 3>> tris = cgal_triangles(p, sm);
    if (tris.empty())
      throw Error(name + " cannot be triangulated (CGAL's constrained Delaunay triangulation and hole filling "
                         "both failed: the polygon may cross itself); split it into simpler polygons");
    for (const auto& t : tris) out.push_back({f, {corners[t[0]], corners[t[1]], corners[t[2]]}});
  }
  return out;
}

}  // namespace strata::detail
