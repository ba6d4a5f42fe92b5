// Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e, step-limited, clamped to limits.
#include "strata/kinematics/dls.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "strata/geometry/error.hpp"

namespace strata {

DlsResult ik_dls(const std::function<Eigen::Vector3d(const JointVec&)>& fk,
                 const std::function<Eigen::Matrix3d(const JointVec&)>& jacobian,
                 const Eigen::Vector3d& target, const JointVec& q0, const JointVec& q_min,
                 const JointVec& q_max, const DlsOptions& o) {
  require(target.allFinite() && q0.allFinite(), "ik_dls: target and start configuration must be finite");
  require(o.damping >= 0 && o.max_iterations > 0 && o.max_step > 0,
          "ik_dls: damping >= 0, max_iterations > 0 and max_step > 0 expected");
  DlsResult r;
  r.q = o.clamp_to_limits ? JointVec(q0.cwiseMax(q_min).cwiseMin(q_max)) : q0;
  Eigen::Vector3d e = target - fk(r.q);
  r.error = e.norm();
  const double lambda2 = o.damping * o.damping;
  while (r.error >= o.tolerance && r.iterations < o.max_iterations) {
    const Eigen::Matrix3d j = jacobian(r.q);
    const Eigen::Matrix3d a = j * j.transpose() + lambda2 * Eigen::Matrix3d::Identity();
    Eigen::Vector3d dq = j.transpose() * a.ldlt().solve(e);
    const double n = dq.norm();
    if (!std::isfinite(n)) break;
    if (n > o.max_step) dq *= o.max_step / n;
    // Backtracking: halve the step until the error decreases (DLS may overshoot far from
    // the solution, and clamping to the limits may turn a good step into a bad one).
    bool improved = false;
    JointVec q;
    Eigen::Vector3d e_new;
    for (int halving = 0; halving < 30 && !improved; ++halving, dq *= 0.5) {
      q = r.q + dq;
      if (o.clamp_to_limits) q = q.cwiseMax(q_min).cwiseMin(q_max);
      e_new = target - fk(q);
      improved = e_new.norm() < r.error;
    }
    ++r.iterations;
    if (!improved) break;  // a limit or a singularity blocks the way
    r.q = q, e = e_new, r.error = e_new.norm();
  }
  r.converged = r.error < o.tolerance;
  return r;
}

DlsResult ik_dls(const Finger& f, const Eigen::Vector3d& target, const JointVec& q0, const DlsOptions& o) {
  return ik_dls([&f](const JointVec& q) { return fingertip(f, q); },
                [&f](const JointVec& q) { return fingertip_jacobian(f, q); }, target, q0, f.q_min, f.q_max,
                o);
}

}  // namespace strata
