#pragma once
// An atlas of overlapping (u, v) charts on a triangle mesh of any genus, with any number of
// borders and components: each chart is a topological disk of faces whose normals stay within a
// cone, mapped bijectively onto a disk by a fixed-border convex parameterisation. Construction,
// guarantees and measured figures: docs/mesh-charts.md, "Atlas".
#include <memory>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/types.hpp"

namespace strata {

/// How the charts are grown (defaults: docs/mesh-charts.md, "Atlas").
struct AtlasOptions {
  double cone_degrees = 70;    ///< largest angle between a chart face's normal and the chart's reference normal
  double radius = 0.25;        ///< largest geodesic distance from the seed, as a fraction of the bounding-box diagonal
  double core_fraction = 0.6;  ///< faces within this fraction of the radius (and a full ring inside) are the chart's core
};

/// A point of a chart found from (u, v): the global mesh face and its barycentric coordinates.
struct AtlasLocation {
  int face = -1;
  Vec3 barycentric = Vec3::Zero();
  double uv_distance = 0;  ///< as ChartLocation::uv_distance (> 0: clamped to the chart's nearest triangle)
};

/// Counts for reports and tests.
struct AtlasStats {
  std::size_t charts = 0;
  std::size_t uncovered_faces = 0;  ///< faces in no chart (degenerate faces, failed charts)
  std::size_t degenerate_faces = 0; ///< of those: zero-area faces, never in a chart
  std::size_t failed_charts = 0;    ///< grown charts whose parameterisation failed the bijectivity check
  double mean_charts_per_face = 0;  ///< overlap: 1 = a partition
  std::size_t cover_faces_added = 0;  ///< faces added to grown charts so that every interior edge lies in one
  std::size_t cover_charts_added = 0; ///< small charts added around edges no grown chart could take
  std::size_t cover_fans_closed = 0;  ///< inner vertices whose fan a chart was extended to hold whole
};

class MeshAtlas {
 public:
  /// Grows and parameterises the charts (in parallel); never throws for a valid mesh: faces that
  /// get no chart are counted in stats(). Throws strata::Error for an empty mesh.
  explicit MeshAtlas(const TriangleMesh& mesh, const AtlasOptions& options = {}, const std::string& label = "mesh");
  ~MeshAtlas();
  MeshAtlas(MeshAtlas&&) noexcept;
  MeshAtlas& operator=(MeshAtlas&&) noexcept;

  /// Number of charts; ids are 0 .. size() - 1.
  int size() const;
  /// Chart `id` (its faces are local: see global_face). Throws strata::Error for a bad id.
  const MeshChart& chart(int id) const;
  /// Global mesh face of chart `id`'s local face `local`.
  int global_face(int id, int local) const;
  /// The charts containing mesh face `face`, ascending (empty for an uncovered face).
  std::vector<int> charts_of(int face) const;
  /// The chart a projection onto `face` reports: the chart in whose core the face lies nearest
  /// its seed, else the containing chart whose seed is nearest; -1 for an uncovered face.
  int home_chart(int face) const;

  /// (u, v) of a face point in chart `id`; throws strata::Error if the face is not in that chart.
  Vec2 uv(int id, int face, const Vec3& barycentric) const;
  /// Face and barycentric coordinates of (u, v) in chart `id` (MeshChart::locate, then the global face).
  AtlasLocation locate(int id, double u, double v) const;
  /// The same surface point in chart `to`: locate in coords.chart, then uv in `to` (z unchanged).
  /// Exact up to rounding (both charts are linear on each face). Throws strata::Error if (u, v)
  /// is outside chart coords.chart's image (uv_distance > kChartImageTolerance) or the point is
  /// not in chart `to`.
  SurfaceCoords convert(const SurfaceCoords& coords, int to) const;

  const AtlasStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
