#pragma once
// Internal to the planner: where to put fingers (Algorithm 1, steps 1 and 6).
// A candidate's "room" is how many consecutive poses of the motion that follows the finger
// can track from it inside its joint limits with the requested margin.
#include <optional>
#include <vector>

#include "leg_timing.hpp"
#include "planner_context.hpp"

namespace strata::detail {

struct CandidateScore {
  int index = -1;     ///< into the candidate list
  int room = 0;       ///< poses tracked (poses[0] is the put-down pose itself)
  double margin = 0;  ///< min joint margin over the tracked poses
  JointVec q0 = JointVec::Zero();  ///< joints at poses[0]
};

/// Scores one candidate contact of finger i along poses, following at most `cap` poses (so
/// room <= cap; room = -1 if not reachable at poses[0]). index is left at -1.
CandidateScore score_candidate(const PlannerContext& ctx, int finger, const JointVec& q_ref,
                               const std::vector<Pose>& poses, const SurfaceSample& candidate, int cap);

/// One move of a relocation path at height h: one coordinate of chart `chart` from start to end
/// (they differ in u or in v only). On an atlas consecutive legs may be in different charts:
/// the fingertip's (u, v) are relabelled between them, at the same point (Object::convert).
struct ChartLeg {
  int chart = 0;
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();
  /// |d fingertip| / |d(u, v)| sampled between consecutive IK samples (object frame): the
  /// leg's timing (leg_timing.hpp).
  std::vector<StretchSample> stretch;
};

/// The lift - move u - move v - put down path of a relocation (or v before u, or a staircase of
/// such moves), checked by IK.
struct RelocationPath {
  bool ok = false;
  double min_margin = 0;
  /// The z the fingertip lifts to: the request's lift height h, raised where the lift is not
  /// along the true normal (a mesh's interpolated normals) so that the tip really is h away
  /// from the object at the top of the lift.
  double height = 0;
  JointVec q_end = JointVec::Zero();
  /// The moves at height h after the lift, in order: two for the L-shaped paths, more for a
  /// staircase (surface-spread candidates, docs/planner.md). The last one ends at the new
  /// contact, in its chart (with v unwrapped next to the start: the shortest way round).
  /// Empty for a path through the space chart.
  std::vector<ChartLeg> legs;
  /// A path through free space instead (space_chart.hpp): the fingertip centre's object-frame
  /// positions at the corners of a staircase of one-axis moves, from the top of the lift (not
  /// included) to the top of the descent onto the new contact. Empty for a path in charts.
  std::vector<Vec3> space;
  /// The new contact's (u, v) (unwrapped next to the start in the last leg's chart) and chart.
  Vec2 end_uv = Vec2::Zero();
  int end_chart = 0;
};

/// Which relocation paths check_relocation_path tries (choose_relocation's rounds, in order).
enum class PathRound {
  charts,  ///< L-shaped paths in a chart holding both contacts, then the chord's staircase
  routes,  ///< only the staircase along a route over the surface (surface-spread candidates)
  space,   ///< only the move through free space between the two lifted tips (space_chart.hpp)
};

/// Surface routes from one contact (grasp_selection.cpp), shared by the path checks of one relocation choice.
struct RouteCache;

/// Checks the relocation of finger from `from` to `to` at pose (object still), starting at q_start.
/// With `others` (every finger's joints, the object still), the path also keeps clear of the
/// other fingers (PlannerContext::clears_finger).
/// The contacts' tangent balls (SurfaceSample::ball) certify the links near them on the lift
/// and the descent. `round` says which paths are tried (PathRound); PathRound::routes needs
/// `routes` (surface-spread candidates): the staircase along a route over the candidates
/// (surface_routes.hpp). choose_relocation tries a round only after no candidate's path of the
/// rounds before worked.
RelocationPath check_relocation_path(const PlannerContext& ctx, int finger, const Pose& pose, const JointVec& q_start,
                                     const SurfaceSample& from, const SurfaceSample& to,
                                     const std::vector<JointVec>* others = nullptr,
                                     PathRound round = PathRound::charts, RouteCache* routes = nullptr);

/// Step 1: initial contacts and joints. poses[0] is the initial pose, then the first motion.
/// Explicit contacts that are unusable throw strata::Error; a search that finds no grasp whose
/// one-finger-away grasps are all force closure returns found = false (with the best epsilon).
/// thorough: if the coordinate ascent on min epsilon fails, a graded search follows
/// (docs/planner.md), for objects where no single move gives any force-closure grasp.
struct GraspChoice {
  bool found = false;
  std::vector<SurfaceSample> contacts;
  std::vector<JointVec> q;
  double hold_epsilon = 0;  ///< min over one-finger-away grasps (4-edge cone, conservative)
};
GraspChoice initial_grasp(const PlannerContext& ctx, const std::vector<Pose>& poses, bool thorough);

/// Step 6 choice for finger i: a candidate with more room than its current contact (at least
/// 3/4 of the best room if possible), closest to the finger's home fingertip (ties: lower candidate
/// index), whose relocation path is feasible; nullopt if none. (The hold grasp is checked by the
/// caller.) With ctx.keep_relocatable, candidates after which every grasp with one finger away
/// stays force closure come first, and the search is exhaustive (docs/planner.md).
struct RelocationChoice {
  SurfaceSample target;
  RelocationPath path;
  int room = 0;
  int candidate = -1;  ///< index into ctx.candidates
};
std::optional<RelocationChoice> choose_relocation(const PlannerContext& ctx, int finger, const Pose& pose,
                                                  const std::vector<SurfaceSample>& contacts,
                                                  const std::vector<JointVec>& q, const std::vector<Pose>& poses,
                                                  int help = -1, const std::vector<int>* banned = nullptr);
/// With help >= 0 the candidate must also make the grasp without finger `help` force closure
/// (4-edge screen; the request's cone under keep_relocatable), so that finger `help` can be relocated next; the room
/// condition is then relaxed to "can follow at least the next pose". Candidates listed in
/// `banned` are never chosen (the gait search's backtracking, planner.cpp).

}  // namespace strata::detail
