#include "grasp_selection.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>
#include <numeric>

#include "strata/geometry/error.hpp"
#include "surface_routes.hpp"

namespace strata::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Conservative force-closure screen: the 4-edge pyramid is inscribed in the 8-edge one
// (its edges are a subset), so its epsilon is a lower bound, and it is much cheaper.
constexpr int kScreenEdges = 4;

// Initial grasp refinement: candidates tried per finger and round of coordinate ascent.
constexpr int kTop = 10;
// Relocation paths: largest spatial gap between two IK samples of a chart leg, and how often
// an interval may be halved to get there (a cap for degenerate charts).
constexpr double kMaxTipGap = 2 * kLengthResolution;  // and at most half the lift height (below)
constexpr int kMaxTipSplits = 12;
// Relocation staircase (surface-spread candidates): one waypoint every this much in space.
constexpr double kChordStep = 2 * kLengthResolution;
// Heights a relocation path is tried at, in units of the requested lift height. The highest
// clears the distal links over edges and ridges (fandisk on its atlas: 35.8 % -> 75.8 % of a
// full turn). It is tried only where the lower ones fail, but a candidate that passes there may
// now be chosen, so plans can change (the paper's egg's did not: none of its candidates fails
// at both lower heights; its trajectory.csv is byte for byte the same).
constexpr double kLiftHeightFactors[] = {1.0, 1.6, 2.5};
// The stretch of a leg (duration floor) is measured on chords at most this long (halving at most
// kMaxStretchSplits times): high above a mesh the lifted surface bends at every edge, and longer
// chords missed a third of the stretch (cow.off at h = 0.2: tips at 5.4 for a cap of 4).
constexpr double kStretchGap = 0.1 * kLengthResolution;
constexpr int kMaxStretchSplits = 16;
// Rounds of the graded search (initial_grasp with thorough = true).
constexpr int kWideRounds = 8;
// On an atlas: the charts holding both contacts that a relocation path is tried in, at most.
constexpr std::size_t kMaxPathCharts = 3;
// A staircase step between two points that share no chart is halved at most this often.
constexpr int kMaxStairSplits = 6;

// `to` moved by whole periods of a v-periodic chart to its copy nearest `from`: the shortest way round.
Vec2 nearest_copy(const PlannerContext& ctx, int chart, const Vec2& from, Vec2 to) {
  if (const ChartDomain& d = ctx.chart_domain(chart); d.v_periodic)
    to.y() = from.y() + std::remainder(to.y() - from.y(), d.v_max - d.v_min);
  return to;
}

// The sample with its (u, v) in chart `chart` (the same surface point, Object::convert).
SurfaceSample relabelled(const PlannerContext& ctx, const SurfaceSample& s, int chart) {
  if (s.chart == chart) return s;
  const SurfaceCoords c = ctx.object.convert(s.coords(), chart);
  SurfaceSample out = s;
  out.uv = Vec2(c.u, c.v);
  out.chart = chart;
  return out;
}

// Ranking of candidates: more room, then more margin, then the lower candidate index (a
// total order, so a ranking never depends on which other candidates were scored).
bool better(const CandidateScore& a, const CandidateScore& b) {
  if (a.room != b.room) return a.room > b.room;
  if (a.margin != b.margin) return a.margin > b.margin;
  return a.index < b.index;
}

// True if some IK branch of target is within the limits with at least this margin. ik_step
// takes the branch closest to the previous joints and then checks its margin, so this is a
// necessary condition for tracking the target.
bool some_branch_with_margin(const Finger& f, const Vec3& target, double margin) {
  const IkBranches b = ik_branches(f, target, 0.0);
  if (b.abduction_free) return true;  // q1 would be the tracked q1: no bound from q1 = 0
  for (const IkSolution& s : b)
    if (s.within_limits && s.margin >= margin) return true;
  return false;
}

// Upper bound on score_candidate(...).room from a few sampled poses: -1 if no branch holds the
// point at poses[0] (the candidate is unreachable), else the first sampled pose k at which no
// branch holds the point with the margin or none lifts it with half the margin (room <= k),
// else poses.size(). Cheap (no tracking), and never below the true room.
int room_bound(const PlannerContext& ctx, int finger, const std::vector<Pose>& poses, const SurfaceSample& c) {
  const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(finger)];
  const double margin = ctx.request.joint_margin;
  const Vec3 x = c.point + f.tip_radius * c.normal;
  const Vec3 xl = x + ctx.request.lift_height * c.normal;
  if (!some_branch_with_margin(f, poses[0].apply(x), margin)) return -1;
  const int n = static_cast<int>(poses.size());
  constexpr int kSamples = 6;
  int last = 0;
  for (int j = 1; j <= kSamples; ++j) {
    const int k = j == kSamples ? n - 1 : j * (n - 1) / kSamples;
    if (k <= last) continue;
    last = k;
    const Pose& p = poses[static_cast<std::size_t>(k)];
    if (!some_branch_with_margin(f, p.apply(x), margin) || !some_branch_with_margin(f, p.apply(xl), 0.5 * margin))
      return k;
  }
  return n;
}

}  // namespace

CandidateScore score_candidate(const PlannerContext& ctx, int finger, const JointVec& q_ref,
                               const std::vector<Pose>& poses, const SurfaceSample& candidate, int cap) {
  const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(finger)];
  const double margin = ctx.request.joint_margin;
  CandidateScore s;
  // Fingertip centre in the object frame (lift by the tip radius along the normal).
  const Vec3 x = candidate.point + f.tip_radius * candidate.normal;
  const Vec3 xl = x + ctx.request.lift_height * candidate.normal;
  double m0 = 0;
  if (!ik_step(f, poses[0].apply(x), q_ref, margin, s.q0, m0, kInf) ||
      !ctx.holds_clear(finger, poses[0], s.q0, poses[0], s.q0, 0.0, candidate.ball)) {
    s.room = -1;
    return s;
  }
  // Room: poses where the finger holds the point AND could still lift off it.
  s.room = 1;
  s.margin = m0;
  JointVec qk = s.q0;
  ClearanceTracker clearance(ctx, finger, candidate.ball);
  const std::size_t end = std::min(poses.size(), static_cast<std::size_t>(std::max(cap, 1)));
  for (std::size_t k = 1; k < end; ++k) {
    JointVec qn;
    double m = 0;
    if (!ik_step(f, poses[k].apply(x), qk, margin, qn, m)) break;
    if (!liftable(f, poses[k].apply(xl), qn, margin)) break;
    // The links clear the object here and (spread) on the way from the previous pose.
    if (!clearance.step(poses[k - 1], qk, poses[k], qn)) break;
    qk = qn;
    s.margin = std::min(s.margin, m);
    ++s.room;
  }
  return s;
}

