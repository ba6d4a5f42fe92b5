#include "strata/planner/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/geometry/error.hpp"

namespace strata {

FreeBall tangent_ball(const Object& object, const Vec3& c, double a0, double tolerance) {
  const Projection at = object.project(c, ProjectionMode::closest);
  const Vec3 n = at.normal;
  if (!n.allFinite() || !(a0 > 0)) return {};
  double a = a0;
  for (int k = 0; k < 12; ++k, a *= 0.5) {
    const Vec3 centre = c + a * n;
    const double d = object.project(centre, ProjectionMode::closest).coords.z;
    if (d >= a - tolerance) return {centre, d, at.point, n};
  }
  return {};
}

namespace {

/// Lines alpha_k + beta_k t (plane bound minus threshold along an interval, t in [0, 1]):
/// true if their upper envelope, convex and piecewise linear, stays >= need on [0, 1]. Its
/// minimum is at an end or where two lines cross.
bool envelope_at_least(const double* alpha, const double* beta, int count, double need) {
  // Fast path: one line above need at both ends.
  for (int k = 0; k < count; ++k)
    if (alpha[k] >= need && alpha[k] + beta[k] >= need) return true;
  auto g = [&](double t) {
    double m = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k) m = std::max(m, alpha[k] + beta[k] * t);
    return m;
  };
  if (count < 2 || !(g(0) >= need) || !(g(1) >= need)) return false;
  for (int k = 0; k < count; ++k)
    for (int l = k + 1; l < count; ++l) {
      const double db = beta[k] - beta[l];
      if (db == 0) continue;
      const double t = (alpha[l] - alpha[k]) / db;
      if (t > 0 && t < 1 && !(g(t) >= need)) return false;
    }
  return true;
}

/// Adds to alpha/beta the line t -> (height of a + t (b - a) over the plane n.x = offset) minus
/// the threshold ta + t (tb - ta).
void add_line(const Vec3& n, double offset, const Vec3& a, const Vec3& b, double ta, double tb, double* alpha,
              double* beta, int& count) {
  alpha[count] = n.dot(a) - offset - ta;
  beta[count] = n.dot(b - a) - (tb - ta);
  ++count;
}

/// Adds the lines of `planes` over [a, b] with thresholds ta, tb to alpha/beta.
void add_lines(const SupportPlanes& planes, const Vec3& a, const Vec3& b, double ta, double tb, double* alpha,
               double* beta, int& count) {
  for (int k = 0; k < planes.count; ++k)
    add_line(planes.normal[static_cast<std::size_t>(k)], planes.offset[static_cast<std::size_t>(k)], a, b, ta, tb,
             alpha, beta, count);
}

}  // namespace

bool planes_certify(const SupportPlanes& planes, const Vec3& a, const Vec3& b, double threshold_a, double threshold_b,
                    double tolerance) {
  double alpha[SupportPlanes::kMax], beta[SupportPlanes::kMax];
  int count = 0;
  add_lines(planes, a, b, threshold_a, threshold_b, alpha, beta, count);
  return count > 0 && envelope_at_least(alpha, beta, count, -tolerance + kPlaneMarginFraction * tolerance);
}

