// Algorithm 1 of the paper, steps 1-6: initial grasp, reference conversion into palm-axis
// flows, stratified motion planning (one flow at a time) and finger relocation by
// moving-off flows. See docs/planner.md.
#include "strata/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "grasp_selection.hpp"
#include "planner_context.hpp"
#include "strata/fictitious/fictitious_system.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/grasp_quality.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/palm_flows.hpp"

namespace strata {
namespace {

using detail::ObjectFlow;
using detail::PlannerContext;
using detail::Pose;
using detail::SurfaceSample;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Builds the plan's segments while keeping the current state, pose and joints.
class PlanBuilder {
 public:
  PlanBuilder(Plan& plan, const PlannerContext& ctx) : plan_(plan), ctx_(ctx), fsys_(ctx.fingers) {}

  Eigen::VectorXd x;
  Mat3 R = Mat3::Identity();
  std::vector<JointVec> q;
  double t = 0;

  Pose pose() const { return {x.head<3>(), R}; }

  // Appends a flow of `coordinate` by delta; q_end are the joints at its end.
  // min_duration: a floor on the flow's duration (chart flows over a stretched chart).
  void add(int coordinate, double delta, const std::vector<int>& contacts, int step, int relocation,
           const std::vector<JointVec>& q_end, double min_duration = 0) {
    if (delta == 0) return;
    check_stratum(coordinate, contacts);
    Segment s;
    s.t0 = t;
    s.t1 = t + std::max(duration(coordinate, delta), min_duration);
    s.coordinate = coordinate;
    s.start = x[coordinate];
    s.delta = delta;
    s.contacts = contacts;
    s.step = step;
    s.relocation = relocation;
    s.x0 = x;
    s.R0 = R;
    s.q0 = q;
    plan_.segments.push_back(std::move(s));
    x[coordinate] += delta;
    if (coordinate >= 3 && coordinate < 6) R = axis_rotation(coordinate - 3, delta) * R;  // palm-frame ω
    q = q_end;
    t = plan_.segments.back().t1;
  }

 private:
  double duration(int coordinate, double delta) const {
    const PlanRequest& r = ctx_.request;
    double speed = r.linear_speed;
    if (coordinate >= 3 && coordinate < 6) speed = r.angular_speed;
    if (coordinate >= 6 && (coordinate - 6) % 3 != 2) speed = r.chart_speed;
    return std::max(r.min_segment_duration, peak_rate(r.time_scaling) * std::abs(delta) / speed);
  }

  // Steps 2-3: every flow must be an input of the stratum it runs in (Σ_f, Definition 7):
  // p, phi anywhere; u_i, v_i, z_i only while finger i is free.
  void check_stratum(int coordinate, const std::vector<int>& contacts) {
    std::uint64_t mask = 0;
    for (int c : contacts) mask |= std::uint64_t{1} << c;
    auto it = inputs_.find(mask);
    if (it == inputs_.end()) {
      const StratumSystem sys = fsys_.stratum_system(Stratum(ctx_.fingers, mask));
      it = inputs_.emplace(mask, sys.coordinates).first;
    }
    if (std::find(it->second.begin(), it->second.end(), coordinate) == it->second.end())
      throw Error("internal planner error: flow of coordinate " + std::to_string(coordinate) +
                  " is not an input of its stratum");
  }