namespace {

// One finger's candidate contacts, scored lazily: a cheap bound on every candidate's room
// (room_bound) first, exact scores (score_candidate, uncapped) only where needed. Every
// answer is the one the complete ranking (all candidates scored, ordered by `better`) gives.
class LazyCandidates {
 public:
  LazyCandidates(const PlannerContext& ctx, int finger, const JointVec& q_ref, const std::vector<Pose>& poses,
                 std::vector<SurfaceSample> candidates)
      : ctx_(ctx), finger_(finger), q_ref_(q_ref), poses_(poses), cands_(std::move(candidates)),
        full_(static_cast<int>(poses.size())), bound_(cands_.size()), score_(cands_.size()), scored_(cands_.size(), 0) {
    tbb::parallel_for(std::size_t{0}, cands_.size(),
                      [&](std::size_t c) { bound_[c] = room_bound(ctx_, finger_, poses_, cands_[c]); });
  }

  const std::vector<SurfaceSample>& candidates() const { return cands_; }

  /// Exact score of candidate c.
  const CandidateScore& exact(std::size_t c) {
    if (!scored_[c]) score(c);
    return score_[c];
  }

  /// Best room over all candidates (-1: none reachable).
  int best_room() {
    if (best_ == kUnknown) {
      score_all(full_);  // every candidate that can reach `full` is scored
      best_ = max_scored();
      if (best_ < full_) score_all(1), best_ = max_scored();  // the maximum needs them all
    }
    return best_;
  }

  /// Candidate index of the complete ranking's first place (best_room() >= 0 required).
  std::size_t top() {
    const int best = best_room();
    std::size_t t = cands_.size();
    for (std::size_t c = 0; c < cands_.size(); ++c)  // all candidates with room == best are scored
      if (scored_[c] && score_[c].room == best && (t == cands_.size() || better(score_[c], score_[t]))) t = c;
    return t;
  }

  /// The complete ranking (every reachable candidate, best first).
  const std::vector<CandidateScore>& ranking() {
    if (ranking_.empty()) {
      score_all(1);
      for (std::size_t c = 0; c < cands_.size(); ++c)
        if (scored_[c] && score_[c].room >= 0) ranking_.push_back(score_[c]);
      std::sort(ranking_.begin(), ranking_.end(), better);
    }
    return ranking_;
  }

  /// Among the candidates with room >= min_room, the one whose point (at pose) is closest to
  /// target (equal distances: the better ranked); cands_.size() if none.
  std::size_t nearest_with_room(int min_room, const Pose& pose, const Vec3& target) {
    const std::size_t nc = cands_.size();
    std::vector<double> dist(nc);
    std::vector<std::size_t> order(nc);
    for (std::size_t c = 0; c < nc; ++c) dist[c] = (pose.apply(cands_[c].point) - target).norm(), order[c] = c;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return dist[a] != dist[b] ? dist[a] < dist[b] : a < b; });
    std::size_t found = nc;
    constexpr std::size_t kBlock = 8;
    for (std::size_t k = 0; k < nc; k += kBlock) {
      const std::size_t end = std::min(nc, k + kBlock);
      tbb::parallel_for(k, end, [&](std::size_t j) {
        const std::size_t c = order[j];
        if (bound_[c] >= std::max(min_room, 1) && !scored_[c]) score(c);
      });
      for (std::size_t j = k; j < end; ++j) {
        const std::size_t c = order[j];
        if (found != nc && dist[c] != dist[found]) return found;
        if (bound_[c] < std::max(min_room, 1) || score_[c].room < min_room) continue;
        if (found == nc || better(score_[c], score_[found])) found = c;
      }
    }
    return found;
  }

 private:
  static constexpr int kUnknown = -3;

  void score(std::size_t c) {
    score_[c] = score_candidate(ctx_, finger_, q_ref_, poses_, cands_[c], full_);
    score_[c].index = static_cast<int>(c);
    scored_[c] = 1;
  }
  // Scores every candidate whose bound is >= min_bound (and that is reachable).
  void score_all(int min_bound) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cands_.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t c = range.begin(); c != range.end(); ++c)
                          if (!scored_[c] && bound_[c] >= std::max(min_bound, 1)) score(c);
                      });
  }
  int max_scored() const {
    int best = -1;
    for (std::size_t c = 0; c < cands_.size(); ++c)
      if (scored_[c]) best = std::max(best, score_[c].room);
    return best;
  }

  const PlannerContext& ctx_;
  int finger_;
  JointVec q_ref_;
  const std::vector<Pose>& poses_;
  std::vector<SurfaceSample> cands_;
  int full_;
  std::vector<int> bound_;
  std::vector<CandidateScore> score_;
  std::vector<char> scored_;
  int best_ = kUnknown;
  std::vector<CandidateScore> ranking_;
};

}  // namespace

