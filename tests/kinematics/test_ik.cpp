// Closed-form IK: FK(IK(x)) = x on every branch, branch count against a brute-force scan of
// the joint space, singular cases, joint-limit flags, continuity, errors, and DLS agreement.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "strata/geometry/error.hpp"
#include "strata/kinematics/dls.hpp"
#include "strata/kinematics/ik.hpp"
#include "test_support.hpp"

namespace strata {
namespace {

using test::generic_finger;
using test::kPi;
using test::random_q;
using test::wrapped_distance;

TEST(Ik, FkOfEveryBranchReturnsTheTarget) {
  const Finger f = generic_finger();
  std::mt19937 rng(21);
  double worst = 0;
  int branches = 0;
  for (int k = 0; k < 20000; ++k) {
    const JointVec q = random_q(rng);
    const Eigen::Vector3d x = fingertip(f, q);
    const IkBranches b = ik_branches(f, x);
    ASSERT_GE(b.count, 1);
    bool found_original = false;
    for (const IkSolution& s : b) {
      ASSERT_TRUE(s.q.allFinite());
      worst = std::max(worst, (fingertip(f, s.q) - x).norm());
      found_original = found_original || wrapped_distance(s.q, q) < 1e-7;
      ++branches;
    }
    EXPECT_TRUE(found_original) << "the generating configuration is not among the branches, k = " << k;
  }
  EXPECT_LT(worst, 1e-12) << "worst |FK(IK(x)) - x| = " << worst;
  EXPECT_EQ(branches, 4 * 20000);  // generic points: 4 branches each
}

// Brute force: scan a grid of the whole joint torus, seed a numeric solve from every grid
// point close to the target (one seed per region), and count the distinct solutions found.
std::vector<JointVec> brute_force_solutions(const Finger& f, const Eigen::Vector3d& x) {
  const int n = 90;  // 4 degree grid
  struct Cand { double err; JointVec q; };
  std::vector<Cand> cands;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const JointVec q(-kPi + 2 * kPi * i / n, -kPi + 2 * kPi * j / n, -kPi + 2 * kPi * k / n);
        const double e = (fingertip(f, q) - x).norm();
        if (e < 0.1) cands.push_back({e, q});
      }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.err < b.err; });
  std::vector<JointVec> seeds, sols;
  DlsOptions o;
  o.clamp_to_limits = false;
  const JointVec inf = JointVec::Constant(1e300);
  for (const Cand& c : cands) {
    bool near_seed = false;
    for (const JointVec& s : seeds) near_seed = near_seed || wrapped_distance(s, c.q) < 0.6;
    if (near_seed) continue;
    seeds.push_back(c.q);
    const DlsResult r = ik_dls([&f](const JointVec& q) { return fingertip(f, q); },
                               [&f](const JointVec& q) { return fingertip_jacobian(f, q); }, x, c.q, -inf, inf, o);
    if (!r.converged) continue;
    bool known = false;
    for (const JointVec& s : sols) known = known || wrapped_distance(s, r.q) < 1e-6;
    if (!known) sols.push_back(r.q);
  }
  return sols;
}

TEST(Ik, BranchCountMatchesBruteForceScan) {
  const Finger f = generic_finger();
  std::mt19937 rng(22);
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d x = fingertip(f, random_q(rng));
    const IkBranches b = ik_branches(f, x);
    const std::vector<JointVec> bf = brute_force_solutions(f, x);
    EXPECT_EQ(b.count, static_cast<int>(bf.size())) << "target " << x.transpose();
    for (const JointVec& q : bf) {
      double best = 1e9;
      for (const IkSolution& s : b) best = std::min(best, wrapped_distance(s.q, q));
      EXPECT_LT(best, 1e-7) << "brute-force solution " << q.transpose() << " is not a closed-form branch";
    }
  }
}

