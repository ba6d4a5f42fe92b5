#pragma once
// strata::Surface: a closed analytic surface given by a latitude/longitude chart c(u, v),
// u in [-pi/2, pi/2] (poles at u = +-pi/2), v in (-pi, pi] periodic. The concrete shapes
// are in analytic_surfaces.hpp; the design (global search, reach) is in docs/analytic-surfaces.md.
#include <limits>
#include <memory>
#include <string>

#include "strata/geometry/object.hpp"
#include "strata/geometry/types.hpp"

namespace strata {

/// Projection::ties value for a continuum of equally close foot points (a ring around a
/// symmetry axis, or the whole sphere seen from its centre).
inline constexpr int kTiesContinuum = std::numeric_limits<int>::max();

/// c(u, v) and its exact partial derivatives up to second order.
struct SurfaceDerivatives {
  Vec3 c = Vec3::Zero(), c_u = Vec3::Zero(), c_v = Vec3::Zero();
  Vec3 c_uu = Vec3::Zero(), c_uv = Vec3::Zero(), c_vv = Vec3::Zero();
};

/// Local frame at (u, v): the point, its first derivatives and the OUTWARD unit normal
/// (c_v x c_u normalised; at a pole, where c_v = 0, its limit).
struct SurfaceFrame {
  Vec3 c = Vec3::Zero(), c_u = Vec3::Zero(), c_v = Vec3::Zero(), n = Vec3::Zero();
};

/// Principal curvatures with respect to the outward normal: positive where the surface is convex.
struct PrincipalCurvatures {
  double k_max = 0, k_min = 0;
};

class Surface : public Object {
 public:
  ~Surface() override;

  /// c(u, v), exact (no domain check; the formula is evaluated as is).
  virtual Vec3 evaluate(double u, double v) const = 0;
  /// c and its exact first and second partial derivatives at (u, v) (no domain check).
  virtual SurfaceDerivatives derivatives(double u, double v) const = 0;

  /// c, c_u, c_v and the outward unit normal at (u, v); at |u| = pi/2 the normal is the pole limit.
  SurfaceFrame frame(double u, double v) const;
  /// Principal curvatures at (u, v) (not at the poles themselves, where the chart is singular).
  PrincipalCurvatures curvatures(double u, double v) const;

  // Object interface.
  Box3 bounds() const override;
  bool has_chart() const override { return true; }
  ChartDomain domain() const override;
  /// Global closest point; ties resolved by smallest u, then smallest v (v = 0 on a ring).
  Projection project(const Vec3& p, ProjectionMode mode = ProjectionMode::closest) const override;
  /// Newton from previous; kept only if certified by the reach (|z| < reach on its side),
  /// otherwise the global project(p).
  Projection project_near(const Vec3& p, const Projection& previous,
                          ProjectionMode mode = ProjectionMode::closest) const override;
  Lifted lift(const SurfaceCoords& coords, ProjectionMode mode = ProjectionMode::closest) const override;
  /// From the principal curvatures (both modes identical); see docs/analytic-surfaces.md.
  Reach reach(ProjectionMode mode = ProjectionMode::closest) const override;

  struct SearchIndex;  // precomputed patch hierarchy for the global search (surface_project.cpp)

 protected:
  Surface();
  /// Precomputes the search index, bounds and reach; every final class calls it last in its constructor.
  void initialize();

 private:
  std::shared_ptr<const SearchIndex> index_;
  Box3 bounds_;
  Reach reach_;
};

}  // namespace strata