// The z at which the fingertip centre lifted from `from` is lift_height (plus its radius) away
// from the object: lift_height itself where lift(u, v, z) moves along the true normal (analytic
// surfaces), more where a mesh's smooth lift moves along interpolated vertex normals.
double lift_to_height(const PlannerContext& ctx, int finger, const SurfaceSample& from) {
  const double h = ctx.request.lift_height, rho = ctx.hand.fingers[static_cast<std::size_t>(finger)].tip_radius;
  double z = h;
  for (int k = 0; k < 4; ++k) {
    const double d = ctx.object.project(ctx.tip(finger, from.uv, z, from.chart), ProjectionMode::closest).coords.z - rho;
    if (!(d > 0) || d >= h * (1 - 1e-9)) break;
    z = std::min(2 * h, z * (h / d) * (1 + 1e-6));
  }
  return z;
}

namespace {

// The charts holding both samples' surface points, the finger's own first (no relabelling),
// then the target's, then the others ascending; at most kMaxPathCharts. {from.chart} when both
// are in it already (every one-chart object).
std::vector<int> shared_charts(const PlannerContext& ctx, const SurfaceSample& from, const SurfaceSample& to) {
  if (from.chart == to.chart) return {from.chart};
  const std::vector<int> a = ctx.object.charts_at(from.coords());
  const std::vector<int> b = ctx.object.charts_at(to.coords());
  std::vector<int> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  std::stable_partition(both.begin(), both.end(), [&](int c) { return c == to.chart; });
  std::stable_partition(both.begin(), both.end(), [&](int c) { return c == from.chart; });
  if (both.size() > kMaxPathCharts) both.resize(kMaxPathCharts);
  return both;
}

// The two legs of an L-shaped path from a to b in chart c: u then v, or v then u.
std::vector<ChartLeg> l_shape(int chart, const Vec2& a, const Vec2& b, bool u_first) {
  const Vec2 corner = u_first ? Vec2(b.x(), a.y()) : Vec2(a.x(), b.y());
  return {{chart, a, corner, {}}, {chart, corner, b, {}}};
}

}  // namespace

// The surface routes of one relocation choice (one finger, pose and start contact), per lift
// height, built when a staircase first needs them.
struct RouteCache {
  const PlannerContext& ctx;
  SurfaceSample from;
  std::vector<std::pair<double, std::unique_ptr<SurfaceRoutes>>> by_height;
  SurfaceRoutes& at(double h, std::function<bool(int)> usable) {
    for (auto& [height, r] : by_height)
      if (height == h) return *r;
    by_height.emplace_back(h, std::make_unique<SurfaceRoutes>(ctx, from, std::move(usable)));
    return *by_height.back().second;
  }
};

