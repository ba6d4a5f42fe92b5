// The fast closed form (fast_atan2, shared joint values, closest_branch) against references:
// fast_atan2 against long double atan2l and std::atan2's signed zeros; ik_branches against the
// textbook closed form with glibc's atan2 (the implementation before the speed-up, kept here
// verbatim as the reference: same branches, order, flags, values to 1e-12); closest_branch
// against select_branch(ik_branches(...)) bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "strata/kinematics/atan2.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/kinematics/ik.hpp"
#include "test_support.hpp"

namespace strata {
namespace {

using test::generic_finger;
using test::kPi;
using test::random_q;

double ulp_of(double x) { return std::nextafter(std::abs(x), 10.0) - std::abs(x); }

TEST(FastAtan2, WithinTwoUlpOfLongDoubleReference) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1), e(-40, 40);
  double worst = 0;
  for (int k = 0; k < 2000000; ++k) {
    double y = u(rng), x = u(rng);
    if (k % 4 == 1) y *= std::pow(10.0, e(rng)), x *= std::pow(10.0, e(rng));  // wide ratios
    if (k % 4 == 2) y = x * (1 + 1e-3 * u(rng)) * (k % 8 < 4 ? 1 : -1);        // the octant diagonal
    if (k % 4 == 3) y = x * (0.66 + 1e-6 * u(rng));                              // the reduction threshold
    const double f = fast_atan2(y, x);
    const long double ref = atan2l(y, x);
    worst = std::max(worst, static_cast<double>(std::fabs(static_cast<long double>(f) - ref)) / ulp_of(f));
    ASSERT_LE(std::abs(f), kPi);
  }
  EXPECT_LT(worst, 2.0) << "worst error in ulp of the result";  // measured 1.62 ulp
}

TEST(FastAtan2, SignedZerosAndAxesLikeStdAtan2) {
  const double z = 0.0, nz = -0.0, tiny = 1e-310;
  const double cases[][2] = {{z, z},   {nz, z},   {z, nz},  {nz, nz}, {z, -1},   {nz, -1},  {1, z},
                             {-1, z},  {1, nz},   {-1, nz}, {z, 1},   {nz, 1},   {1, 1},    {-1, -1},
                             {tiny, 1}, {1, tiny}, {tiny, -tiny}, {-2.5, -2.5}, {3, -3}};
  for (const auto& c : cases) {
    const double f = fast_atan2(c[0], c[1]), s = std::atan2(c[0], c[1]);
    EXPECT_EQ(f, s) << "atan2(" << c[0] << ", " << c[1] << ")";
    EXPECT_EQ(std::signbit(f), std::signbit(s)) << "atan2(" << c[0] << ", " << c[1] << ")";
  }
}

// The closed form as it was before fast_atan2 (glibc atan2, one finish per branch): the
// regression reference for "same branches, same order, same flags, values within 1e-12".
double ref_wrap(double theta, double lo, double hi) {
  if (theta >= lo && theta <= hi) return theta;
  double t = theta;
  while (t < lo) t += 2 * kPi;
  while (t - 2 * kPi >= lo) t -= 2 * kPi;
  if (t <= hi) return t;
  const double below = t - 2 * kPi;
  return (t - hi) <= (lo - below) ? t : below;
}

