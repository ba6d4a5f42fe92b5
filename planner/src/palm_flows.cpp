#include "strata/planner/palm_flows.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "strata/geometry/error.hpp"

namespace strata {

Mat3 axis_rotation(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 R = Mat3::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  R(i, i) = c;
  R(i, j) = -s;
  R(j, i) = s;
  R(j, j) = c;
  return R;
}

Mat3 axis_angle_rotation(const Vec3& axis, double angle) {
  const double n = axis.norm();
  require(n > 0 && std::isfinite(n), "rotation axis must be a finite non-zero vector");
  return Eigen::AngleAxisd(angle, axis / n).toRotationMatrix();
}

Vec3 palm_flow_angles(const Mat3& R) {
  // R = Rz(c) Ry(b) Rx(a): third row is (-sin b, cos b sin a, cos b cos a),
  // first column is cos b (cos c, sin c, .).
  const double b = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double a = std::atan2(R(2, 1), R(2, 2));
  const double c = std::atan2(R(1, 0), R(0, 0));
  return {a, b, c};
}

Mat3 palm_flow_rotation(const Vec3& angles) {
  return axis_rotation(2, angles.z()) * axis_rotation(1, angles.y()) * axis_rotation(0, angles.x());
}

double rotation_distance(const Mat3& A, const Mat3& B) {
  // atan2 of (|axis part|, trace part) keeps full accuracy near 0 and pi.
  const Mat3 D = A.transpose() * B;
  const Vec3 w(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
  return std::atan2(0.5 * w.norm(), 0.5 * (D.trace() - 1));
}

LocalStep make_local_step(const Vec3& axis, double angle, const Vec3& translation, double fraction) {
  LocalStep step;
  step.fraction = fraction;
  step.rotation_flows = palm_flow_angles(axis_angle_rotation(axis, fraction * angle));
  step.translation = fraction * translation;
  return step;
}

}  // namespace strata
