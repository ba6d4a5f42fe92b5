#include "grasp_selection.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "strata/geometry/error.hpp"

namespace strata::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Conservative force-closure screen: the 4-edge pyramid is inscribed in the 8-edge one
// (its edges are a subset), so its epsilon is a lower bound, and it is much cheaper.
constexpr int kScreenEdges = 4;

bool better(const CandidateScore& a, const CandidateScore& b) {
  if (a.room != b.room) return a.room > b.room;
  return a.margin > b.margin;
}

}  // namespace

std::vector<CandidateScore> score_candidates(const PlannerContext& ctx, int finger, const JointVec& q_ref,
                                             const std::vector<Pose>& poses,
                                             const std::vector<SurfaceSample>& candidates) {
  const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(finger)];
  const double r = f.tip_radius, margin = ctx.request.joint_margin;
  std::vector<CandidateScore> scores(candidates.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t c = range.begin(); c != range.end(); ++c) {
                        CandidateScore& s = scores[c];
                        s.index = static_cast<int>(c);
                        // Fingertip centre in the object frame (lift by the tip radius along the normal).
                        const Vec3 x = candidates[c].point + r * candidates[c].normal;
                        const Vec3 xl = x + ctx.request.lift_height * candidates[c].normal;
                        double m0 = 0;
                        if (!ik_step(f, poses[0].apply(x), q_ref, margin, s.q0, m0, kInf)) {
                          s.room = -1;
                          continue;
                        }
                        // Room: poses where the finger holds the point AND could still lift off it.
                        s.room = 1;
                        s.margin = m0;
                        JointVec qk = s.q0;
                        for (std::size_t k = 1; k < poses.size(); ++k) {
                          JointVec qn;
                          double m = 0;
                          if (!ik_step(f, poses[k].apply(x), qk, margin, qn, m)) break;
                          if (!liftable(f, poses[k].apply(xl), qn, margin)) break;
                          qk = qn;
                          s.margin = std::min(s.margin, m);
                          ++s.room;
                        }
                      }
                    });
  scores.erase(std::remove_if(scores.begin(), scores.end(), [](const CandidateScore& s) { return s.room < 0; }),
               scores.end());
  std::sort(scores.begin(), scores.end(), better);
  return scores;
}

RelocationPath check_relocation_path(const PlannerContext& ctx, int finger, const Pose& pose, const JointVec& q_start,
                                     const Vec2& from, const Vec2& to_in) {
  const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(finger)];
  // A free finger carries no load: its path only needs half the margin (but stays inside the limits).
  const double h = ctx.request.lift_height, margin = 0.5 * ctx.request.joint_margin;
  Vec2 to = to_in;
  if (ctx.domain.v_periodic) {  // go the shortest way round in v
    const double period = ctx.domain.v_max - ctx.domain.v_min;
    to.y() = from.y() + std::remainder(to_in.y() - from.y(), period);
  }
  RelocationPath best;
  best.to = to;
  for (bool u_first : {true, false}) {
    const Vec2 corner = u_first ? Vec2(to.x(), from.y()) : Vec2(from.x(), to.y());
    const int nz = std::max(2, static_cast<int>(std::ceil(h / kLengthResolution)));
    const int n1 = ctx.chart_samples((corner - from).norm()), n2 = ctx.chart_samples((to - corner).norm());
    const int total = nz + n1 + n2 + nz;
    auto target = [&](int k) -> Vec3 {
      Vec2 uv;
      double z;
      if (k < nz) {
        uv = from, z = h * (k + 1) / nz;
      } else if (k < nz + n1) {
        uv = from + (corner - from) * (double(k - nz + 1) / n1), z = h;
      } else if (k < nz + n1 + n2) {
        uv = corner + (to - corner) * (double(k - nz - n1 + 1) / n2), z = h;
      } else {
        uv = to, z = h * (1.0 - double(k - nz - n1 - n2 + 1) / nz);
      }
      return pose.apply(ctx.tip(finger, uv, z));
    };
    const Track t = follow(f, q_start, total, target, margin);
    if (t.ok && (!best.ok || t.min_margin > best.min_margin)) {
      best.ok = true;
      best.u_first = u_first;
      best.min_margin = t.min_margin;
      best.q_end = t.q;
    }
  }
  return best;
}