SegmentClearance segment_clearance(const Object& object, const Vec3& a, const Vec3& b, double threshold_a,
                                   double threshold_b, double tolerance, const FreeBall& ball, SupportPlanes* planes,
                                   DistanceBalls* balls) {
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
  // Plane certificates (convex objects only): the planes given, the contact's tangent plane, and
  // the tangent plane at each evaluated node (its foot point's).
  const bool use_planes = planes != nullptr && object.convex();
  SupportPlanes given;
  if (use_planes) {
    given = *planes;
    if (given.count >= SupportPlanes::kMax) given.count = SupportPlanes::kMax - 1;
    given.add(ball.foot, ball.normal);
  }
  // Distance balls (non-convex objects only): lower bounds before any query.
  // (Read in place: finish() writes *balls only after it has read them.)
  static const DistanceBalls kNone;
  const bool use_balls = balls != nullptr && !object.convex();
  const DistanceBalls& known = use_balls ? *balls : kNone;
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
    const bool seeded = seed >= 0 && !std::isnan(nodes[seed].d);
    const int near = seeded ? -1 : known.nearest(p);
    nd.foot = seeded      ? object.project_near(p, nodes[seed].foot, ProjectionMode::closest)
              : near >= 0 ? object.project_near(p, known.foot[static_cast<std::size_t>(near)], ProjectionMode::closest)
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
  // True if the planes certify the interval [lo, hi]: every point at >= threshold - tolerance + margin.
  auto planes_clear = [&](int lo, int hi) {
    double alpha[SupportPlanes::kMax + 2], beta[SupportPlanes::kMax + 2];
    int lines = 0;
    const double t0 = nodes[lo].t, t1 = nodes[hi].t;
    const Vec3 p0 = point(t0), p1 = point(t1);
    const double h0 = threshold(t0), h1 = threshold(t1);
    add_lines(given, p0, p1, h0, h1, alpha, beta, lines);
    for (const int k : {lo, hi}) {
      const Node& nd = nodes[k];
      if (std::isnan(nd.d) || !nd.foot.normal.allFinite() || !nd.foot.point.allFinite()) continue;
      add_line(nd.foot.normal, nd.foot.normal.dot(nd.foot.point), p0, p1, h0, h1, alpha, beta, lines);
    }
    return lines > 0 && envelope_at_least(alpha, beta, lines, -tolerance + kPlaneMarginFraction * tolerance);
  };
  // The tangent planes at the evaluated ends and at the closest evaluated node (read only).
  auto finish = [&]() -> SegmentClearance {
    if (use_balls) {
      // Up to kMax evaluated nodes, spread along the segment (by t), then the earlier balls.
      int evaluated[kMaxNodes];
      int m = 0;
      for (int k = 0; k < count; ++k)
        if (!std::isnan(nodes[k].d)) evaluated[m++] = k;
      if (m > 0) {
        std::sort(evaluated, evaluated + m, [&](int x, int y) { return nodes[x].t < nodes[y].t; });
        DistanceBalls next;
        const int take = std::min(m, DistanceBalls::kMax);
        for (int j = 0; j < take; ++j) {
          const int k = evaluated[take > 1 ? j * (m - 1) / (take - 1) : 0];
          next.add(point(nodes[k].t), nodes[k].foot);
        }
        next.append(known);
        *balls = next;
      }
    }
    SupportPlanes* feet = use_planes ? planes : nullptr;
    if (feet == nullptr) return out;
    int closest = -1;
    for (int k = 0; k < count; ++k)
      if (!std::isnan(nodes[k].d) && (closest < 0 || nodes[k].d < nodes[closest].d)) closest = k;
    if (closest < 0) return out;
    feet->count = 0;
    for (int k : {0, 1})
      if (!std::isnan(nodes[k].d)) feet->add(nodes[k].foot.point, nodes[k].foot.normal);
    if (closest > 1) feet->add(nodes[closest].foot.point, nodes[closest].foot.normal);
    return out;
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
    // A point outside the bounding box is at least its distance to the box from the object, and
    // one inside at most its depth in the box inside the object (a ball inside the object lies
    // in the box): the signed distance to the box, 1-Lipschitz, bounds it from below.
    const Vec3 m = point(0.5 * (t0 + t1));
    const double depth = std::min((m - box.lo).minCoeff(), (box.hi - m).minCoeff());
    const double to_box = depth > 0 ? -depth : (m - m.cwiseMax(box.lo).cwiseMin(box.hi)).norm();
    if (to_box - 0.5 * span >= worst - tolerance) continue;
    // A plane certificate passes only intervals without a failing point, so skipping them
    // leaves the evaluations of all other intervals (points and seeds) and the verdict as they were.
    if (use_planes && planes_clear(iv.lo, iv.hi)) continue;
    if (use_balls) {
      // The test below with lower bounds where an end is not evaluated: it implies the exact one.
      auto bound = [&](int k) { return std::isnan(nodes[k].d) ? known.lower_bound(point(nodes[k].t)) : nodes[k].d; };
      if (0.5 * (bound(iv.lo) + bound(iv.hi) - span) >= worst - tolerance) continue;
    }
    const bool fresh = std::isnan(nodes[iv.lo].d) || std::isnan(nodes[iv.hi].d);
    if (!evaluate(iv.lo, iv.hi) || !evaluate(iv.hi, iv.lo)) return finish();
    // Every point p of the interval has d(p) >= max(d0 - |p - p0|, d1 - |p - p1|) >= (d0 + d1 - span) / 2.
    const double d0 = nodes[iv.lo].d, d1 = nodes[iv.hi].d;
    if (0.5 * (d0 + d1 - span) >= worst - tolerance) continue;
    if (use_planes && fresh && planes_clear(iv.lo, iv.hi)) continue;
    // Small enough: every point is within span / 2 <= tolerance of an end, at >= threshold - 2 tolerance.
    if (0.5 * span <= tolerance || count >= kMaxNodes || top + 2 > kMaxNodes) continue;
    const int mid = count++;
    nodes[mid].t = 0.5 * (t0 + t1);
    // With balls the midpoint waits for an interval ending there that nothing else certifies;
    // [lo, mid], explored next, evaluates it first.
    if (!use_balls && !evaluate(mid, d0 <= d1 ? iv.lo : iv.hi)) return finish();
    stack[top++] = {mid, iv.hi};
    stack[top++] = {iv.lo, mid};
  }
  return finish();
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
                                 const FreeBall& ball, FingerPlanes* planes) {
  FingerClearance out;
  // Planes on convex objects, distance balls on the others.
  FingerPlanes* balls = planes != nullptr && !object.convex() ? planes : nullptr;
  if (balls != nullptr) planes = nullptr;
  const Vec3 tip = R.transpose() * (links.points[3] - p);
  if (rule.tip_gap >= 0) {
    // Plus its own move since the previous sample: the way there stays at >= tip_gap too.
    const double need = finger.tip_radius + rule.tip_gap + rule.moved[3];
    const bool certified = planes != nullptr ? planes_certify(planes->part[3], tip, tip, need, need, tolerance)
                           : balls != nullptr ? balls->balls[3].lower_bound(tip) >= need
                                              : false;
    if (!certified) {
      DistanceBalls* known = balls != nullptr ? &balls->balls[3] : nullptr;
      const int near = known != nullptr ? known->nearest(tip) : -1;
      const Projection foot = near >= 0 ? object.project_near(tip, known->foot[static_cast<std::size_t>(near)], ProjectionMode::closest)
                                        : object.project(tip, ProjectionMode::closest);
      const double d = foot.coords.z;
      ++out.evaluations;
      if (planes != nullptr) planes->part[3].count = 0, planes->part[3].add(foot.point, foot.normal);
      if (known != nullptr) {
        DistanceBalls next;
        next.add(tip, foot);
        next.append(*known);
        *known = next;
      }
      if (d < need - tolerance) return {false, 3, d, tip, out.evaluations};
    }
  }
  // Chain distance of each chain point from the fingertip centre, and its threshold.
  const double from_tip[4] = {finger.l0 + finger.l1 + finger.l2, finger.l1 + finger.l2, finger.l2, 0.0};
  auto threshold = [&](std::size_t i) { return finger.link_radius + rule.moved[i] + rule.spread * from_tip[i]; };
  // The contact link next to the fingertip first: that is where links touch most.
  for (int link = 2; link >= 0; --link) {
    const std::size_t a = static_cast<std::size_t>(link), b = a + 1;
    if (from_tip[a] <= from_tip[b]) continue;  // no length (l0 = 0)
    const Vec3 from = R.transpose() * (links.points[b] - p), to = R.transpose() * (links.points[a] - p);
    SupportPlanes* own = planes != nullptr ? &planes->part[a] : nullptr;
    if (own != nullptr) {
      // Its own planes (kept from its latest exact check) and the contact's tangent plane.
      SupportPlanes use = *own;
      if (use.count >= SupportPlanes::kMax) use.count = SupportPlanes::kMax - 1;
      use.add(ball.foot, ball.normal);
      if (planes_certify(use, from, to, threshold(b), threshold(a), tolerance)) continue;
    }
    const SegmentClearance c = segment_clearance(object, from, to, threshold(b), threshold(a), tolerance, ball, own,
                                                 balls != nullptr ? &balls->balls[a] : nullptr);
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
