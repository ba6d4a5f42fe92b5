// FK against an independent chain composition, and the analytic Jacobian against central
// finite differences and against exact forward-mode derivatives (Eigen AutoDiff).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "strata/kinematics/finger.hpp"
#include "test_support.hpp"

namespace strata {
namespace {

using test::generic_finger;
using test::random_q;

// Independent FK: composes the joint rotations as matrices, templated for AutoDiff.
template <class T>
Eigen::Matrix<T, 3, 1> chain_fk(const Finger& f, const Eigen::Matrix<T, 3, 1>& q) {
  using V = Eigen::Matrix<T, 3, 1>;
  using M = Eigen::Matrix<T, 3, 3>;
  auto rz = [](T a) { M m; m << cos(a), -sin(a), T(0), sin(a), cos(a), T(0), T(0), T(0), T(1); return m; };
  auto ry = [](T a) { M m; m << cos(a), T(0), sin(a), T(0), T(1), T(0), -sin(a), T(0), cos(a); return m; };
  const V ex(T(1), T(0), T(0)), ez(T(0), T(0), T(1));
  const V local = rz(q[0]) * (ez * T(f.l0) + ry(q[1]) * (ex * T(f.l1) + ry(q[2]) * (ex * T(f.l2))));
  return f.base_position.cast<T>() + f.base_rotation.cast<T>() * local;
}

TEST(FingerFk, MatchesChainCompositionAndFrames) {
  const Finger f = generic_finger();
  std::mt19937 rng(11);
  for (int k = 0; k < 1000; ++k) {
    const JointVec q = random_q(rng);
    const Eigen::Vector3d p = fingertip(f, q);
    EXPECT_LT((p - chain_fk<double>(f, q)).norm(), 1e-14);
    const FingerFrames fr = joint_frames(f, q);
    EXPECT_LT((fr.frames[3].translation() - p).norm(), 1e-14);
    EXPECT_LT((fr.frames[0].translation() - f.base_position).norm(), 1e-15);
    // Link lengths between consecutive joint frames.
    EXPECT_NEAR((fr.frames[1].translation() - fr.frames[0].translation()).norm(), f.l0, 1e-14);
    EXPECT_NEAR((fr.frames[2].translation() - fr.frames[1].translation()).norm(), f.l1, 1e-14);
    EXPECT_NEAR((fr.frames[3].translation() - fr.frames[2].translation()).norm(), f.l2, 1e-14);
    // The flexion axes are the rotated y axis: y of frames 1, 2 equals y of frame 0.
    EXPECT_LT((fr.frames[1].linear().col(1) - fr.frames[0].linear().col(1)).norm(), 1e-14);
    EXPECT_LT((fr.frames[0].linear().col(2) - f.base_rotation.col(2)).norm(), 1e-14);
    EXPECT_LT((to_base(f, p) - fingertip_in_base(f, q)).norm(), 1e-14);
  }
}

TEST(FingerFk, ZeroConfigurationPointsAlongBaseX) {
  Finger f = generic_finger();
  const Eigen::Vector3d p = fingertip_in_base(f, JointVec::Zero());
  EXPECT_LT((p - Eigen::Vector3d(f.l1 + f.l2, 0, f.l0)).norm(), 1e-15);
  // Positive flexion curls toward base -z.
  EXPECT_LT(fingertip_in_base(f, JointVec(0, 0.3, 0)).z(), f.l0);
}

TEST(FingerJacobian, MatchesCentralDifferences) {
  const Finger f = generic_finger();
  std::mt19937 rng(12);
  const double h = 1e-5;
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const JointVec q = random_q(rng);
    const Eigen::Matrix3d j = fingertip_jacobian(f, q);
    for (int c = 0; c < 3; ++c) {
      JointVec dq = JointVec::Zero();
      dq[c] = h;
      const Eigen::Vector3d fd = (fingertip(f, q + dq) - fingertip(f, q - dq)) / (2 * h);
      worst = std::max(worst, (fd - j.col(c)).norm());
    }
  }
  EXPECT_LT(worst, 1e-6) << "worst column error " << worst;  // central differences: O(h^2) ~ 1e-10 + rounding
}

TEST(FingerJacobian, MatchesForwardModeDerivativeAlongRandomDirections) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const Finger f = generic_finger();
  std::mt19937 rng(13);
  std::normal_distribution<double> n(0, 1);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const JointVec q = random_q(rng);
    const JointVec dir = JointVec(n(rng), n(rng), n(rng)).normalized();
    Eigen::Matrix<AD, 3, 1> qa;
    for (int i = 0; i < 3; ++i) qa[i] = AD(q[i], Eigen::Matrix<double, 1, 1>::Constant(dir[i]));
    const Eigen::Matrix<AD, 3, 1> p = chain_fk<AD>(f, qa);
    Eigen::Vector3d exact;
    for (int i = 0; i < 3; ++i) exact[i] = p[i].derivatives()[0];
    worst = std::max(worst, (exact - fingertip_jacobian(f, q) * dir).norm());
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(FingerLimits, MarginAndFlags) {
  Finger f = generic_finger();
  f.q_min = JointVec(-0.5, -1, 0);
  f.q_max = JointVec(0.5, 1, 2);
  EXPECT_NEAR(joint_margin(f, JointVec(0, 0, 1)), 0.5, 1e-15);
  EXPECT_NEAR(joint_margin(f, JointVec(0.4, 0, 1)), 0.1, 1e-15);
  EXPECT_NEAR(joint_margin(f, JointVec(0, 0, -0.2)), -0.2, 1e-15);
  EXPECT_TRUE(within_limits(f, JointVec(0.5, -1, 2)));
  EXPECT_FALSE(within_limits(f, JointVec(0.5 + 1e-9, 0, 1)));
  EXPECT_TRUE(within_limits(f, JointVec(0.5 + 1e-9, 0, 1), 1e-8));
}

}  // namespace
}  // namespace strata
