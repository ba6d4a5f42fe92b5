#pragma once
// Closed-form inverse kinematics ("inverse geometry", Algorithm 1 step 7) of a finger
// (finger.hpp): every branch, flagged for joint limits, and branch selection along a
// trajectory. Tolerances and singular cases: docs/kinematics.md.
#include <Eigen/Core>
#include <array>
#include <optional>

#include "strata/kinematics/finger.hpp"

namespace strata {

/// One IK solution. q is the representative (q_j + 2 pi k) closest to the joint's limit interval.
struct IkSolution {
  JointVec q = JointVec::Zero();
  bool front = true;       ///< q1 = atan2(y, x) (true) or atan2(y, x) + pi (reaching backwards)
  bool elbow_down = true;  ///< q3 >= 0 (true) or q3 < 0
  std::array<bool, 3> joint_ok{true, true, true};  ///< joint j within its limits
  bool within_limits = true;  ///< all joint_ok
  double margin = 0;          ///< joint_margin(finger, q) (rad), negative if outside
};

/// All distinct branches of one target: up to 4 (front/back x elbow up/down); fewer when
/// they coincide (fully stretched or folded: q3 = 0 or pi).
struct IkBranches {
  std::array<IkSolution, 4> solutions;
  int count = 0;
  bool abduction_free = false;  ///< target on the abduction axis: q1 is arbitrary (q1_ref was used)
  double reach_error = 0;       ///< > 0: distance (length units) by which the target is out of reach

  const IkSolution* begin() const { return solutions.data(); }
  const IkSolution* end() const { return solutions.data() + count; }
};

/// Signed distance of a palm-frame target outside the finger's reachable shell (ignoring joint
/// limits): <= 0 reachable, > 0 out of reach by that much (too far or too close to joint 2).
double reach_excess(const Finger& finger, const Eigen::Vector3d& target);

/// Every IK branch for a palm-frame target, each flagged for joint limits. Never throws, never NaN:
/// out of reach gives count = 0 and reach_error > 0. q1_ref is used for q1 when the target is on
/// the abduction axis. Targets within 1e-12 (l1 + l2) of the shell boundary are taken on it.
IkBranches ik_branches(const Finger& finger, const Eigen::Vector3d& target, double q1_ref = 0);

/// Index of the within-limits branch closest (Euclidean in q) to q_prev, or -1 if none.
int select_branch(const IkBranches& branches, const JointVec& q_prev);

/// The branch select_branch(ik_branches(finger, target, q_ref[0]), q_ref) picks, identical to it,
/// or nullopt if no branch is within the limits (or the target is out of reach). Cheaper: the
/// discarded branches are not built (the tracked hot path of the planner and the realisation).
std::optional<IkSolution> closest_branch(const Finger& finger, const Eigen::Vector3d& target, const JointVec& q_ref);

/// Non-throwing IK: the within-limits branch closest to q_ref (branch continuity), or nullopt.
std::optional<JointVec> try_ik(const Finger& finger, const Eigen::Vector3d& target, const JointVec& q_ref);

/// IK with branch continuity: the within-limits branch closest to q_ref. Throws strata::Error
/// saying how far the target is out of reach, or which joint limit every branch violates and by how much.
JointVec ik(const Finger& finger, const Eigen::Vector3d& target, const JointVec& q_ref);

/// IK from the home configuration: ik(finger, target, finger.q_home).
JointVec ik(const Finger& finger, const Eigen::Vector3d& target);

/// Follows a trajectory: each solve picks the branch closest to the previous solution.
class BranchTracker {
 public:
  /// Starts from q_start (e.g. the home configuration or the previous sample's joints).
  BranchTracker(const Finger& finger, const JointVec& q_start) : finger_(&finger), q_(q_start) {}
  /// Solves for the next target (throws like ik()) and remembers the result.
  const JointVec& step(const Eigen::Vector3d& target) { q_ = ik(*finger_, target, q_); return q_; }
  /// The last solution.
  const JointVec& q() const { return q_; }

 private:
  const Finger* finger_;
  JointVec q_;
};

}  // namespace strata
