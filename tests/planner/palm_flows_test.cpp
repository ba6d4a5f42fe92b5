// Step 4: palm-axis decomposition against Eigen's rotations, and the exact composition of
// local steps.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/planner/palm_flows.hpp"

using namespace strata;

TEST(PalmFlows, AxisRotationsMatchEigen) {
  const Vec3 axes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (int k = 0; k < 3; ++k)
    for (double a : {-2.0, -0.3, 0.0, 0.7, 3.0}) {
      const Mat3 ref = Eigen::AngleAxisd(a, axes[k]).toRotationMatrix();
      EXPECT_LT((axis_rotation(k, a) - ref).norm(), 1e-15);
    }
}

TEST(PalmFlows, DecompositionIsExactForRandomRotations) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> ang(-1.4, 1.4);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 axis(g(rng), g(rng), g(rng));
    const Mat3 R = Eigen::AngleAxisd(ang(rng), axis.normalized()).toRotationMatrix();
    const Vec3 a = palm_flow_angles(R);
    // Performed one after the other with left multiplication: x first, then y, then z.
    Mat3 M = Mat3::Identity();
    M = axis_rotation(0, a.x()) * M;
    M = axis_rotation(1, a.y()) * M;
    M = axis_rotation(2, a.z()) * M;
    EXPECT_LT((M - R).norm(), 1e-14);
    EXPECT_LT((palm_flow_rotation(a) - R).norm(), 1e-14);
  }
}

TEST(PalmFlows, RotationDistanceMatchesAngleAxis) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (double a : {1e-12, 1e-6, 0.3, 2.0, 3.1}) {
    const Vec3 axis = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Mat3 A = Eigen::AngleAxisd(g(rng), Vec3(g(rng), g(rng), g(rng)).normalized()).toRotationMatrix();
    const Mat3 B = Eigen::AngleAxisd(a, axis).toRotationMatrix() * A;
    EXPECT_NEAR(rotation_distance(A, B), a, 1e-12 + 1e-12 * a);
  }
}

TEST(PalmFlows, LocalStepsComposeToTheGoal) {
  const Vec3 axis(1, 1, 1);
  const double angle = 2 * std::numbers::pi;
  const Vec3 t(0.3, -0.2, 0.1);
  // Unequal step sizes, as the planner produces when it halves a step.
  const double fractions[] = {1.0 / 12, 1.0 / 24, 1.0 / 24, 1.0 / 6, 1.0 / 3, 1.0 / 3};
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  double sum = 0;
  for (double f : fractions) {
    const LocalStep s = make_local_step(axis, angle, t, f);
    for (int k = 0; k < 3; ++k) R = axis_rotation(k, s.rotation_flows[k]) * R;
    p += s.translation;
    sum += f;
  }
  ASSERT_NEAR(sum, 1.0, 1e-15);
  const Mat3 goal = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  EXPECT_LT(rotation_distance(R, goal), 1e-12);
  EXPECT_LT((p - t).norm(), 1e-15);
}

TEST(PalmFlows, BadAxisThrows) {
  EXPECT_THROW(axis_angle_rotation(Vec3::Zero(), 1.0), Error);
  EXPECT_THROW(axis_angle_rotation(Vec3(NAN, 0, 0), 1.0), Error);
}
