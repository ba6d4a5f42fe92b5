// Algorithm 1 of the paper, steps 1-6: initial grasp, reference conversion into palm-axis
// flows, stratified motion planning (one flow at a time) and finger relocation by
// moving-off flows. See docs/planner.md.
#include "strata/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "initial_grasp.hpp"
#include "plan_builder.hpp"
#include "planner_context.hpp"
#include "reference_conversion.hpp"
#include "relocation.hpp"
#include "step_check.hpp"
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
using detail::PlanBuilder;
using detail::StepCheck;
using detail::all_but;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

double default_lift_height(const Object& object) {
  return std::max(PlanRequest{}.lift_height, 0.02 * object.bounds().diagonal());
}

double grasp_epsilon(const Object& object, const std::vector<Vec2>& contacts, const PlanRequest& request) {
  std::vector<SurfaceCoords> c;
  for (const Vec2& uv : contacts) c.push_back({uv.x(), uv.y(), 0, 0});
  return grasp_epsilon(object, c, request);
}

double grasp_epsilon(const Object& object, const std::vector<SurfaceCoords>& contacts, const PlanRequest& request) {
  require(object.has_chart(), "object '" + object.name() + "' has no (u, v) chart");
  const Box3 b = object.bounds();
  std::vector<GraspContact> g;
  for (const SurfaceCoords& c : contacts) {
    const Lifted l = object.lift({c.u, c.v, 0, c.chart}, ProjectionMode::smooth);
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

}  // namespace

std::vector<SurfaceCoords> choose_initial_grasp_coords(const Object& object, const Hand& hand,
                                                       const PlanRequest& request) {
  check_inputs(object, hand, request);
  const detail::CandidateSource first = detail::preferred_candidates(object.domain());
  detail::GraspChoice g;
  try {
    g = detail::initial_grasp(PlannerContext(object, hand, request, first), detail::step_fraction(request));
  } catch (const detail::CandidateFailure& e) {
    try {
      g = detail::initial_grasp(PlannerContext(object, hand, request, detail::other_candidates(first)), detail::step_fraction(request));
    } catch (const detail::CandidateFailure&) {
      throw PlanNotFound(e.what());
    }
  }
  std::vector<SurfaceCoords> out;
  for (const auto& s : g.contacts) out.push_back(s.coords());
  return out;
}

std::vector<Vec2> choose_initial_grasp(const Object& object, const Hand& hand, const PlanRequest& request) {
  std::vector<Vec2> out;
  for (const SurfaceCoords& c : choose_initial_grasp_coords(object, hand, request)) out.emplace_back(c.u, c.v);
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
  // The steps all turn about the goal's axis: the angle turned so far is the done fraction of
  // the goal's (the rotation matrix alone would say 88 deg after 272).
  m << " (object turned " << (1 - remaining) * r.angle * 180 / 3.14159265358979323846 << " deg";
  if (b.x.head<3>().norm() > 0) m << ", moved " << b.x.head<3>().norm();
  m << ")";
  if (!chk.failing.empty()) {
    const int i = chk.failing.front().second;
    m << " finger " << i + 1 << " (" << ctx.hand.fingers[static_cast<std::size_t>(i)].name
      << ") cannot follow the next local step: " << chk.reason
      << "; and no relocation found a new contact it can hold with joint margin "
      << r.joint_margin << " rad, links clear of the object and of the other fingers, lift height " << r.lift_height
      << ", and a force-closure grasp (mu " << r.friction << ") while it is away";
  } else {
    m << " no relocation lets every finger follow the next local step";
  }
  m << "; try a larger friction coefficient, a smaller joint margin or lift height";
  if (r.translation.norm() > 0) m << ", or a smaller translation";
  return m.str();
}

// The stuck state that got furthest (least of the motion remaining), with its message.
struct Furthest {
  double remaining = 2;
  std::string message;
  void offer(double r, const std::string& m) {
    if (r < remaining) remaining = r, message = m;
  }
};

// Collision-check work over all attempts of one plan_manipulation call.
struct CheckWork {
  long checks = 0, queries = 0;
  std::chrono::steady_clock::time_point deadline;  // PlanRequest::time_limit after the start
  // For the time limit's message: the stuck state that got furthest over all attempts, and
  // where the search was (whether any attempt found an initial grasp, the largest part of the
  // motion planned).
  Furthest furthest;
  bool grasped = false;
  double done = 0;
};

// Steps 1-6 with one candidate source and one relocation policy (PlannerContext::keep_relocatable).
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
  ctx.deadline = work.deadline;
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
  plan.chart_count = object.chart_count();
  plan.initial_rotation = Mat3::Identity();
  plan.goal_rotation = axis_angle_rotation(r.axis, r.angle) * plan.initial_rotation;
  plan.goal_position = r.translation;

  // Step 4: local steps of at most max_step_angle / max_step_length; the steps all rotate about
  // the same axis, so their product is exactly Rot(axis, angle) whatever their sizes.
  const double f_max = detail::step_fraction(r);
  const double f_min = f_max / 64;

  // Step 1: initial grasp.
  detail::GraspChoice grasp = detail::initial_grasp(ctx, f_max);
  work.grasped = true;

  PlanBuilder b(plan, ctx);
  b.x = Eigen::VectorXd::Zero(StateLayout::dim_for(n));
  b.charts.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const SurfaceSample& c = grasp.contacts[static_cast<std::size_t>(i)];
    b.relabel(i, c.uv, c.chart);
  }
  plan.initial_charts = b.charts;
  b.q = grasp.q;
  plan.initial_state = b.x;
  plan.initial_joints = b.q;
  // Where the motion is; a checkpoint keeps a copy of it.
  struct Motion {
    double remaining = 1, f = 0, min_eps = kInf, min_margin = kInf;
    int step_index = 0;
    std::vector<SurfaceSample> contacts;
  } motion;
  motion.f = f_max;
  motion.contacts = grasp.contacts;
  double &remaining = motion.remaining, &f = motion.f, &min_eps = motion.min_eps, &min_margin = motion.min_margin;
  int& step_index = motion.step_index;
  std::vector<SurfaceSample>& contacts = motion.contacts;
  for (int i = 0; i < n; ++i)
    min_margin = std::min(min_margin, joint_margin(hand.fingers[static_cast<std::size_t>(i)], b.q[static_cast<std::size_t>(i)]));

  // Runs a relocation phase; its smallest hold epsilon and path margin count for the plan's.
  auto run_phase = [&](detail::RelocationPhase& phase) {
    const bool moved = phase.run();
    min_eps = std::min(min_eps, phase.min_epsilon());
    min_margin = std::min(min_margin, phase.min_margin());
    return moved;
  };
  const std::vector<int> everyone = all_but(n, -1);
  int stalls = 0;
  bool any_motion = r.angle != 0 || r.translation.norm() > 0;
  // The gait search (docs/planner.md, "Gait search"): a checkpoint before every relocation phase
  // that relocated a finger. When the motion gets stuck (in the keep-relocatable attempt), the
  // latest checkpoint is restored and its phase runs again with its first choice banned; bounded
  // and deterministic.
  struct Checkpoint {
    PlanBuilder::Snapshot builder;
    Motion motion;
    std::map<int, std::vector<int>> banned;  // finger -> candidates the phase must not choose
    std::pair<int, int> first{-1, -1};       // the phase's first relocation (finger, candidate)
    int retries = 0;
  };
  std::vector<Checkpoint> checkpoints;
  std::optional<Checkpoint> restored;  // the checkpoint whose phase runs next
  int backtracks = 0, chain_phases = 0;
  // Relocating earlier (the keep-relocatable attempt only): the state before each of the last
  // kEarlySteps local steps. A finger stuck where its contact has drifted to the edge of its
  // workspace often cannot be relocated there (its lifted reach no longer joins the new contacts);
  // a step or two earlier it can.
  struct Before {
    PlanBuilder::Snapshot builder;
    Motion motion;
  };
  std::deque<Before> history;
  std::set<std::pair<int, int>> early_tried;  // (step index, finger)
  int early_moves = 0;
  Furthest stuck;  // in this attempt
  while (any_motion && remaining > 0) {
    const double f_try = std::min(f, remaining);
    const LocalStep step = make_local_step(r.axis, r.angle, r.translation, f_try);
    const std::vector<ObjectFlow> flows = detail::step_flows(step);
    const StepCheck chk = detail::check_step(ctx, b.pose(), flows, contacts, b.q);
    if (chk.ok) {
      if (ctx.keep_relocatable) {
        history.push_back({b.snapshot(), motion});
        if (history.size() > detail::kEarlySteps) history.pop_front();
      }
      // Step 5: the local step as flows about the palm axes (and along them), one at a time.
      for (std::size_t k = 0; k < flows.size(); ++k)
        b.add(flows[k].coordinate, flows[k].delta, everyone, step_index, -1, chk.q_after[k]);
      min_margin = std::min(min_margin, chk.min_margin);
      remaining = (f_try >= remaining) ? 0 : remaining - f_try;
      work.done = std::max(work.done, 1 - remaining);
      ++step_index;
      stalls = 0;
      f = std::min(f_max, 2 * f);
      continue;
    }
    // Step 6: a relocation phase (relocation.hpp).
    bool relocated = false;
    if (n > 3) {
      Checkpoint cp = restored ? std::move(*restored) : Checkpoint{};
      restored.reset();
      cp.builder = b.snapshot();
      cp.motion = motion;
      detail::RelocationPhase phase(ctx, plan, b, contacts, chk, detail::lookahead(r, b.pose(), f_try, remaining, detail::kLookahead),
                                    step_index, &cp.banned);
      relocated = run_phase(phase);
      if (relocated) {
        cp.first = phase.chosen().front();
        checkpoints.push_back(std::move(cp));
      }
    }
    // The search budget is counted over every attempt (work: the ones before this one).
    if (static_cast<double>(work.queries + ctx.distance_queries.load()) > r.max_distance_queries)
      throw Error("search budget exhausted: " + (stuck.message.empty() ? stuck_message(ctx, b, chk, remaining) : stuck.message) +
                  " (the planner used its " + std::to_string(static_cast<long>(r.max_distance_queries)) +
                  " distance queries; PlanRequest::max_distance_queries raises the budget)");
    // Relocation phases that do not let the step through are retried twice, then the step is halved.
    if (relocated && ++stalls <= 2) continue;
    stalls = 0;
    f /= 2;
    if (f >= f_min) continue;
    // Stuck: back to the latest checkpoint with retries left, its phase's first choice banned.
    stuck.offer(remaining, stuck_message(ctx, b, chk, remaining));
    work.furthest.offer(stuck.remaining, stuck.message);
    // Only the second attempt searches: the greedy first one is cheap and plans the paper's task.
    // First: relocate the stuck finger a step or two earlier. Going back drops the segments
    // after that state, so the planner goes on from there either way (if nothing moved, it
    // replans the same steps, gets stuck again and, each (step, finger) tried once, backtracks).
    if (ctx.keep_relocatable && !chk.failing.empty() && early_moves < detail::kMaxEarlyMoves) {
      const int finger = chk.failing.front().second;
      bool went_back = false, moved = false;
      std::size_t kept = 0;  // segments kept from before the state it went back to
      while (!history.empty() && !moved) {
        Before before = std::move(history.back());
        history.pop_back();
        if (!early_tried.insert({before.motion.step_index, finger}).second) continue;
        b.restore(before.builder);
        motion = before.motion;
        went_back = true;
        kept = before.builder.segments;
        StepCheck forced;
        forced.ok = false;
        forced.failing = {{0, finger}};
        detail::RelocationPhase phase(ctx, plan, b, contacts, forced,
                                      detail::lookahead(r, b.pose(), f_max, remaining, detail::kLookahead), step_index);
        moved = run_phase(phase);
      }
      if (went_back) {
        // Checkpoints taken after that state belong to the motion it undid.
        while (!checkpoints.empty() && checkpoints.back().builder.segments > kept) checkpoints.pop_back();
        history.clear();
        stalls = 0;
        if (moved) ++early_moves, f = f_max;
        continue;
      }
    }
    while (!checkpoints.empty() && checkpoints.back().retries >= detail::kMaxPhaseRetries) checkpoints.pop_back();
    if (!ctx.keep_relocatable || checkpoints.empty() || backtracks >= detail::kMaxBacktracks) {
      // The last resort, once backtracking is spent (the keep-relocatable attempt only): a phase
      // that may move two helpers before the stuck finger (relocation.hpp). So every plan found
      // without it stays as it was.
      if (ctx.keep_relocatable && chain_phases < detail::kMaxChainPhases) {
        ++chain_phases;
        detail::RelocationPhase phase(ctx, plan, b, contacts, chk, detail::lookahead(r, b.pose(), f_max, remaining, detail::kLookahead),
                                      step_index, nullptr, true);
        if (run_phase(phase)) {
          history.clear();
          stalls = 0;
          f = f_max;
          continue;
        }
      }
      throw GoalNotReachable(stuck.message);
    }
    ++backtracks;
    Checkpoint cp = std::move(checkpoints.back());
    checkpoints.pop_back();
    cp.banned[cp.first.first].push_back(cp.first.second);
    ++cp.retries;
    b.restore(cp.builder);
    motion = cp.motion;
    history.clear();  // its states came after the checkpoint
    stalls = 0;
    restored = std::move(cp);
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
  work.deadline = clock_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(request.time_limit));
  auto plan_from = [&](detail::CandidateSource source) {
    try {
      return plan_with(object, hand, request, source, false, work);
    } catch (const GoalNotReachable& first) {
      try {
        return plan_with(object, hand, request, source, true, work);
      } catch (const GoalNotReachable&) {
        // The attempt that got furthest says best where the motion is blocked.
        throw GoalNotReachable(work.furthest.message.empty() ? first.what() : work.furthest.message);
      }
    }
  };
  // The preferred candidates first; if they cannot plan the task (no initial grasp, a finger
  // touching none of them, the motion stuck), the other source (docs/planner.md, "Candidates").
  // Errors report the first source's failure.
  const detail::CandidateSource first = detail::preferred_candidates(object.domain());
  Plan plan;
  try {
    try {
      plan = plan_from(first);
    } catch (const detail::CandidateFailure& e) {
      try {
        plan = plan_from(detail::other_candidates(first));
      } catch (const detail::CandidateFailure&) {
        throw PlanNotFound(e.what());
      }
    }
  } catch (const detail::TimeLimitReached& e) {
    // Where the search had got: the user can tell a goal nearly reached from one far off.
    std::ostringstream m;
    m.precision(3);
    m << e.what();
    if (!work.grasped) m << "; no initial grasp was found by then";
    else if (!work.furthest.message.empty()) m << "; the search had got furthest here: " << work.furthest.message;
    else m << "; " << 100 * work.done << "% of the motion was planned by then";
    throw Error(m.str());
  }
  plan.summary.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  plan.summary.collision_checks = work.checks;
  plan.summary.distance_queries = work.queries;
  return plan;
}

}  // namespace strata