namespace {

// The relocation path of check_relocation_path with the fingertip lifted to h.
RelocationPath path_at_height(const PlannerContext& ctx, int finger, const Pose& pose, const JointVec& q_start,
                              const SurfaceSample& from_sample, const SurfaceSample& to_sample,
                              const std::vector<JointVec>* others, double h, PathRound round, RouteCache* routes) {
  const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(finger)];
  // A free finger carries no load: its path only needs half the margin (but stays inside the limits).
  const double margin = 0.5 * ctx.request.joint_margin;
  const FreeBall &from_ball = from_sample.ball, &to_ball = to_sample.ball;
  // On the legs a fingertip sample covers the way from the previous one (ClearanceRule: the
  // tip must be at h/2 plus that way): samples at most h/4 apart leave a tip at height h a
  // slack of h/4 (at h/2 apart, tips at 0.96 h failed: bunny00, fandisk).
  const double max_gap = std::min(kMaxTipGap, 0.25 * ctx.request.lift_height);
  RelocationPath best;
  const int nz = std::max(2, static_cast<int>(std::ceil(h / kLengthResolution)));
  // Follows the path lift - chart legs - put down at height h. The chart legs are sampled every
  // chart resolution, and where two samples are more than kMaxTipGap apart in space (a chart that
  // squeezes much surface into little (u, v), as disk parameterisations of closed meshes do)
  // the interval is halved until they are not, so that IK is checked densely in space; the
  // largest |d tip| / |d(u, v)| between each two IK samples makes the leg's stretch profile
  // (its timing, leg_timing.hpp). Keeps the path if it is feasible and has more margin than the
  // best so far.
  // `space`: a path through the space chart instead of chart legs (legs empty; RelocationPath::space).
  auto follow_path = [&](std::vector<ChartLeg> legs, std::vector<Vec3> space = {}) {
    std::vector<Vec3> tips;
    tips.reserve(static_cast<std::size_t>(2 * nz + 64));
    for (int k = 0; k < nz; ++k) tips.push_back(ctx.tip(finger, from_sample.uv, h * (k + 1) / nz, from_sample.chart));
    auto leg = [&](ChartLeg& g, int n) {
      const Vec2 a = g.start, b = g.end;
      const double length = (b - a).norm();
      // |d tip| / |d(u, v)| over (t0, t1]: the chord's, refined by halving (lifts only, no IK)
      // while the chord is longer than kStretchGap, so that a stretch concentrated inside the
      // interval is seen.
      auto stretch_of = [&](auto&& self, double t0, double t1, const Vec3& p0, const Vec3& p1, int depth) -> double {
        if (depth >= kMaxStretchSplits || (p1 - p0).norm() <= kStretchGap) return (p1 - p0).norm() / ((t1 - t0) * length);
        const double tm = 0.5 * (t0 + t1);
        const Vec3 pm = ctx.tip(finger, a + (b - a) * tm, h, g.chart);
        return std::max(self(self, t0, tm, p0, pm, depth + 1), self(self, tm, t1, pm, p1, depth + 1));
      };
      // Splits the parameter interval (t0, t1] whose end tips are p0 and p1, appending its tips.
      auto split = [&](auto&& self, double t0, double t1, const Vec3& p0, const Vec3& p1, int depth) -> void {
        if (depth < kMaxTipSplits && (p1 - p0).norm() > max_gap) {
          const double tm = 0.5 * (t0 + t1);
          const Vec3 pm = ctx.tip(finger, a + (b - a) * tm, h, g.chart);
          self(self, t0, tm, p0, pm, depth + 1);
          self(self, tm, t1, pm, p1, depth + 1);
          return;
        }
        if (length > 0) g.stretch.push_back({t1, stretch_of(stretch_of, t0, t1, p0, p1, 0)});
        tips.push_back(p1);
      };
      for (int j = 1; j <= n; ++j) {
        const Vec3 p0 = tips.back();
        const Vec3 p1 = ctx.tip(finger, a + (b - a) * (double(j) / n), h, g.chart);
        split(split, double(j - 1) / n, double(j) / n, p0, p1, 0);
      }
    };
    for (ChartLeg& g : legs) leg(g, ctx.chart_samples((g.end - g.start).norm()));
    // Each one-axis move of the space staircase: straight in space, sampled every max_gap.
    for (const Vec3& corner : space) {
      const Vec3 a = tips.back();
      const int n = std::max(1, static_cast<int>(std::ceil((corner - a).norm() / max_gap)));
      for (int j = 1; j <= n; ++j) tips.push_back(j == n ? corner : Vec3(a + (corner - a) * (double(j) / n)));
    }
    const Vec2 end_uv = legs.empty() ? to_sample.uv : legs.back().end;
    const int end_chart = legs.empty() ? to_sample.chart : legs.back().chart;
    for (int k = 0; k < nz; ++k) tips.push_back(ctx.tip(finger, end_uv, h * (1.0 - double(k + 1) / nz), end_chart));
    // The tip centre keeps half the lift height (plus its radius) from the object on the chart
    // legs; the lift and put-down (the first and last nz targets) leave and reach the surface.
    const int legs_end = static_cast<int>(tips.size()) - nz;
    // The supporting planes of one sample's check certify most of the next one's links on a
    // convex object (FingerPlanes): the same verdicts with fewer distance queries.
    FingerPlanes planes;
    auto accept = [&](int k, const JointVec& q_prev, const JointVec& q_new) {
      const bool leg = k >= nz - 1 && k < legs_end;
      // Near the old and the new contact their tangent balls certify the links cheaply.
      const FreeBall& ball = k < nz ? from_ball : k >= legs_end ? to_ball : FreeBall{};
      // The object is still: the links' move since the previous sample widens the clearance.
      const Finger& ff = ctx.hand.fingers[static_cast<std::size_t>(finger)];
      ClearanceRule rule = moved_between(finger_links(ff, q_prev), pose.p, pose.R, finger_links(ff, q_new), pose.p, pose.R);
      // How far any point of this finger moved (the others stand still): its chain points' largest move.
      const double motion = *std::max_element(rule.moved.begin(), rule.moved.end());
      // On the lift and the descent the fingertip runs along the lift fibre, away from the surface
      // or down to the contact: its own move does not narrow its clearance.
      if (!leg) rule.moved[3] = 0;
      // h/2, plus 5 % of h for the curve of the lifted path between two samples (the margin from
      // moved[] covers their chord).
      rule.tip_gap = leg ? 0.55 * ctx.request.lift_height : -1.0;
      if (!ctx.clears_object(finger, pose, q_new, rule, ball, &planes)) return false;
      if (others == nullptr) return true;
      for (int j = 0; j < ctx.fingers; ++j)
        if (j != finger && !ctx.clears_finger(finger, q_new, j, (*others)[static_cast<std::size_t>(j)], motion))
          return false;
      return true;
    };
    const Track t = follow(f, q_start, static_cast<int>(tips.size()),
                           [&](int k) { return pose.apply(tips[static_cast<std::size_t>(k)]); }, margin, accept);
    if (t.ok && (!best.ok || t.min_margin > best.min_margin)) {
      best.ok = true;
      best.min_margin = t.min_margin;
      best.height = h;
      best.q_end = t.q;
      best.legs = std::move(legs);
      best.space = std::move(space);
      best.end_uv = end_uv;
      best.end_chart = end_chart;
    }
  };
  // A leg that leaves its chart's image (PlannerContext::lift throws) makes the path infeasible;
  // every other error (the time limit among them) goes on up.
  auto try_path = [&](std::vector<ChartLeg> legs, std::vector<Vec3> space = {}) {
    try {
      follow_path(std::move(legs), std::move(space));
    } catch (const OutsideChartImage&) {
    }
  };
  // Through free space (the caller tried every chart path first): from the top of the lift
  // to the top of the descent, along the straight segment between them as a staircase of
  // one-axis moves in the space chart, one step every kChordStep (each x, then y, then z).
  if (round == PathRound::space) {
    const Vec3 a = ctx.tip(finger, from_sample.uv, h, from_sample.chart), b = ctx.tip(finger, to_sample.uv, h, to_sample.chart);
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kChordStep)));
    std::vector<Vec3> corners;
    Vec3 at = a;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 next = k == steps ? b : Vec3(a + (b - a) * (double(k) / steps));
      for (int axis = 0; axis < 3; ++axis) {
        if (next[axis] == at[axis]) continue;
        at[axis] = next[axis];
        corners.push_back(at);
      }
    }
    if (!corners.empty()) try_path({}, std::move(corners));
    return best;
  }
  // With PathRound::routes, only the route over the surface (the caller tried the chart paths first).
  // In each chart holding both contacts (on an atlas, relabelled into it): u then v, or v then u.
  if (round == PathRound::charts)
    for (const int chart : shared_charts(ctx, from_sample, to_sample)) {
      const Vec2 from = relabelled(ctx, from_sample, chart).uv;
      const Vec2 to = nearest_copy(ctx, chart, from, relabelled(ctx, to_sample, chart).uv);
      for (bool u_first : {true, false}) try_path(l_shape(chart, from, to, u_first));
      if (best.ok) return best;
    }
  if (ctx.candidate_source != CandidateSource::surface_spread) return best;
  // On a chart that squeezes the surface, both L-shaped paths often sweep over far parts of the
  // object (docs/planner.md); on an atlas, far contacts share no chart. Then: a staircase along
  // the surface, through the (u, v) of the closest points to the straight segment between the
  // two contacts (one every kChordStep in space), each step u then v; small in (u, v), so it
  // stays near the surface between them. On an atlas each step runs in a chart holding both its
  // ends (the current one if it can), relabelled while lifted.
  const Vec3 p0 = ctx.surface(from_sample.uv, from_sample.chart).point, p1 = ctx.surface(to_sample.uv, to_sample.chart).point;
  std::vector<ChartLeg> legs;
  SurfaceSample at = from_sample;
  Vec3 at_point = p0;
  // Appends the step from `at` to w (surface point pw), u then v in a chart holding both, and
  // makes w the new `at`. Where no chart holds both (an atlas's charts can overlap by less than a
  // step), the step goes through the surface point closest to the middle of the two, halving at
  // most kMaxStairSplits times.
  auto step_to = [&](auto&& self, SurfaceSample w, const Vec3& pw, int depth) -> bool {
    const std::vector<int> charts = shared_charts(ctx, at, w);
    if (charts.empty()) {
      if (depth >= kMaxStairSplits) return false;
      const Projection pr = ctx.object.project(0.5 * (at_point + pw), ProjectionMode::closest);
      if (!pr.has_uv) return false;
      SurfaceSample m = w;
      m.uv = Vec2(pr.coords.u, pr.coords.v);
      m.chart = pr.coords.chart;
      return self(self, m, pr.point, depth + 1) && self(self, w, pw, depth + 1);
    }
    at = relabelled(ctx, at, charts.front());
    w = relabelled(ctx, w, charts.front());
    w.uv = nearest_copy(ctx, w.chart, at.uv, w.uv);  // each step the short way round
    for (const ChartLeg& g : l_shape(w.chart, at.uv, w.uv, true))
      if (g.end != g.start) legs.push_back(g);
    at = w;
    at_point = pw;
    return true;
  };
  // The staircase through `waypoints` (samples and their surface points) to the target.
  auto staircase = [&](const std::vector<std::pair<SurfaceSample, Vec3>>& waypoints) {
    legs.clear();
    at = from_sample;
    at_point = p0;
    for (const auto& [w, pw] : waypoints)
      if (!step_to(step_to, w, pw, 0)) return;
    if (step_to(step_to, to_sample, p1, 0) && !legs.empty()) try_path(legs);
  };
  // First the chord: a waypoint every kChordStep along the segment between the contacts.
  if (round == PathRound::charts) {
    const int steps = std::max(2, static_cast<int>(std::ceil((p1 - p0).norm() / kChordStep)));
    std::vector<std::pair<SurfaceSample, Vec3>> waypoints;
    bool on_surface = true;
    for (int k = 1; k < steps && on_surface; ++k) {
      const Projection pr = ctx.object.project(p0 + (p1 - p0) * (double(k) / steps), ProjectionMode::closest);
      on_surface = pr.has_uv;
      SurfaceSample w = to_sample;
      w.uv = Vec2(pr.coords.u, pr.coords.v);
      w.chart = pr.coords.chart;
      waypoints.emplace_back(w, pr.point);
    }
    if (on_surface) staircase(waypoints);
    if (best.ok) return best;
  }
  // Else a route over the surface through the candidates whose lifted point the finger reaches
  // (surface_routes.hpp): where the chord's closest points jump across a gap (no chart holds
  // both sides), or where the chord's way leaves the finger's workspace.
  if (round != PathRound::routes || routes == nullptr) return best;
  // By value: the routes outlive this call (later path checks of the same choice reuse them).
  SurfaceRoutes& via = routes->at(h, [&ctx, &f, pose, finger, h, margin](int c) {
    const SurfaceSample& s = ctx.candidates[static_cast<std::size_t>(c)];
    try {
      return some_branch_with_margin(f, pose.apply(ctx.tip(finger, s.uv, h, s.chart)), margin);
    } catch (const OutsideChartImage&) {
      return false;
    }
  });
  const std::vector<int> route = via.route(to_sample);
  if (route.empty()) return best;
  std::vector<std::pair<SurfaceSample, Vec3>> waypoints;
  for (const int c : route) {
    const SurfaceSample& s = ctx.candidates[static_cast<std::size_t>(c)];
    if ((s.point - p1).norm() > 0) waypoints.emplace_back(s, s.point);
  }
  staircase(waypoints);
  return best;
}

}  // namespace

