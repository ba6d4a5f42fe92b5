#include "relocation.hpp"

#include <algorithm>
#include <cmath>

#include "leg_timing.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/time_scaling.hpp"

namespace strata::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

RelocationPhase::RelocationPhase(const PlannerContext& ctx, Plan& plan, PlanBuilder& builder,
                                 std::vector<SurfaceSample>& contacts, const StepCheck& check, std::vector<Pose> ahead,
                                 int step_index, const std::map<int, std::vector<int>>* banned, bool chains)
    : ctx_(ctx), plan_(plan), b_(builder), contacts_(contacts), check_(check), ahead_(std::move(ahead)),
      step_index_(step_index), failing_(static_cast<std::size_t>(ctx.fingers), false), banned_(banned),
      chains_(chains) {
  for (const auto& fl : check_.failing) failing_[static_cast<std::size_t>(fl.second)] = true;
}

bool RelocationPhase::run() {
  const int n = ctx_.fingers;
  std::vector<int> order;
  for (const auto& fl : check_.failing) order.push_back(fl.second);
  for (int i = 0; i < n; ++i)
    if (!failing_[static_cast<std::size_t>(i)]) order.push_back(i);
  bool relocated = false;
  for (const int i : order) relocated |= relocate(i, -1);
  // A finger that still cannot follow, because the grasp without it is not force closure:
  // first move another finger so that it becomes force closure, then move this one.
  for (const auto& fl : check_.failing) {
    const int i = fl.second;
    if (!failing_[static_cast<std::size_t>(i)]) continue;
    for (int j = 0; j < n && failing_[static_cast<std::size_t>(i)]; ++j)
      if (j != i && relocate(j, i)) {
        relocated = true;
        relocate(i, -1);
      }
  }
  // With `chains` (the gait search's last resort), still stuck where no single move helps (the
  // only removable finger cannot make the grasp without i force closure, the others cannot be
  // lifted): a chain of two helpers, j making k removable, k making i removable, then i. Kept
  // only if i moves.
  for (const auto& fl : check_.failing) {
    const int i = fl.second;
    if (!chains_ || !failing_[static_cast<std::size_t>(i)] || removable(i)) continue;
    for (int k = 0; k < n && failing_[static_cast<std::size_t>(i)]; ++k) {
      if (k == i || removable(k)) continue;  // a removable k was tried as a single helper
      for (int j = 0; j < n && failing_[static_cast<std::size_t>(i)]; ++j) {
        if (j == i || j == k) continue;
        const Undo undo = save();
        if (relocate(j, k) && relocate(k, i) && relocate(i, -1)) {
          relocated = true;
        } else {
          load(undo);
        }
      }
    }
  }
  return relocated;
}

bool RelocationPhase::removable(int i) const {
  return ctx_.epsilon(contacts_without(contacts_, i), ctx_.request.cone_edges) >= ctx_.request.min_epsilon;
}

RelocationPhase::Undo RelocationPhase::save() const {
  return {b_.snapshot(), contacts_, failing_, chosen_.size(), min_epsilon_, min_margin_};
}

void RelocationPhase::load(const Undo& u) {
  b_.restore(u.builder);
  contacts_ = u.contacts;
  failing_ = u.failing;
  chosen_.resize(u.chosen);
  min_epsilon_ = u.min_epsilon;
  min_margin_ = u.min_margin;
}

bool RelocationPhase::relocate(int i, int help) {
  const std::size_t fi = static_cast<std::size_t>(i);
  const PlanRequest& r = ctx_.request;
  const std::vector<SurfaceSample> hold = contacts_without(contacts_, i);
  int room_here = 0;
  const int full = static_cast<int>(ahead_.size());
  if (help < 0 && !failing_[fi]) {
    // A finger that can still follow is worth moving only if it would otherwise soon stop
    // (less than half the lookahead) and the move at least doubles its room.
    room_here = std::max(0, score_candidate(ctx_, i, b_.q[fi], ahead_, contacts_[fi], full).room);
    if (2 * room_here >= full) return false;
  }
  const double eps = ctx_.epsilon(hold, r.cone_edges);
  if (eps < r.min_epsilon) return false;
  const std::vector<int>* banned = nullptr;
  if (banned_)
    if (const auto it = banned_->find(i); it != banned_->end()) banned = &it->second;
  const auto choice = choose_relocation(ctx_, i, b_.pose(), contacts_, b_.q, ahead_, help, banned);
  if (!choice) return false;
  if (help < 0 && !failing_[fi] && 2 * room_here >= choice->room) return false;
  failing_[fi] = false;
  chosen_.emplace_back(i, choice->candidate);
  Relocation rel;
  rel.finger = i;
  rel.before_step = step_index_;
  rel.from = contacts_[fi].uv;
  rel.from_chart = contacts_[fi].chart;
  rel.to = choice->target.uv;
  rel.to_chart = choice->target.chart;
  rel.epsilon = eps;
  const int id = static_cast<int>(plan_.relocations.size());
  plan_.relocations.push_back(rel);
  min_epsilon_ = std::min(min_epsilon_, eps);
  min_margin_ = std::min(min_margin_, choice->path.min_margin);
  append_flows(i, *choice, id);
  // The state holds the unwrapped v; the sample keeps it too (lift wraps it).
  contacts_[fi] = choice->target;
  contacts_[fi].uv = Vec2(b_.x[finger_coordinate(i, 0)], b_.x[finger_coordinate(i, 1)]);
  return true;
}

