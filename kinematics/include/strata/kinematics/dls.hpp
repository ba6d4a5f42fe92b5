#pragma once
// Damped-least-squares numeric position IK: the fallback for fingers that are not of the
// closed-form type, and an independent check of ik.hpp in the tests.
#include <Eigen/Core>
#include <functional>

#include "strata/kinematics/finger.hpp"

namespace strata {

struct DlsOptions {
  double damping = 1e-3;     ///< lambda in dq = J^T (J J^T + lambda^2 I)^-1 e (length units)
  double tolerance = 1e-12;  ///< stop when |target - fk(q)| < tolerance
  int max_iterations = 200;  ///< give up after this many steps
  double max_step = 0.5;     ///< largest |dq| per step (rad), keeps the iteration stable
  bool clamp_to_limits = true;  ///< project q onto [q_min, q_max] after each step
};

struct DlsResult {
  JointVec q = JointVec::Zero();
  double error = 0;     ///< final |target - fk(q)|
  int iterations = 0;
  bool converged = false;  ///< error < tolerance
};

/// Generic DLS for any 3-joint position chain given its FK and Jacobian.
DlsResult ik_dls(const std::function<Eigen::Vector3d(const JointVec&)>& fk,
                 const std::function<Eigen::Matrix3d(const JointVec&)>& jacobian,
                 const Eigen::Vector3d& target, const JointVec& q0, const JointVec& q_min,
                 const JointVec& q_max, const DlsOptions& options = {});

/// DLS on a Finger (palm-frame target), starting from q0.
DlsResult ik_dls(const Finger& finger, const Eigen::Vector3d& target, const JointVec& q0,
                 const DlsOptions& options = {});

}  // namespace strata