TEST(Ik, BranchesRespectLimitFlagsAndRepresentatives) {
  Finger f = generic_finger();
  f.q_min = JointVec(-0.6, -1.2, 0.0);
  f.q_max = JointVec(0.9, 1.0, 2.5);
  std::mt19937 rng(23);
  int inside = 0, outside = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d x = fingertip(f, random_q(rng));
    const IkBranches b = ik_branches(f, x);
    for (const IkSolution& s : b) {
      for (int j = 0; j < 3; ++j) {
        const bool ok = s.q[j] >= f.q_min[j] - 1e-12 && s.q[j] <= f.q_max[j] + 1e-12;
        EXPECT_EQ(s.joint_ok[j], ok);
        // Representative: if some q + 2 pi k is inside the limits, q is inside.
        bool exists = false;
        for (int m = -2; m <= 2; ++m) {
          const double t = s.q[j] + 2 * kPi * m;
          exists = exists || (t >= f.q_min[j] - 1e-12 && t <= f.q_max[j] + 1e-12);
        }
        EXPECT_EQ(exists, ok);
      }
      EXPECT_EQ(s.within_limits, s.joint_ok[0] && s.joint_ok[1] && s.joint_ok[2]);
      EXPECT_NEAR(s.margin, joint_margin(f, s.q), 1e-15);
      (s.within_limits ? inside : outside)++;
    }
    // select_branch: the closest within-limits branch, or -1 iff none is within limits.
    const JointVec ref = random_q(rng);
    const int i = select_branch(b, ref);
    bool any = false;
    for (const IkSolution& s : b) any = any || s.within_limits;
    EXPECT_EQ(i >= 0, any);
    if (i >= 0)
      for (const IkSolution& s : b)
        if (s.within_limits) EXPECT_LE((b.solutions[i].q - ref).norm(), (s.q - ref).norm() + 1e-15);
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 1000);
}

TEST(Ik, SingularStretchedAndFolded) {
  const Finger f = generic_finger();
  std::mt19937 rng(24);
  for (int k = 0; k < 200; ++k) {
    JointVec q = random_q(rng);
    for (double q3 : {0.0, kPi}) {
      q[2] = q3;
      const Eigen::Vector3d x = fingertip(f, q);
      const IkBranches b = ik_branches(f, x);
      EXPECT_EQ(b.count, 2) << "stretched/folded: one elbow per side";
      for (const IkSolution& s : b) {
        EXPECT_LT((fingertip(f, s.q) - x).norm(), 1e-12);
        EXPECT_LT(std::abs(test::wrap(s.q[2] - q3)), 1e-6);
      }
    }
  }
}

TEST(Ik, SingularOnAbductionAxisUsesReference) {
  const Finger f = generic_finger();
  for (double h : {-1.0, -0.3, 0.6, 1.2}) {
    const Eigen::Vector3d x = f.base_position + f.base_rotation * Eigen::Vector3d(0, 0, f.l0 + h);
    const IkBranches b = ik_branches(f, x, 0.4);
    EXPECT_TRUE(b.abduction_free);
    ASSERT_GE(b.count, 2);
    for (const IkSolution& s : b) {
      EXPECT_TRUE(s.q.allFinite());
      EXPECT_LT((fingertip(f, s.q) - x).norm(), 1e-12);
      EXPECT_TRUE(std::abs(test::wrap(s.q[0] - 0.4)) < 1e-15 || std::abs(test::wrap(s.q[0] - 0.4 - kPi)) < 1e-15);
    }
  }
}

TEST(Ik, OutOfReachGivesErrorNotNan) {
  const Finger f = generic_finger();
  const Eigen::Vector3d joint2 = f.base_position + f.base_rotation * Eigen::Vector3d(0, 0, f.l0);
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  // Too far by 0.25.
  const Eigen::Vector3d far = joint2 + (f.l1 + f.l2 + 0.25) * dir;
  const IkBranches b = ik_branches(f, far);
  EXPECT_EQ(b.count, 0);
  EXPECT_NEAR(b.reach_error, 0.25, 1e-12);
  EXPECT_NEAR(reach_excess(f, far), 0.25, 1e-12);
  EXPECT_FALSE(try_ik(f, far, f.q_home).has_value());
  try {
    ik(f, far);
    FAIL() << "no error for an unreachable target";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("out of reach by 0.25"), std::string::npos) << m;
    EXPECT_NE(m.find("generic"), std::string::npos) << m;
  }
  // Too close to joint 2 (inner radius |l1 - l2| = 0.25): at 0.1 from it.
  const Eigen::Vector3d near = joint2 + 0.1 * dir;
  EXPECT_NEAR(ik_branches(f, near).reach_error, 0.15, 1e-12);
  try {
    ik(f, near);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too close"), std::string::npos) << e.what();
  }
  // Just inside the shell: solutions, exact.
  const Eigen::Vector3d edge = joint2 + (f.l1 + f.l2 - 1e-9) * dir;
  EXPECT_LT((fingertip(f, ik(f, edge)) - edge).norm(), 1e-12);
  // Non-finite targets.
  const Eigen::Vector3d bad(std::nan(""), 0, 0);
  EXPECT_EQ(ik_branches(f, bad).count, 0);
  EXPECT_THROW(ik(f, bad), Error);
}