void RelocationPhase::append_flows(int i, const RelocationChoice& choice, int id) {
  const std::size_t fi = static_cast<std::size_t>(i);
  // Moving-off flow z_i: 0 -> h, moving-on flows at height h (u_i, v_i in charts of the surface,
  // or x, y, z in the space chart), z_i: h -> 0.
  const std::vector<int> holding = all_but(ctx_.fingers, i);
  const double h = choice.path.height;
  const int zc = finger_coordinate(i, 2);
  const Vec3 top = ctx_.tip(i, contacts_[fi].uv, h, b_.charts[fi]);  // the fingertip at the top of the lift
  b_.add(zc, h, holding, -1, id, joints_at(i, top));
  if (!choice.path.space.empty()) {
    append_space_flows(i, choice, id, holding, top);
  } else {
    append_leg_flows(i, choice, id, holding);
  }
  std::vector<JointVec> q_down = b_.q;
  q_down[fi] = choice.path.q_end;
  b_.add(zc, -h, holding, -1, id, q_down);
}

std::vector<JointVec> RelocationPhase::joints_at(int i, const Vec3& tip) const {
  const std::size_t fi = static_cast<std::size_t>(i);
  // IK branch closest to the previous flow's end (the path check followed the same path
  // densely, so this is the continuous branch).
  std::vector<JointVec> qs = b_.q;
  JointVec qn;
  double m = 0;
  if (ik_step(ctx_.hand.fingers[fi], b_.pose().apply(tip), b_.q[fi], -kInf, qn, m, kInf)) qs[fi] = qn;
  return qs;
}

void RelocationPhase::append_space_flows(int i, const RelocationChoice& choice, int id,
                                         const std::vector<int>& holding, Vec3 at) {
  // At the top of the lift the fingertip's (u, v, z) are relabelled into the space chart (its
  // object-frame position less the chart's origin), moved one axis at a time through the
  // staircase's corners, and relabelled into the new contact's chart at the top of the descent.
  const SpaceChart space(ctx_.object);
  b_.relabel(i, space.coords(at), kSpaceChart);
  for (const Vec3& corner : choice.path.space) {
    for (int axis = 0; axis < 3; ++axis)
      if (corner[axis] != at[axis]) {
        const double d = corner[axis] - at[axis];
        at[axis] = corner[axis];
        b_.add(finger_coordinate(i, axis), d, holding, -1, id, joints_at(i, at));
      }
  }
  b_.relabel(i, Vec3(choice.path.end_uv.x(), choice.path.end_uv.y(), choice.path.height), choice.path.end_chart);
}

void RelocationPhase::append_leg_flows(int i, const RelocationChoice& choice, int id, const std::vector<int>& holding) {
  const std::size_t fi = static_cast<std::size_t>(i);
  const PlanRequest& r = ctx_.request;
  const double h = choice.path.height;
  // A chart leg lasts long enough for the fingertip's peak speed to stay below kMaxFreeTipSpeed
  // at its stretch (longer only on charts that squeeze the surface), and is cut into several
  // flows of its coordinate where that saves time (leg_timing.hpp). 10 % below the cap: the
  // stretch is sampled (chords <= kStretchGap), and high above a mesh the sampled value can miss
  // some of it (cow.off at h = 0.2: 6.5 % measured).
  const LegTiming timing{r.time_scaling, r.chart_speed, kMaxFreeTipSpeed / 1.1, r.min_segment_duration};
  // The chart legs (u then v, v then u, or a staircase): each moves one coordinate. On an
  // atlas a leg in another chart starts with the fingertip's (u, v) relabelled into it (the
  // same point at the same height; no flow, no time).
  for (const ChartLeg& g : choice.path.legs) {
    if (g.chart != b_.charts[fi]) b_.relabel(i, g.start, g.chart);
    const Vec2 &at = g.start, &next = g.end;
    const int axis = next.x() != at.x() ? 0 : 1;
    const double d = (next - at)[axis];
    double t = 0, moved = 0;
    for (const LegPiece& piece : cut_leg(timing, d, g.stretch)) {
      const bool last = piece.t == 1.0;
      const double dk = last ? d - moved : d * (piece.t - t);
      b_.add(finger_coordinate(i, axis), dk, holding, -1, id,
             joints_at(i, ctx_.tip(i, last ? next : Vec2(at + (next - at) * piece.t), h, g.chart)), piece.duration);
      moved += dk;
      t = piece.t;
    }
  }
}

}  // namespace strata::detail
