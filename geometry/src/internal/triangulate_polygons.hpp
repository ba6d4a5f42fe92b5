#pragma once
// Triangulating the polygons of a polygon soup as read from a file (quads and n-gons of OFF
// and OBJ files), one polygon at a time so that a non-manifold or inconsistently oriented
// soup is no obstacle.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata::detail {

/// One triangle of a triangulated polygon: corner[k] is a position in the polygon's corner
/// list (not a vertex index), so per-corner data such as texture coordinates follow it.
struct PolygonTriangle {
  std::size_t polygon = 0;
  std::array<int, 3> corner{};
};

/// Triangles of every polygon, in polygon order, each with the polygon's orientation.
/// Triangles are passed through; a quad or n-gon is triangulated with CGAL's
/// Polygon_mesh_processing::triangulate_face (a constrained Delaunay triangulation in the
/// polygon's plane, or, if the polygon is too far from planar for that, hole filling in 3D).
/// A polygon whose corners are all collinear is split into a fan of zero-area triangles
/// (exact: they cover the same points). `split` counts the polygons with more than 3 corners.
/// Throws strata::Error naming the polygon if it has fewer than 3 corners or CGAL cannot
/// triangulate it. Vertex indices must be in range (checked by the caller).
std::vector<PolygonTriangle> triangulate_polygons(const std::vector<Vec3>& points,
                                                  const std::vector<std::vector<std::size_t>>& polygons,
                                                  const std::string& label, std::size_t& split);

}  // namespace strata::detail
