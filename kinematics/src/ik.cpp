// Closed-form IK of abduction + planar 2R: q1 from the target's azimuth (two choices,
// q1 and q1 + pi), then the planar two-link problem (elbow up / down).
#include "strata/kinematics/ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>

#include "strata/geometry/error.hpp"

namespace strata {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
// Joint-limit flags accept this much rounding (rad): a limit reached exactly by
// construction must not flicker between inside and outside.
constexpr double kLimitTol = 1e-12;
// Relative slack of the reach shell: targets this close outside are clamped onto it.
constexpr double kReachRel = 1e-12;

// Representative theta + 2 pi k inside [lo, hi] if one exists, else the one nearest to it.
// The spans are <= 2 pi and the angles come from atan2 sums (|theta| < 3 pi), so a few
// additions replace fmod (this is on the hot path of every solve).
double wrap_into(double theta, double lo, double hi) {
  if (theta >= lo && theta <= hi) return theta;  // the common case
  double t = theta;
  while (t < lo) t += kTwoPi;
  while (t - kTwoPi >= lo) t -= kTwoPi;
  // Now lo <= t < lo + 2 pi.
  if (t <= hi) return t;
  const double below = t - kTwoPi;  // below lo
  return (t - hi) <= (lo - below) ? t : below;
}

// Planar distance from joint 2 and the reach shell [inner, outer].
struct Planar {
  double rho, w, d, inner, outer;
};

Planar planar_of(const Finger& f, const Eigen::Vector3d& pb) {
  Planar p;
  // sqrt rather than hypot: hypot's overflow protection costs ~20 ns and lengths are O(1).
  p.rho = std::sqrt(pb.x() * pb.x() + pb.y() * pb.y());
  p.w = f.l0 - pb.z();  // depth below joint 2, along -z of the base
  p.d = std::sqrt(p.rho * p.rho + p.w * p.w);
  p.inner = std::abs(f.l1 - f.l2);
  p.outer = f.l1 + f.l2;
  return p;
}

void finish(const Finger& f, IkSolution& s) {
  for (int j = 0; j < 3; ++j) {
    s.q[j] = wrap_into(s.q[j], f.q_min[j], f.q_max[j]);
    s.joint_ok[j] = s.q[j] >= f.q_min[j] - kLimitTol && s.q[j] <= f.q_max[j] + kLimitTol;
  }
  s.within_limits = s.joint_ok[0] && s.joint_ok[1] && s.joint_ok[2];
  s.margin = joint_margin(f, s.q);
}

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", rad * 180 / kPi);
  return buf;
}