  Plan& plan_;
  const PlannerContext& ctx_;
  FictitiousSystem fsys_;
  std::map<std::uint64_t, std::vector<int>> inputs_;
};

std::vector<int> all_but(int n, int skip) {
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (i != skip) out.push_back(i);
  return out;
}

// Poses of `steps` local steps of fraction f from pose, capped at the remaining fraction.
std::vector<Pose> lookahead(const PlanRequest& r, const Pose& start, double f, double remaining, int steps) {
  std::vector<Pose> poses{start};
  Pose pose = start;
  for (int k = 0; k < steps && remaining > 0; ++k) {
    const double fk = std::min(f, remaining);
    remaining -= fk;
    pose = detail::append_flow_poses(pose, detail::step_flows(make_local_step(r.axis, r.angle, r.translation, fk)),
                                     poses);
  }
  return poses;
}

// Result of checking one local step with the current contacts.
struct StepCheck {
  bool ok = true;
  std::vector<std::pair<int, int>> failing;     // (first failing sample, finger)
  std::vector<std::vector<JointVec>> q_after;   // per flow, joints of every finger at its end
  double min_margin = kInf;
};

StepCheck check_step(const PlannerContext& ctx, const Pose& start, const std::vector<ObjectFlow>& flows,
                     const std::vector<SurfaceSample>& contacts, const std::vector<JointVec>& q) {
  std::vector<Pose> poses;
  std::vector<int> flow_end;
  detail::append_flow_poses(start, flows, poses, &flow_end);
  StepCheck c;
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
    detail::ClearanceTracker clearance(ctx, i, s.ball);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      JointVec qn;
      double m = 0;
      const Vec3 xl = x + ctx.request.lift_height * s.normal;
      const Pose& before = k == 0 ? start : poses[k - 1];
      if (!detail::ik_step(f, poses[k].apply(x), qi, ctx.request.joint_margin, qn, m) ||
          !detail::liftable(f, poses[k].apply(xl), qn, ctx.request.joint_margin) ||
          !clearance.step(poses[k], qn, detail::sample_spread(before, poses[k], qi, qn))) {
        c.ok = false;
        c.failing.emplace_back(static_cast<int>(k), i);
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
        auto motion = [&](std::size_t f) {
          const Finger& fi = ctx.hand.fingers[f];
          const JointVec& prev = k == 0 ? q[f] : q_at[f][k - 1];
          return (q_at[f][k] - prev).cwiseAbs().sum() * (fi.l0 + fi.l1 + fi.l2);
        };
        if (!ctx.clears_finger(i, q_at[a][k], j, q_at[b][k], motion(a) + motion(b))) {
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

}  // namespace

double default_lift_height(const Object& object) {
  return std::max(PlanRequest{}.lift_height, 0.02 * object.bounds().diagonal());
}

double grasp_epsilon(const Object& object, const std::vector<Vec2>& contacts, const PlanRequest& request) {
  require(object.has_chart(), "object '" + object.name() + "' has no (u, v) chart");
  const ChartDomain d = object.domain();
  const Box3 b = object.bounds();
  std::vector<GraspContact> g;
  for (const Vec2& uv : contacts) {
    const Lifted l = object.lift(normalize_coords(d, {uv.x(), uv.y(), 0}), ProjectionMode::smooth);
    g.push_back({l.point, l.normal});
  }
  GraspQualityOptions opt;
  opt.friction = request.friction;
  opt.cone_edges = request.cone_edges;
  opt.torque_scale = 0.5 * (b.hi - b.lo).maxCoeff();
  return ferrari_canny_epsilon(g, Vec3::Zero(), opt);
}

namespace {

void check_inputs(const Object& object, const Hand& hand, const PlanRequest& request) {
  validate_request(request);
  validate_hand(hand);
  require(object.has_chart(), "object '" + object.name() +
                                  "' has no (u, v) chart; the planner moves fingers in chart coordinates");
  // No bound from the smooth shell's reach: a lifted fingertip follows lift(u, v, z) at any
  // height, and its clearance is checked with exact distances (collision.hpp), not assumed.
}

// Algorithm 1 step 3 before any search: Goodwine's test (Theorem 1) on the strata the hand can
// use, the bottom and every stratum with one finger away that still holds the object (>= 3
// contacts). "" if they span the state space (every finger can be relocated), else why not.
std::string relocation_verdict(const Hand& hand) {
  const int n = hand.size();
  const FictitiousSystem fsys(n);
  std::vector<Stratum> usable{Stratum::bottom(n)}, lacking;
  for (const Stratum& st : one_free_strata(n)) (st.admissible() ? usable : lacking).push_back(st);
  const auto result = fsys.controllability(usable, Eigen::VectorXd::Zero(fsys.layout().dim()), false, 2);
  if (result.controllable) return "";
  std::string names;
  for (const Stratum& st : lacking) names += (names.empty() ? "" : ", ") + st.label();
  return "hand '" + hand.name + "' has " + std::to_string(n) + " fingers and cannot relocate one: with a finger away " +
         "only " + std::to_string(n - 1) + " hold the object (at least " + std::to_string(kMinContacts) +
         " must), so it lacks the strata " + names + " and the stratified controllability test fails (rank " +
         std::to_string(result.rank) + " of " + std::to_string(result.dim) +
         "); only motions its fingers can follow without relocating are possible";
}

double step_fraction(const PlanRequest& r) {
  double f = 1;
  if (r.angle != 0) f = std::min(f, r.max_step_angle / std::abs(r.angle));
  const double len = r.translation.norm();
  if (len > 0) f = std::min(f, r.max_step_length / len);
  return f;
}

// Local steps the planner looks ahead when it scores contacts (room).
constexpr int kLookahead = 4;

// Step 1. The room of a candidate contact is measured over the first kLookahead local steps;
// if no grasp among the roomy candidates is force closure with any one finger away (a long
// lookahead leaves few candidates on some objects, e.g. a slender ellipsoid turned by 360
// degrees), the room is measured over fewer steps (3, 2, 1): the grasp then needs an earlier
// relocation, which the planner makes anyway.
detail::GraspChoice initial_grasp(const PlannerContext& ctx, double f_max) {
  const PlanRequest& r = ctx.request;
  double best = 0;
  // More steps than the whole motion has would give the same poses.
  const int most = std::clamp(static_cast<int>(std::ceil(1 / f_max)), 1, kLookahead);
  // Then, if none is found, the same with the graded search (detail::initial_grasp, thorough),
  // which is only needed on irregular objects; grasps found the first way stay as they were.
  // Surface-spread candidates (irregular objects) get the graded search at once (it starts with
  // the same ascent).
  std::vector<bool> passes{false, true};
  if (ctx.candidate_source == detail::CandidateSource::surface_spread) passes = {true};
  for (const bool thorough : passes)
    for (int steps = most; steps >= 1; --steps) {
      const detail::GraspChoice g = detail::initial_grasp(ctx, lookahead(r, Pose{}, f_max, 1.0, steps), thorough);
      if (g.found) return g;
      best = std::max(best, g.hold_epsilon);
      if (!r.initial_contacts.empty()) break;  // explicit contacts do not depend on the lookahead
    }
  throw detail::CandidateFailure("no initial grasp found on object '" + ctx.object.name() +
              "' whose grasps with one finger away are force closure (best epsilon " + std::to_string(best) +
              ", need " + std::to_string(r.min_epsilon) + " with mu = " + std::to_string(r.friction) +
              "); try a larger friction coefficient or explicit initial contacts");
}

}  // namespace

std::vector<Vec2> choose_initial_grasp(const Object& object, const Hand& hand, const PlanRequest& request) {
  check_inputs(object, hand, request);
  const detail::CandidateSource first = detail::preferred_candidates(object.domain());
  detail::GraspChoice g;
  try {
    g = initial_grasp(PlannerContext(object, hand, request, first), step_fraction(request));
  } catch (const detail::CandidateFailure& e) {
    try {
      g = initial_grasp(PlannerContext(object, hand, request, detail::other_candidates(first)), step_fraction(request));
    } catch (const detail::CandidateFailure&) {
      throw Error(e.what());
    }
  }
  std::vector<Vec2> out;
  for (const auto& s : g.contacts) out.push_back(s.uv);
  return out;
}

namespace {

// Thrown by plan_with when the relocation phases cannot let the motion through.
struct GoalNotReachable : detail::CandidateFailure {
  using CandidateFailure::CandidateFailure;
};

// Why the motion cannot go on, in the user's terms: how far it got, which finger cannot follow
// the next step from which pose, and what blocks it.
std::string stuck_message(const PlannerContext& ctx, const PlanBuilder& b, const StepCheck& chk, double remaining) {
  const PlanRequest& r = ctx.request;
  std::ostringstream m;
  m.precision(3);
  m << "goal not reachable: after " << (1 - remaining) * 100 << "% of the motion";
  const std::string verdict = relocation_verdict(ctx.hand);
  if (!verdict.empty()) return m.str() + " the fingers cannot follow any further, and " + verdict;
  const Eigen::AngleAxisd turned(b.R);
  m << " (object turned " << turned.angle() * 180 / 3.14159265358979323846 << " deg";
  if (b.x.head<3>().norm() > 0) m << ", moved " << b.x.head<3>().norm();
  m << ")";
  if (!chk.failing.empty()) {
    const int i = chk.failing.front().second;
    m << " finger " << i + 1 << " (" << ctx.hand.fingers[static_cast<std::size_t>(i)].name
      << ") cannot follow the next local step, and no relocation found a new contact it can hold with joint margin "
      << r.joint_margin << " rad, links clear of the object and of the other fingers, lift height " << r.lift_height
      << ", and a force-closure grasp (mu " << r.friction << ") while it is away";
  } else {
    m << " no relocation lets every finger follow the next local step";
  }
  m << "; try a larger friction coefficient, a smaller joint margin or lift height";
  if (r.translation.norm() > 0) m << ", or a smaller translation";
  return m.str();
}

// Steps 1-6 with one candidate source and one relocation policy (PlannerContext::keep_relocatable).
// Collision-check work over all attempts of one plan_manipulation call.
struct CheckWork {
  long checks = 0, queries = 0;
};

Plan plan_with(const Object& object, const Hand& hand, const PlanRequest& request, detail::CandidateSource source,
               bool keep_relocatable, CheckWork& work) {
  PlannerContext ctx(object, hand, request, source);
  // Counted whether this attempt succeeds or throws.
  struct Count {
    const PlannerContext& ctx;
    CheckWork& work;
    ~Count() {
      work.checks += ctx.collision_checks.load();
      work.queries += ctx.distance_queries.load();
    }
  } count{ctx, work};
  ctx.keep_relocatable = keep_relocatable;
  const int n = ctx.fingers;
  const PlanRequest& r = request;

  Plan plan;
  plan.request = request;
  plan.object_name = object.name();
  if (const auto* scaled = dynamic_cast<const ScaledObject*>(&object)) {
    plan.fit_scale = scaled->scale();
    plan.fit_center = scaled->center();
  }
  plan.hand_name = hand.name;
  plan.fingers = n;
  plan.initial_rotation = Mat3::Identity();
  plan.goal_rotation = axis_angle_rotation(r.axis, r.angle) * plan.initial_rotation;
  plan.goal_position = r.translation;

  // Step 4: local steps of at most max_step_angle / max_step_length; the steps all rotate about
  // the same axis, so their product is exactly Rot(axis, angle) whatever their sizes.
  const double f_max = step_fraction(r);
  const double f_min = f_max / 64;

  // Step 1: initial grasp.
  detail::GraspChoice grasp = initial_grasp(ctx, f_max);
  std::vector<SurfaceSample> contacts = grasp.contacts;

  PlanBuilder b(plan, ctx);
  b.x = Eigen::VectorXd::Zero(6 + 3 * n);
  for (int i = 0; i < n; ++i) {
    b.x[finger_coordinate(i, 0)] = contacts[static_cast<std::size_t>(i)].uv.x();
    b.x[finger_coordinate(i, 1)] = contacts[static_cast<std::size_t>(i)].uv.y();
  }
  b.q = grasp.q;
  plan.initial_state = b.x;
  plan.initial_joints = b.q;
  double min_margin = kInf;
  for (int i = 0; i < n; ++i)
    min_margin = std::min(min_margin, joint_margin(hand.fingers[static_cast<std::size_t>(i)], b.q[static_cast<std::size_t>(i)]));

  const std::vector<int> everyone = all_but(n, -1);
  double remaining = 1, f = f_max;
  int step_index = 0, stalls = 0;
  double min_eps = kInf;
  bool any_motion = r.angle != 0 || r.translation.norm() > 0;
  while (any_motion && remaining > 0) {
    const double f_try = std::min(f, remaining);
    const LocalStep step = make_local_step(r.axis, r.angle, r.translation, f_try);
    const std::vector<ObjectFlow> flows = detail::step_flows(step);
    const StepCheck chk = check_step(ctx, b.pose(), flows, contacts, b.q);
    if (chk.ok) {
      // Step 5: the local step as flows about the palm axes (and along them), one at a time.
      for (std::size_t k = 0; k < flows.size(); ++k)
        b.add(flows[k].coordinate, flows[k].delta, everyone, step_index, -1, chk.q_after[k]);
      min_margin = std::min(min_margin, chk.min_margin);
      remaining = (f_try >= remaining) ? 0 : remaining - f_try;
      ++step_index;
      stalls = 0;
      f = std::min(f_max, 2 * f);
      continue;
    }
    // Step 6: a relocation phase. The fingers that cannot follow the step go first (earliest
    // failure first), then the others; each is relocated only if the grasp holding the object
    // without it is force closure, and (for the others) only if that gives it clearly more room.
    bool relocated = false;
    if (n > 3) {
      const std::vector<Pose> ahead = lookahead(r, b.pose(), f_try, remaining, kLookahead);
      std::vector<int> order;
      std::vector<bool> failing(static_cast<std::size_t>(n), false);
      for (const auto& fl : chk.failing) order.push_back(fl.second), failing[static_cast<std::size_t>(fl.second)] = true;
      for (int i = 0; i < n; ++i)
        if (!failing[static_cast<std::size_t>(i)]) order.push_back(i);
      // Relocates finger i (helping finger `help` if >= 0); false if not possible or not useful.
      auto relocate = [&](int i, int help) -> bool {
        // The grasp holding the object while finger i is away (pose independent).
        std::vector<SurfaceSample> hold;
        for (int j = 0; j < n; ++j)
          if (j != i) hold.push_back(contacts[static_cast<std::size_t>(j)]);
        int room_here = 0;
        if (help < 0 && !failing[static_cast<std::size_t>(i)]) {
          // A finger that can still follow is worth moving only if it would otherwise soon stop
          // (less than half the lookahead) and the move at least doubles its room.
          room_here = std::max(0, detail::score_candidate(ctx, i, b.q[static_cast<std::size_t>(i)], ahead,
                                                          contacts[static_cast<std::size_t>(i)],
                                                          static_cast<int>(ahead.size()))
                                      .room);
          if (2 * room_here >= static_cast<int>(ahead.size())) return false;
        }
        const double eps = ctx.epsilon(hold, r.cone_edges);
        if (eps < r.min_epsilon) return false;
        const auto choice = detail::choose_relocation(ctx, i, b.pose(), contacts, b.q, ahead, help);
        if (!choice) return false;
        if (help < 0 && !failing[static_cast<std::size_t>(i)] && 2 * room_here >= choice->room) return false;
          failing[static_cast<std::size_t>(i)] = false;
          Relocation rel;
          rel.finger = i;
          rel.before_step = step_index;
          rel.from = contacts[static_cast<std::size_t>(i)].uv;
          rel.to = choice->target.uv;
          rel.epsilon = eps;
          const int id = static_cast<int>(plan.relocations.size());
          plan.relocations.push_back(rel);
          min_eps = std::min(min_eps, eps);
          min_margin = std::min(min_margin, choice->path.min_margin);
          // Moving-off flow z_i: 0 -> h, moving-on flows u_i, v_i at height h, z_i: h -> 0.
          const std::vector<int> holding = all_but(n, i);
          const Vec2 from = rel.from;
          const double h = choice->path.height;
          // Joints at each flow's end: IK branch closest to the previous flow's end (the path
          // check followed the same path densely, so this is the continuous branch).
          auto joints_at = [&](const Vec2& uv, double z) {
            std::vector<JointVec> qs = b.q;
            JointVec qn;
            double m = 0;
            if (detail::ik_step(hand.fingers[static_cast<std::size_t>(i)], b.pose().apply(ctx.tip(i, uv, z)),
                                b.q[static_cast<std::size_t>(i)], -kInf, qn, m, kInf))
              qs[static_cast<std::size_t>(i)] = qn;
            return qs;
          };
          const int zc = finger_coordinate(i, 2);
          // A chart leg lasts long enough for the fingertip's peak speed to stay below
          // kMaxFreeTipSpeed at the leg's stretch (longer only on charts that squeeze the surface).
          auto leg_floor = [&](double delta, double stretch) {
            return peak_rate(r.time_scaling) * std::abs(delta) * stretch / detail::kMaxFreeTipSpeed;
          };
          b.add(zc, h, holding, -1, id, joints_at(from, h));
          // The chart legs (u then v, v then u, or a staircase): each moves one coordinate.
          Vec2 at = from;
          for (std::size_t k = 0; k < choice->path.corners.size(); ++k) {
            const Vec2& next = choice->path.corners[k];
            const int axis = next.x() != at.x() ? 0 : 1;
            const double d = (next - at)[axis];
            b.add(finger_coordinate(i, axis), d, holding, -1, id, joints_at(next, h), leg_floor(d, choice->path.stretch[k]));
            at = next;
          }
          std::vector<JointVec> q_down = b.q;
          q_down[static_cast<std::size_t>(i)] = choice->path.q_end;
          b.add(zc, -h, holding, -1, id, q_down);
          // The state holds the unwrapped v; the sample keeps it too (lift wraps it).
          contacts[static_cast<std::size_t>(i)] = choice->target;
          contacts[static_cast<std::size_t>(i)].uv =
              Vec2(b.x[finger_coordinate(i, 0)], b.x[finger_coordinate(i, 1)]);
          relocated = true;
          return true;
      };
      for (const int i : order) relocate(i, -1);
      // A finger that still cannot follow, because the grasp without it is not force closure:
      // first move another finger so that it becomes force closure, then move this one.
      for (const auto& fl : chk.failing) {
        const int i = fl.second;
        if (!failing[static_cast<std::size_t>(i)]) continue;
        for (int j = 0; j < n && failing[static_cast<std::size_t>(i)]; ++j)
          if (j != i && relocate(j, i)) relocate(i, -1);
      }
    }
    // Relocation phases that do not let the step through are retried twice, then the step is halved.
    if (relocated && ++stalls <= 2) continue;
    stalls = 0;
    f /= 2;
    if (f < f_min) throw GoalNotReachable(stuck_message(ctx, b, chk, remaining));
  }

  plan.final_state = b.x;
  plan.final_rotation = b.R;
  PlanSummary& s = plan.summary;
  s.relocations = static_cast<int>(plan.relocations.size());
  s.local_steps = step_index;
  s.duration = plan.duration();
  s.final_position_error = (b.x.head<3>() - plan.goal_position).norm();
  s.final_orientation_error = rotation_distance(b.R, plan.goal_rotation);
  s.min_epsilon = plan.relocations.empty() ? ctx.epsilon(contacts, r.cone_edges) : min_eps;
  s.min_joint_margin = min_margin;
  return plan;
}

}  // namespace

Plan plan_manipulation(const Object& object, const Hand& hand, const PlanRequest& request) {
  const auto clock_start = std::chrono::steady_clock::now();
  check_inputs(object, hand, request);
  // Steps 1-6 with one candidate source: the first relocation policy, and if the motion gets
  // stuck (the relocations chose contacts that left too few fingers removable) again with
  // contacts that keep every one-finger-away grasp force closure whenever a candidate allows it.
  CheckWork work;
  auto plan_from = [&](detail::CandidateSource source) {
    try {
      return plan_with(object, hand, request, source, false, work);
    } catch (const GoalNotReachable& first) {
      try {
        return plan_with(object, hand, request, source, true, work);
      } catch (const GoalNotReachable&) {
        throw GoalNotReachable(first.what());
      }
    }
  };
  // The preferred candidates first; if they cannot plan the task (no initial grasp, a finger
  // touching none of them, the motion stuck), the other source (docs/planner.md, "Candidates").
  // Errors report the first source's failure.
  const detail::CandidateSource first = detail::preferred_candidates(object.domain());
  Plan plan;
  try {
    plan = plan_from(first);
  } catch (const detail::CandidateFailure& e) {
    try {
      plan = plan_from(detail::other_candidates(first));
    } catch (const detail::CandidateFailure&) {
      throw Error(e.what());
    }
  }
  plan.summary.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  plan.summary.collision_checks = work.checks;
  plan.summary.distance_queries = work.queries;
  return plan;
}

}  // namespace strata
