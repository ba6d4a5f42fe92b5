#include "step_check.hpp"

#include <algorithm>

namespace strata::detail {

StepCheck check_step(const PlannerContext& ctx, const Pose& start, const std::vector<ObjectFlow>& flows,
                     const std::vector<SurfaceSample>& contacts, const std::vector<JointVec>& q) {
  std::vector<Pose> poses;
  std::vector<int> flow_end;
  append_flow_poses(start, flows, poses, &flow_end);
  StepCheck c;
  int earliest = -1;  // sample of the earliest failure (its reason is c.reason)
  c.q_after.assign(flows.size(), q);
  // Joints of every finger at every pose (for the finger-finger checks), and how far each got.
  std::vector<std::vector<JointVec>> q_at(static_cast<std::size_t>(ctx.fingers), std::vector<JointVec>(poses.size()));
  std::vector<std::size_t> reached(static_cast<std::size_t>(ctx.fingers), 0);
  for (int i = 0; i < ctx.fingers; ++i) {
    const Finger& f = ctx.hand.fingers[static_cast<std::size_t>(i)];
    const SurfaceSample& s = contacts[static_cast<std::size_t>(i)];
    const Vec3 x = s.point + f.tip_radius * s.normal;
    JointVec qi = q[static_cast<std::size_t>(i)];
    std::size_t flow = 0;
    ClearanceTracker clearance(ctx, i, s.ball);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      JointVec qn;
      double m = 0;
      const Vec3 xl = x + ctx.request.lift_height * s.normal;
      const Pose& before = k == 0 ? start : poses[k - 1];
      const char* why = nullptr;
      if (!ik_step(f, poses[k].apply(x), qi, ctx.request.joint_margin, qn, m))
        why = "its contact leaves its workspace (reach or joint limits with the margin)";
      else if (!liftable(f, poses[k].apply(xl), qn, ctx.request.joint_margin))
        why = "it could no longer lift off its contact within its joint limits";
      else if (!clearance.step(before, qi, poses[k], qn))
        why = "its links would enter the object";
      if (why) {
        c.ok = false;
        c.failing.emplace_back(static_cast<int>(k), i);
        if (earliest < 0 || static_cast<int>(k) < earliest) earliest = static_cast<int>(k), c.reason = why;
        break;
      }
      q_at[static_cast<std::size_t>(i)][k] = qn;
      reached[static_cast<std::size_t>(i)] = k + 1;
      qi = qn;
      c.min_margin = std::min(c.min_margin, m);
      while (flow < flow_end.size() && static_cast<int>(k) == flow_end[flow]) c.q_after[flow++][static_cast<std::size_t>(i)] = qi;
    }
  }
  // No two fingers touch: at each pose both reached, with room for their motion since the
  // previous pose (|dq|_1 times the finger's length bounds how far any of its points moved).
  for (std::size_t k = 0; k < poses.size(); ++k)
    for (int i = 0; i < ctx.fingers; ++i)
      for (int j = i + 1; j < ctx.fingers; ++j) {
        const std::size_t a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
        if (reached[a] <= k || reached[b] <= k) continue;
        // How far any point of the finger moved in the palm frame since the previous pose: its
        // chain points' largest move (a link point's move is affine along the link).
        auto motion = [&](std::size_t f) {
          const Finger& fi = ctx.hand.fingers[f];
          const FingerLinks now = finger_links(fi, q_at[f][k]), then = finger_links(fi, k == 0 ? q[f] : q_at[f][k - 1]);
          double m = 0;
          for (std::size_t c = 0; c < 4; ++c) m = std::max(m, (now.points[c] - then.points[c]).norm());
          return m;
        };
        if (!ctx.clears_finger(i, q_at[a][k], j, q_at[b][k], motion(a) + motion(b))) {
          if (earliest < 0 || static_cast<int>(k) < earliest)
            earliest = static_cast<int>(k), c.reason = "it would touch finger " + std::to_string(j + 1);
          c.ok = false;
          c.failing.emplace_back(static_cast<int>(k), i);
          c.failing.emplace_back(static_cast<int>(k), j);
          reached[a] = reached[b] = k;
        }
      }
  // Earliest failure first, each finger once.
  std::sort(c.failing.begin(), c.failing.end());
  std::vector<std::pair<int, int>> first;
  for (const auto& fl : c.failing)
    if (std::none_of(first.begin(), first.end(), [&](const auto& g) { return g.second == fl.second; }))
      first.push_back(fl);
  c.failing = std::move(first);
  return c;
}

}  // namespace strata::detail
