#pragma once
// Force closure with Coulomb friction (Algorithm 1, step 6): the Ferrari-Canny epsilon
// metric (L1 version) over the 6-D wrench space. Each contact's friction cone is replaced
// by `edges` unit-normal-force edges f = -n + mu (cos a t1 + sin a t2); the wrench of an
// edge is (f, (x - center) x f / torque_scale). epsilon is the distance from the origin
// to the boundary of the convex hull of all edge wrenches (qhull), 0 if the origin is
// not strictly inside (no force closure).
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata {

/// One point contact on the object, palm frame.
struct GraspContact {
  Vec3 position = Vec3::Zero();  ///< contact point
  Vec3 normal = Vec3::Zero();    ///< outward unit normal of the object there
};

struct GraspQualityOptions {
  double friction = 0.5;      ///< Coulomb coefficient mu > 0
  int cone_edges = 8;         ///< edges of the linearised friction cone (>= 3)
  double torque_scale = 1.0;  ///< length that makes torques commensurate with forces (object radius)
  /// Reference path: qhull's default merged 6-D hull only, no shortcuts (slower; the same
  /// epsilon to rounding, tested). Default: an exact separating-direction test for "no force
  /// closure" first, then an unmerged hull ('Q0') checked to contain every point.
  bool merged_hull = false;
};

/// Ferrari-Canny epsilon of the grasp about `center` (the object's origin); 0 without force
/// closure. Throws strata::Error on bad options (mu <= 0, fewer than 3 edges, non-finite input).
double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Vec3& center,
                             const GraspQualityOptions& options);

/// True if ferrari_canny_epsilon(contacts, center, options) is 0 by its cheap tests alone
/// (too few wrenches, a separating direction, rank < 6), without building a hull; false
/// says nothing. The same tests, so a true here is exactly a 0 there.
bool epsilon_is_zero_without_hull(const std::vector<GraspContact>& contacts, const Vec3& center,
                                  const GraspQualityOptions& options);

/// The edge wrenches used by ferrari_canny_epsilon (6 x contacts*edges), for tests and tools.
Eigen::MatrixXd contact_wrenches(const std::vector<GraspContact>& contacts, const Vec3& center,
                                 const GraspQualityOptions& options);

}  // namespace strata
