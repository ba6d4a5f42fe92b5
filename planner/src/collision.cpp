#include "strata/planner/collision.hpp"

#include <algorithm>
#include <cmath>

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
  // Intervals [t0, t1] of the parameter still to decide, depth first from a (deterministic),
  // each with the projection of its parent's midpoint: a nearby start for the next one.
  struct Interval {
    double t0, t1;
    int parent;  // index into feet, -1 for none
  };
  Interval stack[64];
  Projection feet[64];
  int top = 0;
  stack[top++] = {0.0, 1.0, -1};
  while (top > 0) {
    const Interval iv = stack[--top];
    const double tm = 0.5 * (iv.t0 + iv.t1), half = 0.5 * (iv.t1 - iv.t0) * length;
    const Vec3 m = a + tm * (b - a);
    const double lo_threshold = std::max(threshold_a + iv.t0 * (threshold_b - threshold_a),
                                         threshold_a + iv.t1 * (threshold_b - threshold_a));
    if (ball.radius >= 0) {
      // radius - |p - centre| - threshold is concave along the segment: its minimum over the
      // interval is at an end.
      auto slack = [&](double t) {
        return ball.radius - (a + t * (b - a) - ball.centre).norm() - (threshold_a + t * (threshold_b - threshold_a));
      };
      if (slack(iv.t0) >= -tolerance && slack(iv.t1) >= -tolerance) continue;
    }
    // A point outside the bounding box is at least its distance to the box from the object:
    // far links are decided without a projection.
    const double to_box = (m - m.cwiseMax(box.lo).cwiseMin(box.hi)).norm();
    if (to_box - half >= lo_threshold - tolerance) {
      if (to_box < out.distance) out.distance = to_box, out.point = m;
      continue;
    }
    // The foot point is exactly the one project() finds (project_near's contract); the
    // parent's foot only makes finding it cheaper.
    const Projection foot = iv.parent >= 0 ? object.project_near(m, feet[iv.parent], ProjectionMode::closest)
                                           : object.project(m, ProjectionMode::closest);
    const double d = foot.coords.z;
    ++out.evaluations;
    if (d < out.distance) out.distance = d, out.point = m;
    if (d < threshold_a + tm * (threshold_b - threshold_a) - tolerance) {
      out.clear = false;
      out.distance = d, out.point = m;
      return out;
    }
    // Every point of the interval is within `half` of m, so at distance >= d - half; the
    // threshold is affine, so its largest value on the interval is at one end.
    if (d - half >= lo_threshold - tolerance) continue;
    // Small enough: every point is at distance >= d - half >= threshold - 2 tolerance.
    if (half <= tolerance || top + 2 > 64) continue;
    feet[top] = foot;  // the slot the two children share (the parent's own slot is free now)
    stack[top + 1] = {iv.t0, tm, top};
    stack[top] = {tm, iv.t1, top};
    top += 2;
  }
  return out;
}

FingerClearance finger_clearance(const Object& object, const Vec3& p, const Mat3& R, const Finger& finger,
                                 const FingerLinks& links, double spread, double tip_gap, double tolerance,
                                 const FreeBall& ball) {
  FingerClearance out;
  // Object frame, from the fingertip back to the base (chain distance s grows).
  const Vec3 tip = R.transpose() * (links.points[3] - p);
  if (tip_gap >= 0) {
    const double d = object.project(tip, ProjectionMode::closest).coords.z;
    if (d < finger.tip_radius + tip_gap - tolerance) return {false, 3, d, tip};
  }
  Vec3 from = tip;
  double s = 0;
  for (int link = 2; link >= 0; --link) {
    const Vec3 to = R.transpose() * (links.points[static_cast<std::size_t>(link)] - p);
    const double length = (to - from).norm();
    if (length > 0) {
      const SegmentClearance c = segment_clearance(object, from, to, finger.link_radius + spread * s,
                                                   finger.link_radius + spread * (s + length), tolerance, ball);
      if (!c.clear) return {false, link, c.distance, c.point};
    }
    from = to;
    s += length;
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
