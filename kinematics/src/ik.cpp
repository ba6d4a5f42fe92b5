// Closed-form IK of abduction + planar 2R: q1 from the target's azimuth (two choices,
// q1 and q1 + pi), then the planar two-link problem (elbow up / down).
#include "strata/kinematics/ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/kinematics/atan2.hpp"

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

namespace {

// What every branch of one target shares: the abduction angle of the front side, the
// elbow-down q3 and the inputs of the two q2 angles.
struct Core {
  bool abduction_free;
  bool one_elbow;  // fully stretched or folded: both elbows coincide
  double az;       // q1 of the front side (atan2(y, x), or q1_ref on the abduction axis)
  double q3;       // elbow-down q3 (>= 0)
  double rho, w;   // base_angle = atan2(w, rho)
  double s3, c3;   // elbow_offset = atan2(l2 s3, l1 + l2 c3)
};

// False (and the distance out of reach, infinity for a non-finite target) if the target is
// outside the reach shell.
bool solve_core(const Finger& f, const Eigen::Vector3d& target, double q1_ref, Core& c, double& reach_error) {
  const Eigen::Vector3d pb = to_base(f, target);
  const Planar p = planar_of(f, pb);
  const double slack = kReachRel * p.outer;
  const double excess = std::max(p.d - p.outer, p.inner - p.d);
  if (!(excess <= slack)) {  // also catches NaN targets
    reach_error = std::isfinite(excess) ? excess : std::numeric_limits<double>::infinity();
    return false;
  }
  // Within the slack of either boundary the target is taken on it, so that a stretched or
  // folded finger yields one elbow per side instead of two that differ by rounding.
  double d = std::clamp(p.d, p.inner, p.outer);
  if (p.outer - d <= slack) d = p.outer;
  if (d - p.inner <= slack) d = p.inner;
  const double l1 = f.l1, l2 = f.l2;
  // cos q3 from the law of cosines; sin q3 from the factored form, accurate near the shell.
  c.c3 = std::clamp((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
  c.s3 = std::sqrt(std::max(0.0, (p.outer * p.outer - d * d) * (d * d - p.inner * p.inner))) / (2 * l1 * l2);
  c.one_elbow = c.s3 == 0;
  c.q3 = fast_atan2(c.s3, c.c3);
  // Scale of the target's distance from the abduction axis below which q1 is undefined.
  c.abduction_free = p.rho <= 1e-14 * p.outer;
  c.az = c.abduction_free ? q1_ref : fast_atan2(pb.y(), pb.x());
  c.rho = c.abduction_free ? 0.0 : p.rho;
  c.w = p.w;
  return true;
}

// Four atan2 in all: atan2(w, -rho) = pi - atan2(w, rho) and the elbow-up angle offset is the
// negated elbow-down one. base_angle: direction of the target from joint 2 in the finger plane.
double base_angle(const Core& c) { return fast_atan2(c.w, c.rho); }
double elbow_offset(const Finger& f, const Core& c) { return fast_atan2(f.l2 * c.s3, f.l1 + f.l2 * c.c3); }

// One joint's value in a branch: the representative, its limit flag (1e-12 rad of rounding)
// and its margin min(q - q_min, q_max - q). Branches share q1 (per side) and q3 (per elbow),
// so these are computed once per distinct value; the branch's joint margin is the min of its
// three joints' (the same value as joint_margin, which takes the min of the same six numbers).
struct JointValue {
  double q = 0;
  bool ok = false;
  double margin = 0;
};

JointValue joint_value(const Finger& f, int j, double theta) {
  JointValue v;
  v.q = wrap_into(theta, f.q_min[j], f.q_max[j]);
  v.ok = v.q >= f.q_min[j] - kLimitTol && v.q <= f.q_max[j] + kLimitTol;
  v.margin = std::min(v.q - f.q_min[j], f.q_max[j] - v.q);
  return v;
}

}  // namespace

IkBranches ik_branches(const Finger& f, const Eigen::Vector3d& target, double q1_ref) {
  IkBranches out;
  Core c;
  if (!solve_core(f, target, q1_ref, c, out.reach_error)) return out;
  out.abduction_free = c.abduction_free;
  const double base = base_angle(c);
  const double offset = elbow_offset(f, c);
  const JointValue j1[2] = {joint_value(f, 0, c.az), joint_value(f, 0, c.az + kPi)};
  const int elbows = c.one_elbow ? 1 : 2;
  JointValue j3[2] = {joint_value(f, 2, c.q3), {}};
  if (elbows == 2) j3[1] = joint_value(f, 2, -c.q3);
  for (int side = 0; side < 2; ++side) {
    const double dir = side == 0 ? base : kPi - base;  // atan2(w, +-rho)
    for (int elbow = 0; elbow < elbows; ++elbow) {
      const JointValue j2 = joint_value(f, 1, elbow == 0 ? dir - offset : dir + offset);
      const JointValue& a = j1[side];
      const JointValue& b = j3[elbow];
      IkSolution& s = out.solutions[out.count++];
      s.front = side == 0;
      s.elbow_down = elbow == 0;
      s.q = JointVec(a.q, j2.q, b.q);
      s.joint_ok = {a.ok, j2.ok, b.ok};
      s.within_limits = a.ok && j2.ok && b.ok;
      s.margin = std::min(std::min(a.margin, j2.margin), b.margin);
    }
  }
  return out;
}

std::optional<IkSolution> closest_branch(const Finger& f, const Eigen::Vector3d& target, const JointVec& q_ref) {
  Core c;
  double reach_error = 0;
  if (!solve_core(f, target, q_ref[0], c, reach_error)) return std::nullopt;
  // q1 and q3 of every branch first: a branch with either outside the limits is discarded
  // before its q2 is computed, and if every branch is, the two q2 angles are not computed at all.
  const JointValue j1[2] = {joint_value(f, 0, c.az), joint_value(f, 0, c.az + kPi)};
  const int elbows = c.one_elbow ? 1 : 2;
  JointValue j3[2] = {joint_value(f, 2, c.q3), {}};  // j3[1].ok = false: no second elbow
  if (elbows == 2) j3[1] = joint_value(f, 2, -c.q3);
  if (!(j1[0].ok || j1[1].ok) || !(j3[0].ok || j3[1].ok)) return std::nullopt;
  const double base = base_angle(c);
  const double offset = elbow_offset(f, c);
  // The same branches in the same order as ik_branches, the same distance and the same strict
  // comparison as select_branch: the same choice.
  int best_side = -1, best_elbow = -1;
  JointValue best_j2;
  double best_d = std::numeric_limits<double>::infinity();
  for (int side = 0; side < 2; ++side) {
    if (!j1[side].ok) continue;
    const double dir = side == 0 ? base : kPi - base;
    for (int elbow = 0; elbow < elbows; ++elbow) {
      if (!j3[elbow].ok) continue;
      const JointValue j2 = joint_value(f, 1, elbow == 0 ? dir - offset : dir + offset);
      if (!j2.ok) continue;
      const double dist = (JointVec(j1[side].q, j2.q, j3[elbow].q) - q_ref).squaredNorm();
      if (dist < best_d) best_d = dist, best_side = side, best_elbow = elbow, best_j2 = j2;
    }
  }
  if (best_side < 0) return std::nullopt;
  const JointValue& a = j1[best_side];
  const JointValue& b = j3[best_elbow];
  IkSolution s;
  s.q = JointVec(a.q, best_j2.q, b.q);
  s.front = best_side == 0;
  s.elbow_down = best_elbow == 0;
  s.margin = std::min(std::min(a.margin, best_j2.margin), b.margin);
  return s;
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
  const std::optional<IkSolution> s = closest_branch(f, target, q_ref);
  if (!s) return std::nullopt;
  return s->q;
}

JointVec ik(const Finger& f, const Eigen::Vector3d& target, const JointVec& q_ref) {
  if (const std::optional<IkSolution> s = closest_branch(f, target, q_ref)) return s->q;
  // The error path: every branch, for the message.
  const IkBranches b = ik_branches(f, target, q_ref[0]);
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
