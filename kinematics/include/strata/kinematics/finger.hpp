#pragma once
// One finger of the hand: base pose in the palm frame, three revolute joints
// (q1 abduction about the base z axis, then q2, q3 flexion about the rotated y axis),
// links l1, l2 (optional offset l0 along the base z before the first flexion).
// Model only (Pinocchio's model/data split): the joint values are passed in.
// Conventions and figures: docs/kinematics.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace strata {

using JointVec = Eigen::Vector3d;  ///< (q1, q2, q3) in radians

/// A finger whose fingertip is (in its base frame)
///   ( r cos q1, r sin q1, l0 - l1 sin q2 - l2 sin(q2 + q3) ),  r = l1 cos q2 + l2 cos(q2 + q3):
/// at q = 0 the links point along the base x axis; positive flexion curls toward -z.
struct Finger {
  std::string name;                                       ///< label used in messages ("index")
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();///< base origin in the palm frame
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity(); ///< base axes in the palm frame (columns)
  double l0 = 0;   ///< offset along the base z axis before the first flexion joint (>= 0)
  double l1 = 1;   ///< first flexion link (> 0)
  double l2 = 1;   ///< second flexion link, to the fingertip centre (> 0)
  JointVec q_min = JointVec::Constant(-3.14159265358979323846);  ///< lower joint limits (rad)
  JointVec q_max = JointVec::Constant(3.14159265358979323846);   ///< upper joint limits (rad)
  JointVec q_home = JointVec::Zero();  ///< home configuration (rad), inside the limits
  double tip_radius = 0;  ///< fingertip sphere radius; FK gives its centre (contact = centre - radius * normal)
  /// Radius of every link's capsule (collision model; 0: the links are their centre lines).
  /// At most tip_radius when it is > 0: a capsule wider than the fingertip would pass through
  /// the surface at every contact.
  double link_radius = 0;
};

/// The finger's three links as palm-frame segments: base -> joint 2 (the l0 offset, a point
/// when l0 = 0), joint 2 -> joint 3 (l1), joint 3 -> fingertip centre (l2).
struct FingerLinks {
  std::array<Eigen::Vector3d, 4> points;  ///< base, joint 2, joint 3, fingertip centre
};

/// Frames of a finger at q, all in the palm frame: after joint 1 (abduction), at joint 2
/// (first flexion, after the l0 offset), at joint 3, and the fingertip frame (x along link 2).
struct FingerFrames {
  std::array<Eigen::Isometry3d, 4> frames;
};

/// Fingertip (centre) position in the palm frame at joint values q.
Eigen::Vector3d fingertip(const Finger& finger, const JointVec& q);

/// Fingertip position in the finger's base frame at q.
Eigen::Vector3d fingertip_in_base(const Finger& finger, const JointVec& q);

/// The joint frames and the fingertip frame at q (palm frame).
FingerFrames joint_frames(const Finger& finger, const JointVec& q);

/// The link segments at q (palm frame).
FingerLinks finger_links(const Finger& finger, const JointVec& q);

/// Analytic 3x3 Jacobian d fingertip / d q in the palm frame.
Eigen::Matrix3d fingertip_jacobian(const Finger& finger, const JointVec& q);

/// Palm-frame point -> finger base frame.
Eigen::Vector3d to_base(const Finger& finger, const Eigen::Vector3d& p_palm);

/// Smallest distance (rad) of q to its joint limits: min_j min(q_j - q_min_j, q_max_j - q_j);
/// negative when q is outside the limits.
double joint_margin(const Finger& finger, const JointVec& q);

/// True if q_min <= q <= q_max componentwise (tolerance tol in radians).
bool within_limits(const Finger& finger, const JointVec& q, double tol = 0);

/// Throws strata::Error naming the finger and field unless the finger's data are valid
/// (positive lengths, l0 >= 0, q_min < q_max with a span <= 2 pi, home inside limits,
/// rotation orthonormal with det +1, all values finite).
void validate_finger(const Finger& finger);

}  // namespace strata
