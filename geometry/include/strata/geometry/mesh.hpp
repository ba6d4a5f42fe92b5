#pragma once
// A triangle mesh as plain data: what file readers produce, what tessellation
// produces, what MeshObject is built from. No CGAL or Embree in this header.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;  ///< counter-clockwise seen from outside (outward orientation)
  /// Optional (u, v) per face corner: corner_uv[f][k] belongs to vertex faces[f][k].
  /// Corners of one vertex may differ across a seam. Empty when the mesh has no chart.
  std::vector<std::array<Vec2, 3>> corner_uv;
  std::optional<ChartDomain> uv_domain;   ///< set together with corner_uv
  /// How many of the file's polygons had more than three corners and were triangulated on
  /// load (load_mesh); 0 for a mesh that was triangles already or not read from a file.
  std::size_t triangulated_polygons = 0;

  bool has_uv() const { return !corner_uv.empty(); }
};

}  // namespace strata