std::string vec(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

double reach_excess(const Finger& f, const Eigen::Vector3d& target) {
  const Planar p = planar_of(f, to_base(f, target));
  return std::max(p.d - p.outer, p.inner - p.d);
}

IkBranches ik_branches(const Finger& f, const Eigen::Vector3d& target, double q1_ref) {
  IkBranches out;
  const Eigen::Vector3d pb = to_base(f, target);
  const Planar p = planar_of(f, pb);
  const double slack = kReachRel * p.outer;
  const double excess = std::max(p.d - p.outer, p.inner - p.d);
  if (!(excess <= slack)) {  // also catches NaN targets
    out.reach_error = std::isfinite(excess) ? excess : std::numeric_limits<double>::infinity();
    return out;
  }
  // Within the slack of either boundary the target is taken on it, so that a stretched or
  // folded finger yields one elbow per side instead of two that differ by rounding.
  double d = std::clamp(p.d, p.inner, p.outer);
  if (p.outer - d <= slack) d = p.outer;
  if (d - p.inner <= slack) d = p.inner;
  const double l1 = f.l1, l2 = f.l2;
  // cos q3 from the law of cosines; sin q3 from the factored form, accurate near the shell.
  const double c3 = std::clamp((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
  const double s3 = std::sqrt(std::max(0.0, (p.outer * p.outer - d * d) * (d * d - p.inner * p.inner))) / (2 * l1 * l2);
  const bool one_elbow = s3 == 0;  // fully stretched or folded: both elbows coincide
  const double q3 = std::atan2(s3, c3);

  // Scale of the target's distance from the abduction axis below which q1 is undefined.
  out.abduction_free = p.rho <= 1e-14 * p.outer;
  const double az = out.abduction_free ? q1_ref : std::atan2(pb.y(), pb.x());
  const double rho = out.abduction_free ? 0.0 : p.rho;

  // Four atan2 in all: atan2(w, -rho) = pi - atan2(w, rho) and the elbow-up angle offset is
  // the negated elbow-down one.
  const double base_angle = std::atan2(p.w, rho);
  const double elbow_offset = std::atan2(l2 * s3, l1 + l2 * c3);
  for (int side = 0; side < 2; ++side) {
    const double q1 = side == 0 ? az : az + kPi;
    const double dir = side == 0 ? base_angle : kPi - base_angle;  // atan2(w, +-rho)
    for (int elbow = 0; elbow < (one_elbow ? 1 : 2); ++elbow) {
      IkSolution& s = out.solutions[out.count++];
      s.front = side == 0;
      s.elbow_down = elbow == 0;
      s.q = elbow == 0 ? JointVec(q1, dir - elbow_offset, q3) : JointVec(q1, dir + elbow_offset, -q3);
      finish(f, s);
    }
  }
  return out;
}

int select_branch(const IkBranches& b, const JointVec& q_prev) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < b.count; ++i) {
    if (!b.solutions[i].within_limits) continue;
    const double dist = (b.solutions[i].q - q_prev).squaredNorm();
    if (dist < best_d) best_d = dist, best = i;
  }
  return best;
}

std::optional<JointVec> try_ik(const Finger& f, const Eigen::Vector3d& target, const JointVec& q_ref) {
  const IkBranches b = ik_branches(f, target, q_ref[0]);
  const int i = select_branch(b, q_ref);
  if (i < 0) return std::nullopt;
  return b.solutions[i].q;
}

JointVec ik(const Finger& f, const Eigen::Vector3d& target, const JointVec& q_ref) {
  const IkBranches b = ik_branches(f, target, q_ref[0]);
  const int i = select_branch(b, q_ref);
  if (i >= 0) return b.solutions[i].q;
  std::ostringstream msg;
  msg << "inverse kinematics of finger \"" << f.name << "\": target " << vec(target) << " (palm frame) ";
  if (b.count == 0) {
    const Planar p = planar_of(f, to_base(f, target));
    if (!std::isfinite(b.reach_error)) {
      msg << "is not a finite point";
    } else if (p.d > p.outer) {
      msg << "is out of reach by " << b.reach_error << ": it is " << p.d
          << " from the first flexion joint, the fingertip reaches at most " << p.outer;
    } else {
      msg << "is too close to the first flexion joint by " << b.reach_error << ": it is " << p.d
          << " from it, the fingertip reaches no closer than " << p.inner;
    }
    throw Error(msg.str());
  }
  // Every branch violates a limit: report the branch that violates least, joint by joint.
  int best = 0;
  for (int k = 1; k < b.count; ++k)
    if (b.solutions[k].margin > b.solutions[best].margin) best = k;
  const IkSolution& s = b.solutions[best];
  msg << "is reachable only outside the joint limits; the closest branch ("
      << (s.front ? "front" : "back") << ", elbow " << (s.elbow_down ? "down" : "up") << ") needs";
  for (int j = 0; j < 3; ++j) {
    if (s.joint_ok[j]) continue;
    const double over = s.q[j] > f.q_max[j] ? s.q[j] - f.q_max[j] : f.q_min[j] - s.q[j];
    msg << " q" << j + 1 << " = " << deg(s.q[j]) << " deg (limits [" << deg(f.q_min[j]) << ", "
        << deg(f.q_max[j]) << "] deg, " << deg(over) << " deg beyond)";
  }
  throw Error(msg.str());
}

JointVec ik(const Finger& f, const Eigen::Vector3d& target) { return ik(f, target, f.q_home); }

}  // namespace strata
