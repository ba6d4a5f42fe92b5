#pragma once
// strata::MeshObject: a triangle mesh as a strata::Object. closest mode = exact closest point
// (MeshProjector) + the mesh's (u, v) chart (MeshChart); smooth mode = the smooth shell map
// (SmoothShell). Chart choice and its limits: docs/mesh-charts.md.
#include <memory>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/object.hpp"

namespace strata {

class MeshAtlas;
class MeshProjector;
class SmoothShell;

/// How a mesh becomes an object.
struct MeshObjectOptions {
  ChartSource chart = ChartSource::automatic;  ///< where (u, v) comes from
  bool recenter = false;  ///< first move the centre of the vertex bounding box to the origin
  double scale = 1;       ///< then multiply every coordinate by this (> 0), e.g. to fit the hand
  /// Folder where disk parameterisations are kept between runs and read back (choose_chart); empty: none.
  std::string chart_cache;
};

class MeshObject final : public Object {
 public:
  /// Loads OFF/OBJ/PLY/STL (load_mesh); throws strata::Error for a bad file or options. An explicit
  /// chart source that cannot be built throws; automatic falls back to no chart (closest mode only).
  explicit MeshObject(const std::string& path, const MeshObjectOptions& options = {});
  /// From a mesh in memory; `label` names it in messages ("tessellated egg").
  MeshObject(TriangleMesh mesh, const std::string& label, const MeshObjectOptions& options = {});
  ~MeshObject() override;
  MeshObject(const MeshObject&) = delete;
  MeshObject& operator=(const MeshObject&) = delete;

  /// "mesh armadillo.off (52000 triangles, chart parameterization)".
  std::string name() const override;
  Box3 bounds() const override;
  bool has_chart() const override;
  /// Chart 0's domain. Throws strata::Error with the reason (and what to supply) without a chart.
  ChartDomain domain() const override;
  /// 1 for a one-chart mesh, the atlas's size for an atlas, 0 without chart.
  int chart_count() const override;
  ChartDomain chart_domain(int chart) const override;
  /// The atlas's charts holding the point's face (MeshAtlas::charts_of); {0} for one chart.
  /// Throws strata::Error for (u, v) outside the chart's image (ChartLocation::uv_distance).
  std::vector<int> charts_at(const SurfaceCoords& coords) const override;
  /// MeshAtlas::convert; on a one-chart mesh the coordinates with v wrapped (normalize_coords).
  /// Throws strata::Error for (u, v) outside the chart's image.
  SurfaceCoords convert(const SurfaceCoords& coords, int to) const override;
  /// closest: exact closest point, (u, v) from the chart (has_uv false without one).
  /// smooth: SmoothShell::project; needs a chart and p inside the shell, else strata::Error.
  Projection project(const Vec3& p, ProjectionMode mode = ProjectionMode::closest) const override;
  /// Same as project(p, mode), started from previous (MeshProjector::closest_near / SmoothShell::project_near).
  Projection project_near(const Vec3& p, const Projection& previous,
                          ProjectionMode mode = ProjectionMode::closest) const override;
  /// All points on all cores; closest mode by MeshProjector::closest_each (Morton order).
  void project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const override;
  /// (u, v) -> (face, b) by MeshChart::locate (clamped in pole caps and gaps); closest: x(b) + z * face normal,
  /// smooth: SmoothShell::lift. Throws strata::Error without a chart or outside the domain.
  Lifted lift(const SurfaceCoords& coords, ProjectionMode mode = ProjectionMode::closest) const override;
  /// closest: inside 0 if the mesh has a convex edge, outside 0 if it has a reflex edge, else infinity
  /// (face-normal prisms overlap at once beyond such edges); smooth: SmoothShell::thickness() on both sides.
  Reach reach(ProjectionMode mode = ProjectionMode::closest) const override;

  /// The mesh after recentering and scaling.
  const TriangleMesh& mesh() const;
  /// What validation found (closed, genus, self-intersections, ...).
  const MeshReport& report() const;
  /// The closest-point projector.
  const MeshProjector& projector() const;
  /// The one chart (texture, radial, parameterization), or nullptr (atlas or no chart).
  const MeshChart* chart() const;
  /// The atlas (chart source atlas), or nullptr.
  const MeshAtlas* atlas() const;
  /// The chart source in use (ChartSource::none without chart).
  ChartSource chart_source() const;
  /// Without chart: why, and what to supply ("elephant.off: genus 3 mesh has no (u, v) chart; ..."). Else empty.
  const std::string& no_chart_reason() const;
  /// The smooth shell, built on first use; throws strata::Error if the mesh does not admit one.
  const SmoothShell& smooth_shell() const;
  /// Translation applied before scaling (zero unless options.recenter): x_object = scale * (x_file - offset).
  const Vec3& offset() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