RelocationPath check_relocation_path(const PlannerContext& ctx, int finger, const Pose& pose, const JointVec& q_start,
                                     const SurfaceSample& from_sample, const SurfaceSample& to_sample,
                                     const std::vector<JointVec>* others, PathRound round, RouteCache* routes) {
  // The requested height first; if no path clears the object there, a higher one: over a
  // recess or between protrusions the fingertip at height h comes closer than h/2 to the object,
  // higher up the smoothed lift keeps more of its height (docs/planner.md, "Relocation").
  const double h = lift_to_height(ctx, finger, from_sample);
  RelocationPath path;
  for (const double factor : kLiftHeightFactors) {
    path = path_at_height(ctx, finger, pose, q_start, from_sample, to_sample, others, factor * h, round, routes);
    if (path.ok) break;
  }
  return path;
}

GraspChoice initial_grasp(const PlannerContext& ctx, const std::vector<Pose>& poses, bool thorough) {
  const int n = ctx.fingers;
  const PlanRequest& req = ctx.request;
  GraspChoice g;
  g.contacts.resize(static_cast<std::size_t>(n));
  g.q.resize(static_cast<std::size_t>(n));

  if (!req.initial_contacts.empty()) {
    require(static_cast<int>(req.initial_contacts.size()) == n,
            "initial contacts: got " + std::to_string(req.initial_contacts.size()) + " (u, v) pairs for a hand of " +
                std::to_string(n) + " fingers");
    // PlanRequest::initial_contacts are (u, v) of chart 0: on an atlas they would name points of
    // one chart only, which is not what a caller holding contacts of several charts means.
    if (ctx.object.chart_count() > 1)
      throw Error("initial contacts: object '" + ctx.object.name() + "' has an atlas of " +
                  std::to_string(ctx.object.chart_count()) +
                  " charts, and explicit initial contacts are (u, v) of one chart; leave them out (the planner "
                  "chooses the grasp) or give a one-chart object");
    for (int i = 0; i < n; ++i) {
      const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(i)];
      const Vec2 uv = req.initial_contacts[static_cast<std::size_t>(i)];
      normalize_coords(ctx.domain, {uv.x(), uv.y(), 0});  // throws naming the bad coordinate
      g.contacts[static_cast<std::size_t>(i)] = ctx.surface(uv, 0);
      double m = 0;
      if (!ik_step(f, poses[0].apply(ctx.tip(i, uv, 0, 0)), f.q_home, req.joint_margin, g.q[static_cast<std::size_t>(i)],
                   m, kInf))
        throw Error("initial contact (" + std::to_string(uv.x()) + ", " + std::to_string(uv.y()) + ") of finger " +
                    std::to_string(i + 1) + " (" + f.name + ") is not reachable within its joint limits with margin " +
                    std::to_string(req.joint_margin) + " rad");
    }
    g.found = true;
    g.hold_epsilon = n > 3 ? ctx.min_hold_epsilon(g.contacts, -1, kScreenEdges) : ctx.epsilon(g.contacts, kScreenEdges);
    if (n > 3 && g.hold_epsilon < req.min_epsilon)
      throw Error("initial contacts: some grasp with one finger away is not force closure (epsilon " +
                  std::to_string(g.hold_epsilon) + " < " + std::to_string(req.min_epsilon) +
                  " with mu = " + std::to_string(req.friction) +
                  "), so no finger could be relocated; spread the contacts around the object");
    return g;
  }

  // Candidates per finger: the context's candidates plus the projection of the fingertip's home position.
  std::vector<LazyCandidates> lazy;
  lazy.reserve(static_cast<std::size_t>(n));
  const std::vector<Vec3> homes = home_fingertips(ctx.hand);
  for (int i = 0; i < n; ++i) {
    const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(i)];
    std::vector<SurfaceSample> c;
    c.reserve(ctx.candidates.size() + 1);
    // Closest mode: a home fingertip may lie far outside a mesh's thin smooth shell, and
    // only its foot point's (u, v) is wanted here (both modes share the chart).
    const Projection pr = ctx.object.project(poses[0].R.transpose() * (homes[static_cast<std::size_t>(i)] - poses[0].p),
                                             ProjectionMode::closest);
    if (pr.has_uv) c.push_back(ctx.surface(Vec2(pr.coords.u, pr.coords.v), pr.coords.chart));
    c.insert(c.end(), ctx.candidates.begin(), ctx.candidates.end());
    lazy.emplace_back(ctx, i, f.q_home, poses, std::move(c));
    if (lazy.back().best_room() < 0)
      throw CandidateFailure("finger " + std::to_string(i + 1) + " (" + f.name + ") of hand '" + ctx.hand.name +
                  "' cannot touch object '" + ctx.object.name() +
                  "' inside its joint limits (margin " + std::to_string(req.joint_margin) +
                  " rad); scale the object to the hand or move the hand");
  }

  // pick[i]: candidate index of finger i.
  auto contacts_of = [&](const std::vector<std::size_t>& p) {
    std::vector<SurfaceSample> out;
    for (int i = 0; i < n; ++i)
      out.push_back(lazy[static_cast<std::size_t>(i)].candidates()[p[static_cast<std::size_t>(i)]]);
    return out;
  };
  auto quality = [&](const std::vector<SurfaceSample>& c) {
    return n > 3 ? ctx.min_hold_epsilon(c, -1, kScreenEdges) : ctx.epsilon(c, kScreenEdges);
  };
  // Start: each finger's candidate with the most room. If some grasp with one finger away is
  // not force closure, start instead near home: among the candidates with at least 3/4 of the
  // best room, the one closest to the home fingertip (the hand's natural, well spread grasp).
  std::vector<std::size_t> pick(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) pick[static_cast<std::size_t>(i)] = lazy[static_cast<std::size_t>(i)].top();
  double best = quality(contacts_of(pick));
  if (best < req.min_epsilon) {
    std::vector<std::size_t> near(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      LazyCandidates& l = lazy[static_cast<std::size_t>(i)];
      near[static_cast<std::size_t>(i)] =
          l.nearest_with_room((3 * l.best_room() + 3) / 4, poses[0], homes[static_cast<std::size_t>(i)]);
    }
    const double e = quality(contacts_of(near));
    if (e > best) best = e, pick = near;
  }
  // Refine for grasp quality: coordinate ascent over each finger's best few candidates by room
  // (those with at least half the best room), until every one-finger-away grasp is force closure.
  for (int round = 0; round < 3 && best < req.min_epsilon; ++round) {
    for (int i = 0; i < n; ++i) {
      const auto& s = lazy[static_cast<std::size_t>(i)].ranking();
      const int limit = std::min<int>(kTop, static_cast<int>(s.size()));
      // Spread the tried candidates over the feasible ones with enough room.
      int usable = 0;
      while (usable < static_cast<int>(s.size()) && s[static_cast<std::size_t>(usable)].room * 2 >= s[0].room) ++usable;
      for (int k = 0; k < limit; ++k) {
        const std::size_t idx = static_cast<std::size_t>(usable <= limit ? k : k * usable / limit);
        if (idx >= s.size()) break;
        auto trial = pick;
        trial[static_cast<std::size_t>(i)] = static_cast<std::size_t>(s[idx].index);
        const double e = quality(contacts_of(trial));
        if (e > best) best = e, pick = trial;
      }
    }
  }
  if (best < req.min_epsilon && thorough) {
    // Graded search (docs/planner.md): the ascent above sees nothing while every grasp with one
    // finger away has epsilon 0, which is the rule on irregular objects (cow.off: no start and
    // no single move has one). So rank grasps by (how many one-finger-away grasps are force
    // closure, then the sum of their epsilons, then epsilon of the whole grasp; a complete grasp
    // is ranked by its min instead of the sum), and take the best single-finger move over up to
    // kWide candidates per finger spread over those with at least half the best room.
    struct Grade {
      int closed = 0;
      double hold = 0, all = 0;
      bool operator>(const Grade& o) const {
        if (closed != o.closed) return closed > o.closed;
        if (hold != o.hold) return hold > o.hold;
        return all > o.all;
      }
    };
    auto grade = [&](const std::vector<std::size_t>& p) {
      const std::vector<SurfaceSample> c = contacts_of(p);
      Grade gr;
      double sum = 0, low = kInf;
      for (int j = 0; j < n; ++j) {
        const double e = ctx.epsilon(contacts_without(c, j), kScreenEdges);
        if (e >= req.min_epsilon) ++gr.closed;
        sum += e;
        low = std::min(low, e);
      }
      gr.hold = gr.closed == n ? low : sum;
      // Only a tie-break among grasps with no force-closure hold (then hold = 0): skip the hull otherwise.
      if (gr.closed == 0) gr.all = ctx.epsilon(c, kScreenEdges);
      return gr;
    };
    constexpr int kWide = 64;
    Grade top = grade(pick);
    for (int round = 0; round < kWideRounds && top.closed < n; ++round) {
      bool moved = false;
      for (int i = 0; i < n; ++i) {
        const auto& s = lazy[static_cast<std::size_t>(i)].ranking();
        int usable = 0;
        while (usable < static_cast<int>(s.size()) && s[static_cast<std::size_t>(usable)].room * 2 >= s[0].room) ++usable;
        const int tries = std::min(kWide, usable);
        for (int k = 0; k < tries; ++k) {
          auto trial = pick;
          trial[static_cast<std::size_t>(i)] = static_cast<std::size_t>(s[static_cast<std::size_t>(k * usable / tries)].index);
          const Grade gr = grade(trial);
          if (gr > top) top = gr, pick = trial, moved = true;
          if (top.closed == n) break;  // found: no need to look further
        }
        if (top.closed == n) break;
      }
      if (!moved) break;
    }
    best = top.closed == n ? quality(contacts_of(pick)) : 0;
  }
  g.hold_epsilon = best;
  if (best < req.min_epsilon) return g;  // found = false: the caller decides
  g.found = true;
  g.contacts = contacts_of(pick);
  for (int i = 0; i < n; ++i)
    g.q[static_cast<std::size_t>(i)] = lazy[static_cast<std::size_t>(i)].exact(pick[static_cast<std::size_t>(i)]).q0;
  g.hold_epsilon = best;
  return g;
}

