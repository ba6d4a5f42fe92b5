#pragma once
// Collision checks of the real hand (issue 11: physically valid plans). A link is a capsule of
// Finger::link_radius around its centre segment, the fingertip a sphere of Finger::tip_radius.
// Distances to the object are the object's closest-mode signed distances (negative inside:
// on meshes exactly the distance and side tests of `strata project`). Along a segment they
// are certified with the distance function's 1-Lipschitz bound |d(p) - d(q)| <= |p - q|, so a
// segment is decided everywhere on it, not at sample points. Conventions: docs/planner.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/finger.hpp"

namespace strata {

/// Result of a clearance test of one segment.
struct SegmentClearance {
  /// True: every point of the segment has signed distance >= threshold - 2 * tolerance.
  /// False: `point` has signed distance `distance` < threshold - tolerance (a real violation).
  bool clear = true;
  double distance = std::numeric_limits<double>::infinity();  ///< smallest signed distance evaluated
  Vec3 point = Vec3::Zero();  ///< where (the frame of the inputs), the violation when !clear
  int evaluations = 0;        ///< distance queries used
};

/// A ball known to hold no point of the object (object frame): every point p is at signed
/// distance >= radius - |p - centre|. A contact's tangent ball (tangent_ball) lets the links next
/// to a fingertip on the surface be certified without walking down to the contact point.
struct FreeBall {
  Vec3 centre = Vec3::Zero();
  double radius = -1;  ///< < 0: no ball
  /// The closest-mode foot point and outward normal of the contact the ball sits on (tangent_ball):
  /// on a convex object its tangent plane bounds the distance too (SupportPlanes). Not finite: none.
  Vec3 foot = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 normal = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// The largest ball of radius a <= a0 (a0, a0/2, ...) that sits on the surface point c along the
/// object's closest-mode normal there and is free of the object to within tolerance: centre
/// c + a n, radius the object's distance from it (>= a - tolerance). radius < 0 if none is found.
FreeBall tangent_ball(const Object& object, const Vec3& c, double a0, double tolerance);

/// Supporting half-spaces of a convex object (Object::convex()), taken from earlier exact
/// closest-mode queries: the tangent plane at a foot point c with outward normal n has the solid
/// in n . x <= n . c, so every point p (inside or outside) is at signed distance
/// >= n . p - n . c (docs/planner.md, "Collision checks"). A cheap lower bound that carries
/// the exact queries of one checked pose to the next: the links move little between samples.
struct SupportPlanes {
  static constexpr int kMax = 4;
  std::array<Vec3, kMax> normal{};
  std::array<double, kMax> offset{};  ///< n . c
  int count = 0;
  void add(const Vec3& foot, const Vec3& n) {
    if (count >= kMax || !foot.allFinite() || !n.allFinite()) return;
    normal[static_cast<std::size_t>(count)] = n;
    offset[static_cast<std::size_t>(count)] = n.dot(foot);
    ++count;
  }
};

/// Numerical margin of every plane certificate, as a fraction of the segment_clearance
/// tolerance (1e-4 of the diagonal): it covers the rounding of the exact distances
/// (~1e-15 of the object's size) and of the planes' own evaluation, so that a certified
/// segment is one whose every exactly evaluated point also passes (tests/planner/collision_test).
inline constexpr double kPlaneMarginFraction = 1e-6;

/// True if `planes` prove that every point of [a, b] is at signed distance >=
/// threshold - tolerance + kPlaneMarginFraction * tolerance (threshold affine from threshold_a
/// at a to threshold_b at b). Exact minimum of the piecewise-linear convex bound
/// max_k (n_k . p(t) - o_k) - threshold(t) over t in [0, 1]. Sound only on a convex object.
bool planes_certify(const SupportPlanes& planes, const Vec3& a, const Vec3& b, double threshold_a, double threshold_b,
                    double tolerance);

/// Exact signed distances found by earlier checks, as balls (non-convex objects): the signed
/// distance is 1-Lipschitz, so d(x) >= d(centre) - |x - centre| bounds it from below at every
/// point, for good (the balls are in the object frame, where the object does not move). The
/// feet seed project_near.
struct DistanceBalls {
  static constexpr int kMax = 8;
  std::array<Vec3, kMax> centre{};
  std::array<Projection, kMax> foot{};  ///< foot.coords.z: the signed distance at centre
  int count = 0;
  /// max_k (d_k - |x - centre_k|); -infinity without balls.
  double lower_bound(const Vec3& x) const {
    double lb = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k)
      lb = std::max(lb, foot[static_cast<std::size_t>(k)].coords.z - (x - centre[static_cast<std::size_t>(k)]).norm());
    return lb;
  }
  /// The ball whose centre is nearest x, -1 without balls.
  int nearest(const Vec3& x) const {
    int best = -1;
    double d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k)
      if (const double e = (x - centre[static_cast<std::size_t>(k)]).squaredNorm(); e < d) d = e, best = k;
    return best;
  }
  void add(const Vec3& c, const Projection& f) {
    if (count >= kMax || !std::isfinite(f.coords.z)) return;
    centre[static_cast<std::size_t>(count)] = c;
    foot[static_cast<std::size_t>(count)] = f;
    ++count;
  }
  /// Adds `older`'s balls after these, as long as there is room (newest first).
  void append(const DistanceBalls& older) {
    for (int k = 0; k < older.count; ++k) add(older.centre[static_cast<std::size_t>(k)], older.foot[static_cast<std::size_t>(k)]);
  }
};