GraspChoice initial_grasp(const PlannerContext& ctx, const std::vector<Pose>& poses) {
  const int n = ctx.fingers;
  const PlanRequest& req = ctx.request;
  GraspChoice g;
  g.contacts.resize(static_cast<std::size_t>(n));
  g.q.resize(static_cast<std::size_t>(n));

  if (!req.initial_contacts.empty()) {
    require(static_cast<int>(req.initial_contacts.size()) == n,
            "initial contacts: got " + std::to_string(req.initial_contacts.size()) + " (u, v) pairs for a hand of " +
                std::to_string(n) + " fingers");
    for (int i = 0; i < n; ++i) {
      const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(i)];
      const Vec2 uv = req.initial_contacts[static_cast<std::size_t>(i)];
      normalize_coords(ctx.domain, {uv.x(), uv.y(), 0});  // throws naming the bad coordinate
      g.contacts[static_cast<std::size_t>(i)] = ctx.surface(uv);
      double m = 0;
      if (!ik_step(f, poses[0].apply(ctx.tip(i, uv, 0)), f.q_home, req.joint_margin, g.q[static_cast<std::size_t>(i)],
                   m, kInf))
        throw Error("initial contact (" + std::to_string(uv.x()) + ", " + std::to_string(uv.y()) + ") of finger " +
                    std::to_string(i + 1) + " (" + f.name + ") is not reachable within its joint limits with margin " +
                    std::to_string(req.joint_margin) + " rad");
    }
    g.hold_epsilon = n > 3 ? ctx.min_hold_epsilon(g.contacts, -1, kScreenEdges) : ctx.epsilon(g.contacts, kScreenEdges);
    if (n > 3 && g.hold_epsilon < req.min_epsilon)
      throw Error("initial contacts: some grasp with one finger away is not force closure (epsilon " +
                  std::to_string(g.hold_epsilon) + " < " + std::to_string(req.min_epsilon) +
                  " with mu = " + std::to_string(req.friction) +
                  "), so no finger could be relocated; spread the contacts around the object");
    return g;
  }

  // Candidates per finger: the grid plus the projection of the fingertip's home position.
  std::vector<std::vector<SurfaceSample>> cands(static_cast<std::size_t>(n));
  std::vector<std::vector<CandidateScore>> scores(static_cast<std::size_t>(n));
  const std::vector<Vec3> homes = home_fingertips(ctx.hand);
  for (int i = 0; i < n; ++i) {
    const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(i)];
    auto& c = cands[static_cast<std::size_t>(i)];
    // Closest mode: a home fingertip may lie far outside a mesh's thin smooth shell, and
    // only its foot point's (u, v) is wanted here (both modes share the chart).
    const Projection pr = ctx.object.project(poses[0].R.transpose() * (homes[static_cast<std::size_t>(i)] - poses[0].p),
                                             ProjectionMode::closest);
    if (pr.has_uv) c.push_back(ctx.surface(Vec2(pr.coords.u, pr.coords.v)));
    c.insert(c.end(), ctx.grid.begin(), ctx.grid.end());
    scores[static_cast<std::size_t>(i)] = score_candidates(ctx, i, f.q_home, poses, c);
    if (scores[static_cast<std::size_t>(i)].empty())
      throw Error("finger " + std::to_string(i + 1) + " (" + f.name + ") of hand '" + ctx.hand.name +
                  "' cannot touch object '" + ctx.object.name() +
                  "' inside its joint limits (margin " + std::to_string(req.joint_margin) +
                  " rad); scale the object to the hand or move the hand");
  }

  auto contacts_of = [&](const std::vector<std::size_t>& p) {
    std::vector<SurfaceSample> out;
    for (int i = 0; i < n; ++i)
      out.push_back(cands[static_cast<std::size_t>(i)][static_cast<std::size_t>(
          scores[static_cast<std::size_t>(i)][p[static_cast<std::size_t>(i)]].index)]);
    return out;
  };
  auto quality = [&](const std::vector<SurfaceSample>& c) {
    return n > 3 ? ctx.min_hold_epsilon(c, -1, kScreenEdges) : ctx.epsilon(c, kScreenEdges);
  };
  // Start: each finger's candidate with the most room. If some grasp with one finger away is
  // not force closure, start instead near home: among the candidates with at least 3/4 of the
  // best room, the one closest to the home fingertip (the hand's natural, well spread grasp).
  std::vector<std::size_t> pick(static_cast<std::size_t>(n), 0);
  double best = quality(contacts_of(pick));
  if (best < req.min_epsilon) {
    std::vector<std::size_t> near(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      const auto& s = scores[static_cast<std::size_t>(i)];
      const Vec3 home = homes[static_cast<std::size_t>(i)];
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (4 * s[k].room < 3 * s[0].room) continue;
        const double d =
            (poses[0].apply(cands[static_cast<std::size_t>(i)][static_cast<std::size_t>(s[k].index)].point) - home).norm();
        if (d < best_d) best_d = d, near[static_cast<std::size_t>(i)] = k;
      }
    }
    const double e = quality(contacts_of(near));
    if (e > best) best = e, pick = near;
  }
  // Refine for grasp quality: coordinate ascent over each finger's best few candidates by room
  // (those with at least half the best room), until every one-finger-away grasp is force closure.
  const int kTop = 10;
  for (int round = 0; round < 3 && best < req.min_epsilon; ++round) {
    for (int i = 0; i < n; ++i) {
      const auto& s = scores[static_cast<std::size_t>(i)];
      const int limit = std::min<int>(kTop, static_cast<int>(s.size()));
      // Spread the tried candidates over the feasible ones with enough room.
      int usable = 0;
      while (usable < static_cast<int>(s.size()) && s[static_cast<std::size_t>(usable)].room * 2 >= s[0].room) ++usable;
      for (int k = 0; k < limit; ++k) {
        const std::size_t idx = static_cast<std::size_t>(usable <= limit ? k : k * usable / limit);
        if (idx >= s.size()) break;
        auto trial = pick;
        trial[static_cast<std::size_t>(i)] = idx;
        const double e = quality(contacts_of(trial));
        if (e > best) best = e, pick = trial;
      }
    }
  }
  if (best < req.min_epsilon)
    throw Error("no initial grasp found on object '" + ctx.object.name() +
                "' whose grasps with one finger away are force closure (best epsilon " + std::to_string(best) +
                ", need " + std::to_string(req.min_epsilon) + " with mu = " + std::to_string(req.friction) +
                "); try a larger friction coefficient or explicit initial contacts");
  g.contacts = contacts_of(pick);
  for (int i = 0; i < n; ++i)
    g.q[static_cast<std::size_t>(i)] = scores[static_cast<std::size_t>(i)][pick[static_cast<std::size_t>(i)]].q0;
  g.hold_epsilon = best;
  return g;
}

