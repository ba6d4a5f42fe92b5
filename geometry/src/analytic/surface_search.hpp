#pragma once
// Private: the precomputed patch hierarchy behind Surface::project (see surface_project.cpp)
// and the local Newton/Levenberg-Marquardt solver on the squared distance.
#include <memory>
#include <vector>

#include "strata/geometry/surface.hpp"

namespace strata {

/// One (u, v) rectangle of the chart with a bounding sphere and a cone holding all its normals.
struct SearchPatch {
  Vec3 centre = Vec3::Zero();  ///< c(u, v) at the patch centre (a surface point: its distance is an upper bound)
  double radius = 0;           ///< every surface point of the patch lies within radius of centre
  Vec3 axis = Vec3::Zero();    ///< outward normal at the centre
  double half_angle = 0;       ///< every normal of the patch is within half_angle of axis
  double cos_half = 1, sin_half = 0;  ///< of min(half_angle, pi/2), for the cone test
  double u = 0, v = 0;         ///< the centre's parameters (Newton seed)
};

struct Surface::SearchIndex {
  int n_super_u = 0, n_super_v = 0;  ///< coarse grid of super-patches
  int n_child_u = 0, n_child_v = 0;  ///< children per super-patch
  std::vector<SearchPatch> supers;   ///< row-major (u, v)
  std::vector<SearchPatch> children; ///< children of super k at [k * n_child_u * n_child_v, ...)
  double scale = 1;                  ///< bounding-box diagonal: the length unit of all tolerances
  Vec3 pole[2], pole_normal[2];      ///< south (u = -pi/2) and north (u = +pi/2) poles
};

namespace detail {

/// Builds the search index of s (scale = bounding-box diagonal).
std::shared_ptr<const Surface::SearchIndex> build_search_index(const Surface& s, double scale);

/// A stationary point of |c(u, v) - p|^2 found by the local solver.
struct FootPoint {
  double u = 0, v = 0;
  Vec3 c = Vec3::Zero(), n = Vec3::Zero();
  double dist = 0;         ///< |p - c|
  bool converged = false;  ///< the last step was below the tolerance
};

/// Safeguarded Newton (Levenberg-Marquardt) from (u, v) on the squared distance to p;
/// steps across the seam and over the poles; snaps to a pole when within 1e-12 of it.
FootPoint refine_foot(const Surface& s, const Vec3& p, double u, double v, double scale);

/// Brings (u, v) back into the chart: over a pole u -> +-pi - u, v -> v + pi; v into (-pi, pi].
void wrap_chart(double& u, double& v);

}  // namespace detail
}  // namespace strata