std::optional<RelocationChoice> choose_relocation(const PlannerContext& ctx, int finger, const Pose& pose,
                                                  const std::vector<SurfaceSample>& contacts,
                                                  const std::vector<JointVec>& q, const std::vector<Pose>& poses,
                                                  int help, const std::vector<int>* banned) {
  const std::size_t fi = static_cast<std::size_t>(finger);
  const JointVec q_now = q[fi];
  const int full = static_cast<int>(poses.size());  // no candidate has more room than this
  // Room of the current contact: a relocation must do better than staying.
  const int room_here = std::max(0, score_candidate(ctx, finger, q_now, poses, contacts[fi], full).room);
  if (help < 0 && room_here >= full) return std::nullopt;
  // Contacts far out in the finger's workspace give the most room but tend to break force
  // closure (normals all tilted one way). So: among the candidates with at least 3/4 of the
  // best room, try those closest to the finger's home fingertip first (the home grasp is the
  // hand's natural, well spread grasp); then relax to any candidate better than staying.
  //
  // Only the best room, pool membership (room >= threshold) and the chosen candidate's room
  // matter, so candidates are examined lazily, nearest to home first (ties: lower candidate index):
  // a cheap upper bound on the room (room_bound) rules most of them out, and the others are
  // tracked only as far as needed (uncapped until one reaches `full`, which fixes the best
  // room; then up to the threshold). Blocks are examined in parallel; the choice depends only
  // on the candidates' values, never on the evaluation order, so it is the one a full scoring
  // of every candidate would make.
  const Vec3 home = fingertip(ctx.hand.fingers[fi], ctx.hand.fingers[fi].q_home);
  const std::size_t nc = ctx.candidates.size();
  std::vector<double> dist(nc);
  std::vector<int> order(nc);
  for (std::size_t c = 0; c < nc; ++c) dist[c] = (pose.apply(ctx.candidates[c].point) - home).norm(), order[c] = static_cast<int>(c);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return dist[static_cast<std::size_t>(a)] != dist[static_cast<std::size_t>(b)]
               ? dist[static_cast<std::size_t>(a)] < dist[static_cast<std::size_t>(b)]
               : a < b;
  });
  constexpr int kUnknown = -3;
  struct Lazy {
    int bound = kUnknown;  // room_bound
    int cap = 0;           // cap of the last scoring (0: not scored); room is exact if < cap
    CandidateScore score;
  };
  std::vector<Lazy> lazy(nc);
  // Room known to be >= threshold, or known to be below it.
  auto decided = [&](const Lazy& l, int threshold) {
    return l.bound != kUnknown && (l.bound < threshold || (l.cap > 0 && (l.score.room < l.cap || l.cap >= threshold)));
  };
  auto member = [&](const Lazy& l, int threshold) { return l.bound >= threshold && l.score.room >= threshold; };
  // Bounds for order[from, to), then scores (with cap) those whose bound reaches min_bound.
  auto prepare = [&](std::size_t from, std::size_t to, int min_bound, int cap) {
    tbb::parallel_for(from, std::min(to, nc), [&](std::size_t k) {
      Lazy& l = lazy[static_cast<std::size_t>(order[k])];
      const SurfaceSample& cand = ctx.candidates[static_cast<std::size_t>(order[k])];
      if (l.bound == kUnknown) l.bound = room_bound(ctx, finger, poses, cand);
      if (l.bound < std::max(min_bound, 1) || l.cap >= cap || (l.cap > 0 && l.score.room < l.cap)) return;
      l.score = score_candidate(ctx, finger, q_now, poses, cand, cap);
      l.score.index = order[k];
      l.cap = cap;
    });
  };
  constexpr std::size_t kBlock = 8;
  // The best room: `full` as soon as some candidate reaches it, else the maximum over all.
  int best_room = -1;
  for (std::size_t k = 0; k < nc && best_room < full; k += kBlock) {
    prepare(k, k + kBlock, full, full);
    for (std::size_t j = k; j < std::min(nc, k + kBlock); ++j)
      if (lazy[static_cast<std::size_t>(order[j])].cap > 0)
        best_room = std::max(best_room, lazy[static_cast<std::size_t>(order[j])].score.room);
  }
  if (best_room < full) {
    prepare(0, nc, 1, full);
    for (const Lazy& l : lazy)
      if (l.cap > 0) best_room = std::max(best_room, l.score.room);
  }
  if (best_room < 1 || (help < 0 && best_room <= room_here)) return std::nullopt;
  const int floor_room = help < 0 ? room_here + 1 : std::min(room_here, 2);
  const int high = std::max(floor_room, (3 * best_room + 3) / 4);
  // Path checks (and the help screen) depend only on the candidate: done at most once each.
  std::vector<signed char> path_ok(nc, -1), relocatable(nc, -1);
  std::vector<RelocationPath> paths(nc);
  RouteCache routes{ctx, contacts[fi], {}};
  struct Pass {
    int threshold;
    bool keep_relocatable;
  };
  std::vector<Pass> passes;
  if (ctx.keep_relocatable && help < 0 && ctx.fingers > 3) passes = {{high, true}, {floor_room, true}};
  passes.push_back({high, false});
  passes.push_back({floor_room, false});
  // The first policy tries the 16 (helping: 48) nearest candidates and screens helpers with
  // the conservative 4-edge cone; the keep-relocatable policy (a retry after the first got
  // stuck) searches every candidate and screens helpers with the request's cone.
  const bool thorough = ctx.keep_relocatable;
  const int max_tries = thorough ? static_cast<int>(nc) : help < 0 ? 16 : 48;
  const int help_edges = thorough ? ctx.request.cone_edges : kScreenEdges;
  // Surface routes (surface_routes.hpp) only if no candidate's path works without them: where
  // the chord's staircase works it is shorter, and choices that plan today stay as they are
  // (fandisk 360 degrees took longer paths into a dead end when routes came first).
  // Last, a move through free space (space_chart.hpp), only where no path over the surface
  // works, and only in the keep-relocatable attempt (the one that searches, planner.cpp): every
  // plan the greedy first attempt finds stays as it was.
  std::vector<char> retry(nc, 0);
  for (const PathRound round : {PathRound::charts, PathRound::routes, PathRound::space}) {
    if (round == PathRound::routes && ctx.candidate_source != CandidateSource::surface_spread) continue;
    if (round == PathRound::space && !ctx.keep_relocatable) continue;
    for (const Pass& pass : passes) {
      const int threshold = pass.threshold;
      int tried = 0;
      for (std::size_t k = 0; k < nc; ++k) {
        const std::size_t c = static_cast<std::size_t>(order[k]);
        if (!decided(lazy[c], threshold)) prepare(k, k + kBlock, threshold, high);  // high >= threshold
        if (!member(lazy[c], threshold)) continue;
        // A relocation must move the finger (not lift it and put it down where it was).
        if ((ctx.candidates[c].point - contacts[fi].point).norm() < ctx.min_relocation) continue;
        if (banned && std::find(banned->begin(), banned->end(), static_cast<int>(c)) != banned->end()) continue;
        if (++tried > max_tries) break;
        if (pass.keep_relocatable) {
          if (relocatable[c] < 0) {
            // Every grasp with one other finger away, after the move (the one without this
            // finger is the caller's hold grasp).
            std::vector<SurfaceSample> after = contacts;
            after[fi] = ctx.candidates[c];
            relocatable[c] = ctx.min_hold_epsilon(after, finger, kScreenEdges) >= ctx.request.min_epsilon ? 1 : 0;
          }
          if (relocatable[c] != 1) continue;
        }
        if (path_ok[c] < 0 || (round != PathRound::charts && retry[c])) {
          path_ok[c] = 0;
          retry[c] = 0;
          const SurfaceSample& cand = ctx.candidates[c];
          bool screen = true;
          if (help >= 0) {
            std::vector<SurfaceSample> rest;
            for (int j = 0; j < ctx.fingers; ++j)
              if (j != help) rest.push_back(j == finger ? cand : contacts[static_cast<std::size_t>(j)]);
            screen = ctx.epsilon(rest, help_edges) >= ctx.request.min_epsilon;
          }
          if (screen) {
            paths[c] = check_relocation_path(ctx, finger, pose, q_now, contacts[fi], cand, &q, round, &routes);
            path_ok[c] = paths[c].ok ? 1 : 0;
            retry[c] = !paths[c].ok && round != PathRound::space;
          }
        }
        if (path_ok[c] != 1) continue;
        RelocationChoice choice;
        choice.target = ctx.candidates[c];
        choice.target.uv = paths[c].end_uv;  // unwrapped, in the last leg's chart
        choice.target.chart = paths[c].end_chart;
        choice.path = paths[c];
        choice.candidate = static_cast<int>(c);
        // The caller compares the room with staying: report it exactly (rescore if it was capped).
        const Lazy& l = lazy[c];
        choice.room = (l.score.room < l.cap || l.cap >= full)
                          ? l.score.room
                          : score_candidate(ctx, finger, q_now, poses, ctx.candidates[c], full).room;
        return choice;
      }
    }
  }
  return std::nullopt;
}

}  // namespace strata::detail