TEST(Ik, ReachableOnlyOutsideLimitsNamesTheJoint) {
  Finger f = generic_finger();
  f.q_min = JointVec(-0.3, -1.0, 0.0);
  f.q_max = JointVec(0.3, 1.0, 2.5);
  // Abduction 1.0 rad (57.3 deg) is outside [-0.3, 0.3]; the back branch (1.0 - pi) too.
  const Eigen::Vector3d x = fingertip(f, JointVec(1.0, 0.2, 0.8));
  const IkBranches b = ik_branches(f, x);
  ASSERT_EQ(b.count, 4);
  EXPECT_EQ(select_branch(b, f.q_home), -1);
  try {
    ik(f, x);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("outside the joint limits"), std::string::npos) << m;
    EXPECT_NE(m.find("q1 = 57.296 deg"), std::string::npos) << m;
    EXPECT_NE(m.find("40.107 deg beyond"), std::string::npos) << m;  // 57.296 - 17.189
  }
}

TEST(Ik, TrackerFollowsOneBranchAlongATrajectory) {
  const Finger f = generic_finger();
  // A smooth joint trajectory on the front / elbow-down branch (q3 >= 0.4 throughout).
  auto qt = [](double t) {
    return JointVec(0.8 * std::sin(t), -0.3 + 0.5 * std::cos(1.3 * t), 0.4 + 0.9 * std::pow(std::sin(0.7 * t), 2));
  };
  // Started on either elbow, the tracker must stay on that elbow (limits allow both).
  for (bool elbow_down : {true, false}) {
    const IkBranches b0 = ik_branches(f, fingertip(f, qt(0)));
    const IkSolution* start = nullptr;
    for (const IkSolution& s : b0)
      if (s.front && s.elbow_down == elbow_down) start = &s;
    ASSERT_NE(start, nullptr);
    BranchTracker tr(f, start->q);
    JointVec prev = tr.q();
    double worst_jump = 0, worst_fk = 0;
    for (int k = 1; k <= 2000; ++k) {
      const double t = 0.005 * k;
      const Eigen::Vector3d x = fingertip(f, qt(t));
      const JointVec& q = tr.step(x);
      worst_jump = std::max(worst_jump, (q - prev).norm());
      worst_fk = std::max(worst_fk, (fingertip(f, q) - x).norm());
      prev = q;
      EXPECT_EQ(q[2] > 0, elbow_down) << "t = " << t;
      if (elbow_down) EXPECT_LT((q - qt(t)).norm(), 1e-9) << "t = " << t;
    }
    EXPECT_LT(worst_jump, 0.05) << "the tracker jumped between branches";
    EXPECT_LT(worst_fk, 1e-12);
  }
}

TEST(Dls, AgreesWithClosedFormNearby) {
  Finger f = generic_finger();
  f.q_min = JointVec(-1.5, -1.5, 0.05);
  f.q_max = JointVec(1.5, 1.5, 2.8);
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> u(0, 1), pert(-0.3, 0.3);
  int converged = 0;
  for (int k = 0; k < 2000; ++k) {
    JointVec q;
    for (int j = 0; j < 3; ++j) q[j] = f.q_min[j] + 0.1 + (f.q_max[j] - f.q_min[j] - 0.2) * u(rng);
    const Eigen::Vector3d x = fingertip(f, q);
    const DlsResult r = ik_dls(f, x, q + JointVec(pert(rng), pert(rng), pert(rng)));
    if (!r.converged) continue;
    ++converged;
    EXPECT_LT((fingertip(f, r.q) - x).norm(), 1e-12);
    // The numeric solution is one of the closed-form branches.
    const IkBranches b = ik_branches(f, x);
    double best = 1e9;
    for (const IkSolution& s : b) best = std::min(best, wrapped_distance(s.q, r.q));
    EXPECT_LT(best, 1e-8);
  }
  EXPECT_GT(converged, 1900);
}

}  // namespace
}  // namespace strata
