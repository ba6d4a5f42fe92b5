#pragma once
// Reference conversion (Algorithm 1, step 4): a rotation of the object becomes flows
// about the palm's x, y and z axes performed one after the other. The angular velocity is
// expressed in the palm frame (docs/conventions.md), so a flow along phi_x by a turns
// R into Rx(a) R: flows x, then y, then z by (a, b, c) give Rz(c) Ry(b) Rx(a) R.
#include <array>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata {

/// Rotation about palm axis k (0 = x, 1 = y, 2 = z) by angle (radians).
Mat3 axis_rotation(int axis, double angle);

/// Rotation about a (not necessarily unit, non-zero) axis by angle (Rodrigues).
Mat3 axis_angle_rotation(const Vec3& axis, double angle);

/// Angles (a, b, c) with Rz(c) Ry(b) Rx(a) == R (exact up to rounding, about 1e-15),
/// b in [-pi/2, pi/2]. The decomposition is well conditioned while |b| < pi/2 - 0.1,
/// which holds for rotations by less than about 80 degrees.
Vec3 palm_flow_angles(const Mat3& R);

/// Rz(c) Ry(b) Rx(a) for angles = (a, b, c): the rotation the three flows perform.
Mat3 palm_flow_rotation(const Vec3& angles);

/// Geodesic angle between two rotations (radians), accurate also for tiny angles.
double rotation_distance(const Mat3& A, const Mat3& B);

/// One local manipulation step of the goal: rotation Rot(axis, fraction * angle) then
/// translation fraction * translation, as palm-axis flows.
struct LocalStep {
  double fraction = 0;              ///< share of the whole goal (all steps sum to 1)
  Vec3 rotation_flows = Vec3::Zero();  ///< (phi_x, phi_y, phi_z) deltas, performed x, y, z
  Vec3 translation = Vec3::Zero();  ///< (p_x, p_y, p_z) deltas, performed after the rotation
};

/// The local step for one fraction of the goal Rot(axis, angle) composed with translation.
LocalStep make_local_step(const Vec3& axis, double angle, const Vec3& translation, double fraction);

}  // namespace strata
