#pragma once
// strata::Object: anything a fingertip can be projected onto and lifted from.
// Analytic surfaces (surface.hpp) and meshed objects (mesh_object.hpp) implement it;
// fictitious/, planner/ and the command line use only this interface.
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata {

/// Largest |z| on each side of the surface for which projection inverts lift
/// (project(lift(u, v, z)) == (u, v, z)). infinity where unbounded.
struct Reach {
  double inside = 0;   ///< for z < 0
  double outside = 0;  ///< for z > 0
};

class Object {
 public:
  virtual ~Object() = default;

  /// Short human-readable description ("egg", "mesh armadillo.off (52000 triangles)").
  virtual std::string name() const = 0;

  /// Axis-aligned bounds of the surface in the object frame.
  virtual Box3 bounds() const = 0;

  /// True if the object carries a (u, v) chart; without one only closest-mode projection works.
  virtual bool has_chart() const = 0;

  /// Domain of the (u, v) chart (chart 0 of an atlas). Throws strata::Error if has_chart() is false.
  virtual ChartDomain domain() const = 0;

  /// Number of charts of the object's atlas: 0 without chart, 1 for analytic surfaces and one-chart
  /// meshes (texture, radial, disk parameterisation). Chart ids are 0 .. chart_count() - 1.
  virtual int chart_count() const { return has_chart() ? 1 : 0; }

  /// Domain of chart `chart`. Throws strata::Error for an id outside [0, chart_count()).
  virtual ChartDomain chart_domain(int chart) const;

  /// The charts holding the surface point (u, v) of chart coords.chart (z ignored), ascending;
  /// {coords.chart} on a one-chart object. Throws strata::Error for a bad id or (u, v).
  virtual std::vector<int> charts_at(const SurfaceCoords& coords) const;

  /// The same surface point in chart `to` (z unchanged): a relabelling, exact up to rounding
  /// (MeshAtlas::convert). Throws strata::Error if the point is not in chart `to`.
  virtual SurfaceCoords convert(const SurfaceCoords& coords, int to) const;

  /// Projection of p (object frame) onto the surface. Global in closest mode.
  virtual Projection project(const Vec3& p, ProjectionMode mode = ProjectionMode::closest) const = 0;

  /// Coherent projection: same result as project(p, mode), but starts from a previous result
  /// for a nearby point (trajectories), which makes it much cheaper.
  virtual Projection project_near(const Vec3& p, const Projection& /*previous*/,
                                  ProjectionMode mode = ProjectionMode::closest) const {
    return project(p, mode);
  }

  /// Receives the answer for points[i] of a batch: called once per point, from any thread, in no
  /// fixed order, concurrently for different i (so it must be safe to call that way).
  using ProjectionSink = std::function<void(std::size_t i, const Projection& answer)>;
  /// Batch projection on all cores (TBB): sink(i, project(points[i], mode)) for every i. The one
  /// batch entry point subclasses override (MeshObject: the tree's Morton-ordered batch). If a
  /// point fails, its strata::Error propagates; some other points may have reached the sink.
  virtual void project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const;
  /// project_each into a vector, in input order. Not virtual (since December 2026): override project_each.
  std::vector<Projection> project_all(const std::vector<Vec3>& points,
                                      ProjectionMode mode = ProjectionMode::closest) const;

  /// Lift (u, v, z) of chart coords.chart to space (v wrapped into a periodic domain, as
  /// normalize_coords). Throws strata::Error without a chart or outside the domain.
  virtual Lifted lift(const SurfaceCoords& coords, ProjectionMode mode = ProjectionMode::closest) const = 0;

  /// Where lift and project are inverse to each other (see Reach).
  virtual Reach reach(ProjectionMode mode = ProjectionMode::closest) const = 0;

  /// True only if the solid is known to be convex: then every surface point c with outward
  /// normal n bounds the closest-mode signed distance from below, d(p) >= n . (p - c), inside
  /// and outside (the solid lies in the half-space n . (x - c) <= 0). Proven per class, never
  /// guessed: false unless a subclass says so (docs/analytic-surfaces.md).
  virtual bool convex() const { return false; }
};

/// Builds an object from a command-line SPEC: "egg", "sphere[:R]", "ellipsoid:A,B,C",
/// "peanut", or a mesh file path (OFF, OBJ, PLY, STL). Throws strata::Error on a bad SPEC.
/// `chart` ("auto", "texture", "radial", "parameterization" or "none") is where a mesh's (u, v)
/// come from (MeshObjectOptions::chart); analytic surfaces have their own and accept only "auto".
/// `chart_cache`: MeshObjectOptions::chart_cache (empty: compute every chart).
std::unique_ptr<Object> make_object(const std::string& spec, const std::string& chart = "auto",
                                    const std::string& chart_cache = "");

/// Throws strata::Error unless 0 <= chart < object.chart_count(), naming the object and its charts.
void check_chart_id(const Object& object, int chart);

/// Brings v into the chart's periodic range and checks u (and non-periodic v) against the domain;
/// throws strata::Error naming the offending coordinate otherwise.
SurfaceCoords normalize_coords(const ChartDomain& domain, SurfaceCoords coords);

/// The message for (u, v) of chart coords.chart that lie in its domain but outside the part its
/// triangles cover (uv_distance > kChartImageTolerance): what convert, charts_at and the
/// planner's lift say.
std::string outside_chart_image(const SurfaceCoords& coords);
/// "(u, v) = (u, v)" with 17 significant digits (round-trip), for messages about a chart point.
std::string uv_text(const SurfaceCoords& coords);

}  // namespace strata