/// Decides whether the segment [a, b] (object frame) stays at signed distance >= threshold from
/// the object, to within tolerance (> 0): bisection on intervals, an interval of half-length l
/// whose midpoint has distance d is certified when d - l >= threshold - tolerance. The threshold
/// may vary along the segment: threshold_a at a, threshold_b at b, affine in between (the
/// planner widens it away from a fingertip to cover the motion between two checked samples).
/// With a free `ball`, an interval is also certified when the ball's bound radius - |p - centre|
/// clears the threshold at both its ends (bound minus threshold is concave along the segment).
/// `planes` (optional, used only if object.convex()): supporting planes known before the call.
/// They, the ball's tangent plane (FreeBall::foot, normal) and the tangent plane at every node
/// evaluated so far certify an interval when planes_certify would (before and after its ends are
/// evaluated). On return `planes` holds the planes at the evaluated ends and at the closest
/// evaluated node (unchanged if nothing was evaluated). Same verdict as without planes: a
/// certified interval holds no point the exact test fails, and every other interval is
/// evaluated at the same points from the same seeds; fewer evaluations.
/// `balls` (optional, used only if the object is not convex): distances known before the call.
/// An interval whose ends' lower bounds (exact where evaluated) pass the test above needs no
/// query, and a split's midpoint is evaluated only when an interval that ends there is not
/// certified otherwise. Same verdict as without balls (the same intervals are explored, a
/// certified one holds no point the exact test fails), fewer evaluations. On return `balls`
/// holds up to kMax of the nodes evaluated (spread along the segment), then the earlier balls.
SegmentClearance segment_clearance(const Object& object, const Vec3& a, const Vec3& b, double threshold_a,
                                   double threshold_b, double tolerance, const FreeBall& ball = {},
                                   SupportPlanes* planes = nullptr, DistanceBalls* balls = nullptr);

/// The same with one threshold along the whole segment.
inline SegmentClearance segment_clearance(const Object& object, const Vec3& a, const Vec3& b, double threshold,
                                          double tolerance) {
  return segment_clearance(object, a, b, threshold, threshold, tolerance);
}

/// Clearance of a whole finger against the object.
struct FingerClearance {
  bool clear = true;
  int link = -1;              ///< first link found too close (0: base -> joint 2, 1: l1, 2: l2), 3: the fingertip
  double distance = 0;        ///< its signed distance to the object at `point`
  Vec3 point = Vec3::Zero();  ///< object frame
  int evaluations = 0;        ///< distance queries used
};

/// How far a finger's links must stay from the object at one checked sample, widened by how far
/// they moved since the previous sample, so that the sample's verdict also covers the way there.
/// A link point must be at signed distance >= link_radius + margin, where the margin is affine
/// along each link between its ends' values: at the base, joint 2, joint 3 and the fingertip
/// centre (chain points 0..3) it is moved[i] + spread * (chain distance from the fingertip).
/// A link point's displacement is affine in its place on the link, so its length is at most the
/// affine interpolation of its ends' displacements: moved[] bounds every point's straight-line
/// move between the two samples (first order in the step; docs/planner.md).
struct ClearanceRule {
  std::array<double, 4> moved{};  ///< how far each chain point moved (object frame) since the previous sample
  double spread = 0;              ///< extra widening per unit chain distance from the fingertip (a look-ahead budget)
  double tip_gap = -1;  ///< the fingertip centre at >= tip_radius + tip_gap + moved[3]; < 0: not checked (on the surface)
};

/// The rule for a finger that went from links `before` (object at p0, R0) to `after` (p1, R1):
/// moved[i] is chain point i's displacement in the object frame.
ClearanceRule moved_between(const FingerLinks& before, const Vec3& p0, const Mat3& R0, const FingerLinks& after,
                            const Vec3& p1, const Mat3& R1);

/// Checks finger's links (palm frame, object at pose p + R x) against the object by `rule`, each
/// segment to within `tolerance` (segment_clearance).
/// Supporting planes kept per finger between checks: [0..2] the links, [3] the fingertip.
struct FingerPlanes {
  std::array<SupportPlanes, 4> part{};   ///< convex objects
  std::array<DistanceBalls, 4> balls{};  ///< other objects
};

/// `planes` (optional): on a convex object each part is first tried with planes_certify on its
/// own planes and the ball's tangent plane; where that fails it is decided by segment_clearance
/// with them (the fingertip by one exact query), which renews its planes. On other objects each
/// part's DistanceBalls serve the same way (the fingertip skips its query where their lower
/// bound clears it). Same verdict and failing link as without planes; fewer evaluations.
FingerClearance finger_clearance(const Object& object, const Vec3& p, const Mat3& R, const Finger& finger,
                                 const FingerLinks& links, const ClearanceRule& rule, double tolerance,
                                 const FreeBall& ball = {}, FingerPlanes* planes = nullptr);

/// Smallest distance between segments [a0, a1] and [b0, b1] (exact closed form, Ericson 5.1.9).
double segment_distance(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1);

/// Smallest distance between two fingers' collision models (capsules of the links and the
/// fingertip spheres), negative when they overlap: min over link pairs of
/// segment_distance - radii. Palm frame.
double finger_separation(const Finger& a, const FingerLinks& la, const Finger& b, const FingerLinks& lb);

}  // namespace strata