std::optional<RelocationChoice> choose_relocation(const PlannerContext& ctx, int finger, const Pose& pose,
                                                  const std::vector<SurfaceSample>& contacts,
                                                  const std::vector<JointVec>& q, const std::vector<Pose>& poses,
                                                  int help) {
  const std::size_t fi = static_cast<std::size_t>(finger);
  const JointVec q_now = q[fi];
  // Room of the current contact: a relocation must do better than staying.
  const std::vector<SurfaceSample> current{contacts[fi]};
  const auto here = score_candidates(ctx, finger, q_now, poses, current);
  const int room_here = here.empty() ? 0 : here[0].room;
  auto scores = score_candidates(ctx, finger, q_now, poses, ctx.grid);
  if (scores.empty() || (help < 0 && scores[0].room <= room_here)) return std::nullopt;
  // Contacts far out in the finger's workspace give the most room but tend to break force
  // closure (normals all tilted one way). So: among the candidates with at least 3/4 of the
  // best room, try those closest to the finger's home fingertip first (the home grasp is the
  // hand's natural, well spread grasp); then relax to any candidate better than staying.
  const Vec3 home = fingertip(ctx.hand.fingers[fi], ctx.hand.fingers[fi].q_home);
  auto dist = [&](const CandidateScore& s) {
    const SurfaceSample& c = ctx.grid[static_cast<std::size_t>(s.index)];
    return (pose.apply(c.point) - home).norm();
  };
  const int best_room = scores[0].room;
  const int floor_room = help < 0 ? room_here + 1 : std::min(room_here, 2);
  for (const int threshold : {std::max(floor_room, (3 * best_room + 3) / 4), floor_room}) {
    std::vector<CandidateScore> pool;
    for (const CandidateScore& s : scores)
      if (s.room >= threshold) pool.push_back(s);
    std::stable_sort(pool.begin(), pool.end(),
                     [&](const CandidateScore& a, const CandidateScore& b) { return dist(a) < dist(b); });
    int tried = 0;
    for (const CandidateScore& s : pool) {
      if (++tried > (help < 0 ? 16 : 48)) break;
      const SurfaceSample& cand = ctx.grid[static_cast<std::size_t>(s.index)];
      if (help >= 0) {
        std::vector<SurfaceSample> rest;
        for (int j = 0; j < ctx.fingers; ++j)
          if (j != help) rest.push_back(j == finger ? cand : contacts[static_cast<std::size_t>(j)]);
        if (ctx.epsilon(rest, kScreenEdges) < ctx.request.min_epsilon) continue;
      }
      const RelocationPath path = check_relocation_path(ctx, finger, pose, q_now, contacts[fi].uv, cand.uv);
      if (!path.ok) continue;
      RelocationChoice c;
      c.target = cand;
      c.target.uv = path.to;  // unwrapped
      c.path = path;
      c.room = s.room;
      return c;
    }
  }
  return std::nullopt;
}

}  // namespace strata::detail