IkBranches reference_branches(const Finger& f, const Eigen::Vector3d& target, double q1_ref) {
  IkBranches out;
  const Eigen::Vector3d pb = f.base_rotation.transpose() * (target - f.base_position);
  const double rho0 = std::sqrt(pb.x() * pb.x() + pb.y() * pb.y()), w = f.l0 - pb.z();
  const double d0 = std::sqrt(rho0 * rho0 + w * w), inner = std::abs(f.l1 - f.l2), outer = f.l1 + f.l2;
  const double slack = 1e-12 * outer, excess = std::max(d0 - outer, inner - d0);
  if (!(excess <= slack)) {
    out.reach_error = std::isfinite(excess) ? excess : std::numeric_limits<double>::infinity();
    return out;
  }
  double d = std::clamp(d0, inner, outer);
  if (outer - d <= slack) d = outer;
  if (d - inner <= slack) d = inner;
  const double l1 = f.l1, l2 = f.l2;
  const double c3 = std::clamp((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
  const double s3 = std::sqrt(std::max(0.0, (outer * outer - d * d) * (d * d - inner * inner))) / (2 * l1 * l2);
  const double q3 = std::atan2(s3, c3);
  out.abduction_free = rho0 <= 1e-14 * outer;
  const double az = out.abduction_free ? q1_ref : std::atan2(pb.y(), pb.x());
  const double rho = out.abduction_free ? 0.0 : rho0;
  const double base = std::atan2(w, rho), offset = std::atan2(l2 * s3, l1 + l2 * c3);
  for (int side = 0; side < 2; ++side)
    for (int elbow = 0; elbow < (s3 == 0 ? 1 : 2); ++elbow) {
      IkSolution& s = out.solutions[out.count++];
      s.front = side == 0;
      s.elbow_down = elbow == 0;
      const double q1 = side == 0 ? az : az + kPi, dir = side == 0 ? base : kPi - base;
      s.q = elbow == 0 ? JointVec(q1, dir - offset, q3) : JointVec(q1, dir + offset, -q3);
      for (int j = 0; j < 3; ++j) {
        s.q[j] = ref_wrap(s.q[j], f.q_min[j], f.q_max[j]);
        s.joint_ok[j] = s.q[j] >= f.q_min[j] - 1e-12 && s.q[j] <= f.q_max[j] + 1e-12;
      }
      s.within_limits = s.joint_ok[0] && s.joint_ok[1] && s.joint_ok[2];
      s.margin = joint_margin(f, s.q);
    }
  return out;
}

// Fingers to test on: open limits (every branch valid), the default hand's finger (one
// branch valid), and a generic finger with tight limits.
std::vector<Finger> test_fingers() {
  std::vector<Finger> fs{generic_finger(), load_hand(std::string(STRATA_SOURCE_DIR) + "/data/hands/default.json").fingers[1]};
  Finger tight = generic_finger();
  tight.q_min = JointVec(-0.6, -1.2, 0.0);
  tight.q_max = JointVec(0.9, 1.0, 2.5);
  fs.push_back(tight);
  return fs;
}

// Targets: FK of random joints (reachable), random points around the base (some out of reach),
// the abduction axis, and stretched / folded configurations.
std::vector<Eigen::Vector3d> test_targets(const Finger& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> t;
  const double reach = f.l0 + f.l1 + f.l2;
  for (int k = 0; k < 20000; ++k) t.push_back(fingertip(f, random_q(rng)));
  for (int k = 0; k < 5000; ++k) t.push_back(f.base_position + 1.2 * reach * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  for (int k = 0; k < 200; ++k) {
    JointVec q = random_q(rng);
    q[2] = k % 2 ? 0.0 : kPi;
    t.push_back(fingertip(f, q));
    t.push_back(f.base_position + f.base_rotation * Eigen::Vector3d(0, 0, f.l0 + 1.5 * u(rng)));
  }
  return t;
}

TEST(IkFast, BranchesMatchTheGlibcReference) {
  std::mt19937 rng(32);
  int branches = 0, within = 0;
  double worst = 0;
  for (const Finger& f : test_fingers()) {
    for (const Eigen::Vector3d& x : test_targets(f, rng)) {
      const IkBranches a = ik_branches(f, x, 0.3), r = reference_branches(f, x, 0.3);
      ASSERT_EQ(a.count, r.count) << "target " << x.transpose();
      EXPECT_EQ(a.abduction_free, r.abduction_free);
      EXPECT_EQ(a.reach_error, r.reach_error);
      for (int i = 0; i < a.count; ++i) {
        const IkSolution &s = a.solutions[i], &t = r.solutions[i];
        ASSERT_TRUE(s.q.allFinite());
        EXPECT_EQ(s.front, t.front);
        EXPECT_EQ(s.elbow_down, t.elbow_down);
        worst = std::max({worst, (s.q - t.q).cwiseAbs().maxCoeff(), std::abs(s.margin - t.margin)});
        for (int j = 0; j < 3; ++j)  // a flag may differ only at 1e-12 from the limit's tolerance
          if (s.joint_ok[j] != t.joint_ok[j])
            EXPECT_LT(std::min(std::abs(t.q[j] - (f.q_min[j] - 1e-12)), std::abs(t.q[j] - (f.q_max[j] + 1e-12))), 1e-12);
        EXPECT_EQ(s.within_limits, s.joint_ok[0] && s.joint_ok[1] && s.joint_ok[2]);
        EXPECT_EQ(s.margin, joint_margin(f, s.q));  // bit-identical to the public definition
        ++branches;
        within += s.within_limits;
      }
    }
  }
  EXPECT_LT(worst, 1e-12) << "worst |q - q_ref| or |margin - margin_ref|";  // measured ~2e-15
  EXPECT_GT(branches, 150000);
  EXPECT_GT(within, 20000);
}

TEST(IkFast, ClosestBranchIsSelectBranchBitForBit) {
  std::mt19937 rng(33);
  std::normal_distribution<double> n(0, 0.05);
  int found = 0, none = 0;
  for (const Finger& f : test_fingers()) {
    const std::vector<Eigen::Vector3d> targets = test_targets(f, rng);
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const Eigen::Vector3d& x = targets[k];
      // References near a branch (tracking) and random ones (branch choice far from all).
      JointVec ref = random_q(rng);
      if (k % 2 == 0) {
        const IkBranches b = ik_branches(f, x, ref[0]);
        if (b.count > 0) ref = b.solutions[k / 2 % b.count].q + JointVec(n(rng), n(rng), n(rng));
      }
      const IkBranches b = ik_branches(f, x, ref[0]);
      const int i = select_branch(b, ref);
      const std::optional<IkSolution> c = closest_branch(f, x, ref);
      ASSERT_EQ(c.has_value(), i >= 0) << "target " << x.transpose();
      const std::optional<JointVec> t = try_ik(f, x, ref);
      ASSERT_EQ(t.has_value(), i >= 0);
      if (i < 0) {
        ++none;
        continue;
      }
      ++found;
      const IkSolution& s = b.solutions[i];
      EXPECT_EQ(std::memcmp(c->q.data(), s.q.data(), sizeof(double) * 3), 0) << "target " << x.transpose();
      EXPECT_EQ(std::memcmp(t->data(), s.q.data(), sizeof(double) * 3), 0);
      EXPECT_EQ(c->margin, s.margin);
      EXPECT_EQ(c->front, s.front);
      EXPECT_EQ(c->elbow_down, s.elbow_down);
      EXPECT_TRUE(c->within_limits);
      EXPECT_EQ(c->joint_ok, (std::array<bool, 3>{true, true, true}));
    }
  }
  EXPECT_GT(found, 20000);
  EXPECT_GT(none, 10000);
}

}  // namespace
}  // namespace strata
