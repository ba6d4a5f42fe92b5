#include "strata/planner/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/geometry/error.hpp"

namespace strata {

FreeBall tangent_ball(const Object& object, const Vec3& c, double a0, double tolerance) {
  const Vec3 n = object.project(c, ProjectionMode::closest).normal;
  if (!n.allFinite() || !(a0 > 0)) return {};
  double a = a0;
  for (int k = 0; k < 12; ++k, a *= 0.5) {
    const Vec3 centre = c + a * n;
    const double d = object.project(centre, ProjectionMode::closest).coords.z;
    if (d >= a - tolerance) return {centre, d};
  }
  return {};
}

SegmentClearance segment_clearance(const Object& object, const Vec3& a, const Vec3& b, double threshold_a,
                                   double threshold_b, double tolerance, const FreeBall& ball) {
  require(tolerance > 0 && std::isfinite(tolerance), "segment_clearance: tolerance must be finite and > 0");
  SegmentClearance out;
  const double length = (b - a).norm();
  const Box3 box = object.bounds();
  auto point = [&](double t) -> Vec3 { return a + t * (b - a); };
  auto threshold = [&](double t) { return threshold_a + t * (threshold_b - threshold_a); };
  // Evaluated points: parameter, signed distance and foot (a nearby start for the next query).
  // Distances are evaluated lazily: an interval certified by the ball or the box needs none.
  struct Node {
    double t;
    double d = std::numeric_limits<double>::quiet_NaN();
    Projection foot;
  };
  constexpr int kMaxNodes = 96;
  Node nodes[kMaxNodes];
  int count = 0;
  nodes[count++].t = 0;
  nodes[count++].t = 1;
  // Distance at node k (seeded by node `seed`'s foot if it has one); false on a violation.
  auto evaluate = [&](int k, int seed) {
    Node& nd = nodes[k];
    if (!std::isnan(nd.d)) return true;
    const Vec3 p = point(nd.t);
    nd.foot = seed >= 0 && !std::isnan(nodes[seed].d) ? object.project_near(p, nodes[seed].foot, ProjectionMode::closest)
                                                      : object.project(p, ProjectionMode::closest);
    nd.d = nd.foot.coords.z;
    ++out.evaluations;
    if (nd.d < out.distance) out.distance = nd.d, out.point = p;
    if (nd.d < threshold(nd.t) - tolerance) {
      out.clear = false;
      out.distance = nd.d, out.point = p;
      return false;
    }
    return true;
  };
  // Intervals between two nodes, depth first from a (deterministic).
  struct Interval {
    int lo, hi;
  };
  Interval stack[kMaxNodes];
  int top = 0;
  stack[top++] = {0, 1};
  while (top > 0) {
    const Interval iv = stack[--top];
    const double t0 = nodes[iv.lo].t, t1 = nodes[iv.hi].t, span = (t1 - t0) * length;
    const double worst = std::max(threshold(t0), threshold(t1));  // the threshold is affine
    if (ball.radius >= 0) {
      // radius - |p - centre| - threshold is concave along the segment: its minimum over the
      // interval is at an end.
      auto slack = [&](double t) { return ball.radius - (point(t) - ball.centre).norm() - threshold(t); };
      if (slack(t0) >= -tolerance && slack(t1) >= -tolerance) continue;
    }
    // A point outside the bounding box is at least its distance to the box from the object.
    const Vec3 m = point(0.5 * (t0 + t1));
    const double to_box = (m - m.cwiseMax(box.lo).cwiseMin(box.hi)).norm();
    if (to_box - 0.5 * span >= worst - tolerance) continue;
    if (!evaluate(iv.lo, iv.hi) || !evaluate(iv.hi, iv.lo)) return out;
    // Every point p of the interval has d(p) >= max(d0 - |p - p0|, d1 - |p - p1|) >= (d0 + d1 - span) / 2.
    const double d0 = nodes[iv.lo].d, d1 = nodes[iv.hi].d;
    if (0.5 * (d0 + d1 - span) >= worst - tolerance) continue;
    // Small enough: every point is within span / 2 <= tolerance of an end, at >= threshold - 2 tolerance.
    if (0.5 * span <= tolerance || count >= kMaxNodes || top + 2 > kMaxNodes) continue;
    const int mid = count++;
    nodes[mid].t = 0.5 * (t0 + t1);
    if (!evaluate(mid, d0 <= d1 ? iv.lo : iv.hi)) return out;
    stack[top++] = {mid, iv.hi};
    stack[top++] = {iv.lo, mid};
  }
  return out;
}

ClearanceRule moved_between(const FingerLinks& before, const Vec3& p0, const Mat3& R0, const FingerLinks& after,
                            const Vec3& p1, const Mat3& R1) {
  ClearanceRule rule;
  for (std::size_t i = 0; i < 4; ++i)
    rule.moved[i] = (R1.transpose() * (after.points[i] - p1) - R0.transpose() * (before.points[i] - p0)).norm();
  return rule;
}

FingerClearance finger_clearance(const Object& object, const Vec3& p, const Mat3& R, const Finger& finger,
                                 const FingerLinks& links, const ClearanceRule& rule, double tolerance,
                                 const FreeBall& ball) {
  FingerClearance out;
  const Vec3 tip = R.transpose() * (links.points[3] - p);
  if (rule.tip_gap >= 0) {
    const double d = object.project(tip, ProjectionMode::closest).coords.z;
    ++out.evaluations;
    // Plus its own move since the previous sample: the way there stays at >= tip_gap too.
    if (d < finger.tip_radius + rule.tip_gap + rule.moved[3] - tolerance) return {false, 3, d, tip, out.evaluations};
  }
  // Chain distance of each chain point from the fingertip centre, and its threshold.
  const double from_tip[4] = {finger.l0 + finger.l1 + finger.l2, finger.l1 + finger.l2, finger.l2, 0.0};
  auto threshold = [&](std::size_t i) { return finger.link_radius + rule.moved[i] + rule.spread * from_tip[i]; };
  // The contact link next to the fingertip first: that is where links touch most.
  for (int link = 2; link >= 0; --link) {
    const std::size_t a = static_cast<std::size_t>(link), b = a + 1;
    if (from_tip[a] <= from_tip[b]) continue;  // no length (l0 = 0)
    const SegmentClearance c = segment_clearance(object, R.transpose() * (links.points[b] - p),
                                                 R.transpose() * (links.points[a] - p), threshold(b), threshold(a),
                                                 tolerance, ball);
    out.evaluations += c.evaluations;
    if (!c.clear) return {false, link, c.distance, c.point, out.evaluations};
  }
  return out;
}

double segment_distance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-300;
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double bb = d1.dot(d2), denom = a * e - bb * bb;
      s = denom > 0 ? std::clamp((bb * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (bb * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((bb - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

double finger_separation(const Finger& fa, const FingerLinks& la, const Finger& fb, const FingerLinks& lb) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      best = std::min(best, segment_distance(la.points[i], la.points[i + 1], lb.points[j], lb.points[j + 1]) -
                                fa.link_radius - fb.link_radius);
  // The fingertip spheres, against the other finger's links and tip.
  for (int j = 0; j < 3; ++j) {
    best = std::min(best, segment_distance(la.points[3], la.points[3], lb.points[j], lb.points[j + 1]) -
                              fa.tip_radius - fb.link_radius);
    best = std::min(best, segment_distance(lb.points[3], lb.points[3], la.points[j], la.points[j + 1]) -
                              fb.tip_radius - fa.link_radius);
  }
  return std::min(best, (la.points[3] - lb.points[3]).norm() - fa.tip_radius - fb.tip_radius);
}

}  // namespace strata
