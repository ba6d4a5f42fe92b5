#pragma once
// Shared fixtures for the kinematics tests: sample fingers and random helpers.
#include <cmath>
#include <random>

#include "strata/kinematics/finger.hpp"

namespace strata::test {

constexpr double kPi = 3.14159265358979323846;

/// A finger with a generic base pose, an l0 offset and unequal links; limits open (full circle).
inline Finger generic_finger() {
  Finger f;
  f.name = "generic";
  f.base_position = Eigen::Vector3d(0.3, -0.7, 1.1);
  f.base_rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  f.l0 = 0.25;
  f.l1 = 0.9;
  f.l2 = 0.65;
  f.q_min = JointVec::Constant(-kPi);
  f.q_max = JointVec::Constant(kPi);
  f.q_home = JointVec::Zero();
  return f;
}

/// Uniform random joint vector in [-pi, pi)^3.
inline JointVec random_q(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-kPi, kPi);
  return {d(rng), d(rng), d(rng)};
}

/// Angle difference wrapped into (-pi, pi].
inline double wrap(double a) { return std::remainder(a, 2 * kPi); }

/// Distance between joint vectors modulo 2 pi per joint.
inline double wrapped_distance(const JointVec& a, const JointVec& b) {
  return std::sqrt(std::pow(wrap(a[0] - b[0]), 2) + std::pow(wrap(a[1] - b[1]), 2) + std::pow(wrap(a[2] - b[2]), 2));
}

}  // namespace strata::test
