#pragma once
// Closing the atlas's cover across edges (docs/mesh-charts.md, "Atlas"): after growth, an interior
// edge can have its two faces in no common chart (both charts' borders run along it); a path on
// the surface could not cross there inside one chart. This extends a chart of one face by the
// face across, or adds a small chart around the edge, until every such edge lies inside a chart.
#include <cstddef>
#include <utility>
#include <vector>

#include "atlas_grow.hpp"
#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata::detail {

/// The atlas under construction: per chart its map and its global faces (local order), and per
/// global face its (chart, local face) pairs, ascending by chart.
struct AtlasParts {
  std::vector<MeshChart>& charts;
  std::vector<std::vector<int>>& faces;
  std::vector<std::vector<std::pair<int, int>>>& per_face;
};

/// What close_cover changed.
struct CoverRepairs {
  std::size_t faces_added = 0;   ///< faces added to existing charts
  std::size_t charts_added = 0;  ///< small charts added around edges no extension could take
  std::size_t fans_closed = 0;   ///< inner vertices whose fan a chart was extended to hold whole
};

/// Makes every edge with two consistently oriented, non-degenerate faces lie inside some chart
/// (both faces in it, and so one (u, v) per end): each such edge, in face order, is taken by the
/// first chart that can add the face across as one more disk face whose map stays bijective
/// (the chart's map continued across the edge: the new corner is the face unfolded into its
/// neighbour's plane, mapped by the neighbour's affine map); else by a new small chart (the
/// development of the edge's neighbourhood). Then, where the chart holding most of it can take
/// them all, the missing faces of each inner vertex's fan, so that the vertex has a whole
/// neighbourhood in one chart (not needed for the cover). Each face is tested against the chart's
/// other uv triangles with MeshChart::check's test; each chart that took faces is rebuilt and
/// checked as a whole once at the end. Charts keep their (u, v) except for a uniform rescaling
/// when a new face leaves [0, 1]^2. Deterministic (sequential, in face and vertex order).
CoverRepairs close_cover(const TriangleMesh& mesh, const ChartGrowth& growth, AtlasParts atlas);

}  // namespace strata::detail
