#pragma once
// Small value types shared by the whole library. Conventions: docs/conventions.md.
#include <Eigen/Core>
#include <limits>

namespace strata {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Largest coordinate magnitude accepted in meshes and query points (docs/mesh-projection.md,
/// "Input limits"). Squared distances and squared areas (fourth powers of lengths) must stay
/// finite in double, and the distance tree's single-precision boxes must not overflow
/// (float's largest value is 3.4e38); 1e18 leaves room for both.
inline constexpr double kMaxCoordinate = 1e18;

/// Fictitious fingertip coordinates (paper, section 4): (u, v) surface parameters of
/// the orthogonal projection, z signed normal distance (positive outside).
/// `chart` names the chart of the object's atlas that (u, v) refer to (0 on one-chart objects:
/// analytic surfaces, texture, radial and disk charts; docs/mesh-charts.md).
struct SurfaceCoords {
  double u = 0, v = 0, z = 0;
  int chart = 0;
};

/// How a point is related to the object: the exact closest point ("closest"),
/// or the smooth shell map built on interpolated vertex normals ("smooth").
/// On analytic surfaces both are the same map.
enum class ProjectionMode { closest, smooth };

/// Result of projecting a point p (object frame) onto an object.
struct Projection {
  SurfaceCoords coords;       ///< (u, v, z); u, v meaningful only if has_uv
  bool has_uv = false;        ///< false when the object has no (u, v) chart
  Vec3 point = Vec3::Zero();  ///< foot point on the surface
  Vec3 normal = Vec3::Zero(); ///< outward unit normal used for z (p = point + z * normal in closest mode)
  int face = -1;              ///< mesh face of the foot point, -1 on analytic surfaces
  Vec3 barycentric = Vec3::Zero();  ///< barycentric coordinates in that face
  int ties = 1;               ///< how many equally close foot points were found (deterministic choice reported)
};

/// Result of lifting (u, v, z) to space: p = c(u, v) + z * n(u, v).
struct Lifted {
  Vec3 point = Vec3::Zero();        ///< the lifted point p
  Vec3 surface_point = Vec3::Zero();///< c(u, v)
  Vec3 normal = Vec3::Zero();       ///< outward unit normal at c(u, v)
  int face = -1;                    ///< mesh face, -1 on analytic surfaces
  /// 0 where (u, v) is in the chart's covered domain; > 0 (the distance in the chart's units)
  /// where a mesh chart clamped it to its nearest triangle (MeshChart::locate): a point outside
  /// the chart's image, lifted from the nearest point of its border.
  double uv_distance = 0;
};

/// Lifted::uv_distance (ChartLocation::uv_distance) above which (u, v) counts as outside the
/// chart's image; a point inside, located again after rounding, is ~1e-16 away.
inline constexpr double kChartImageTolerance = 1e-12;

/// Domain of a (u, v) chart. u in [u_min, u_max], v in [v_min, v_max).
/// With v_periodic, v is taken modulo (v_max - v_min) into (v_min, v_max].
/// With u_poles, the chart is singular at u = u_min and u = u_max (v undefined there).
struct ChartDomain {
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1;
  bool v_periodic = false;
  bool u_poles = false;
};

/// Axis-aligned box.
struct Box3 {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  double diagonal() const { return (hi - lo).norm(); }
  Vec3 center() const { return 0.5 * (lo + hi); }
};

}  // namespace strata
