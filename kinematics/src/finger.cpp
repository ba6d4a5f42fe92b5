// Forward kinematics, joint frames, Jacobian and limit helpers of a Finger.
#include "strata/kinematics/finger.hpp"

#include <cmath>
#include <sstream>

#include "strata/geometry/error.hpp"

namespace strata {

Eigen::Vector3d fingertip_in_base(const Finger& f, const JointVec& q) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const double r = f.l1 * c2 + f.l2 * c23;  // distance from the abduction axis
  return {r * c1, r * s1, f.l0 - f.l1 * s2 - f.l2 * s23};
}

Eigen::Vector3d fingertip(const Finger& f, const JointVec& q) {
  return f.base_position + f.base_rotation * fingertip_in_base(f, q);
}

Eigen::Vector3d to_base(const Finger& f, const Eigen::Vector3d& p_palm) {
  return f.base_rotation.transpose() * (p_palm - f.base_position);
}

FingerFrames joint_frames(const Finger& f, const JointVec& q) {
  FingerFrames out;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = f.base_rotation;
  base.translation() = f.base_position;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  out.frames[0] = base * Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ());
  out.frames[1] = out.frames[0] * Eigen::Translation3d(0, 0, f.l0) * Eigen::AngleAxisd(q[1], y);
  out.frames[2] = out.frames[1] * Eigen::Translation3d(f.l1, 0, 0) * Eigen::AngleAxisd(q[2], y);
  out.frames[3] = out.frames[2] * Eigen::Translation3d(f.l2, 0, 0);
  return out;
}

FingerLinks finger_links(const Finger& f, const JointVec& q) {
  // The closed form of joint_frames' origins (FK in the base frame, then to the palm): the
  // collision checks call this for every sample, so no Isometry products.
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const double r3 = f.l1 * c2, r4 = r3 + f.l2 * c23;
  const double z3 = f.l0 - f.l1 * s2, z4 = z3 - f.l2 * s23;
  FingerLinks out;
  out.points[0] = f.base_position;
  out.points[1] = f.base_position + f.base_rotation * Eigen::Vector3d(0, 0, f.l0);
  out.points[2] = f.base_position + f.base_rotation * Eigen::Vector3d(r3 * c1, r3 * s1, z3);
  out.points[3] = f.base_position + f.base_rotation * Eigen::Vector3d(r4 * c1, r4 * s1, z4);
  return out;
}

Eigen::Matrix3d fingertip_jacobian(const Finger& f, const JointVec& q) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const double r = f.l1 * c2 + f.l2 * c23;
  const double dr2 = -f.l1 * s2 - f.l2 * s23, dr3 = -f.l2 * s23;
  Eigen::Matrix3d jb;
  jb << -r * s1, dr2 * c1, dr3 * c1,  //
      r * c1, dr2 * s1, dr3 * s1,     //
      0, -r, -f.l2 * c23;
  return f.base_rotation * jb;
}

double joint_margin(const Finger& f, const JointVec& q) {
  return std::min((q - f.q_min).minCoeff(), (f.q_max - q).minCoeff());
}

bool within_limits(const Finger& f, const JointVec& q, double tol) {
  return ((q - f.q_min).array() >= -tol).all() && ((f.q_max - q).array() >= -tol).all();
}

void validate_finger(const Finger& f) {
  const std::string who = "finger \"" + f.name + "\": ";
  auto finite = [](double x) { return std::isfinite(x); };
  require(f.base_position.allFinite() && f.base_rotation.allFinite(), who + "base pose has non-finite values");
  const double orth = (f.base_rotation.transpose() * f.base_rotation - Eigen::Matrix3d::Identity()).norm();
  require(orth < 1e-9 && f.base_rotation.determinant() > 0,
          who + "base rotation must be a rotation matrix (orthonormal, det +1)");
  require(finite(f.l0) && f.l0 >= 0, who + "l0 must be finite and >= 0, got " + std::to_string(f.l0));
  require(finite(f.l1) && f.l1 > 0, who + "l1 must be finite and > 0, got " + std::to_string(f.l1));
  require(finite(f.l2) && f.l2 > 0, who + "l2 must be finite and > 0, got " + std::to_string(f.l2));
  require(finite(f.tip_radius) && f.tip_radius >= 0,
          who + "tip_radius must be finite and >= 0, got " + std::to_string(f.tip_radius));
  require(finite(f.link_radius) && f.link_radius >= 0,
          who + "link_radius must be finite and >= 0, got " + std::to_string(f.link_radius));
  require(f.link_radius <= f.tip_radius,
          who + "link_radius " + std::to_string(f.link_radius) + " exceeds tip_radius " + std::to_string(f.tip_radius) +
              ": the last link's capsule would pass through the surface at every contact; make the fingertip at "
              "least as wide as the link");
  const double two_pi = 2 * 3.14159265358979323846;
  for (int j = 0; j < 3; ++j) {
    std::ostringstream s;
    s << who << "joint " << j + 1 << ": ";
    require(finite(f.q_min[j]) && finite(f.q_max[j]) && f.q_min[j] < f.q_max[j],
            s.str() + "limits must be finite with min < max");
    require(f.q_max[j] - f.q_min[j] <= two_pi + 1e-12, s.str() + "limit span must be at most 360 degrees");
    require(finite(f.q_home[j]) && f.q_home[j] >= f.q_min[j] && f.q_home[j] <= f.q_max[j],
            s.str() + "home value must lie inside the joint limits");
  }
}

}  // namespace strata
