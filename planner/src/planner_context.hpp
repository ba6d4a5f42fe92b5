#pragma once
// Internal to the planner: the object/hand/request bundle every planning stage uses,
// poses along flows, and IK tracking along a sequence of fingertip targets.
#include <atomic>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "strata/geometry/error.hpp"
#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/kinematics/ik.hpp"
#include "strata/planner/collision.hpp"
#include "strata/planner/grasp_quality.hpp"
#include "strata/planner/palm_flows.hpp"
#include "strata/planner/plan_request.hpp"

namespace strata::detail {

/// Object pose: a point x of the object frame is at p + R x in the palm frame.
struct Pose {
  Vec3 p = Vec3::Zero();
  Mat3 R = Mat3::Identity();
  Vec3 apply(const Vec3& x) const { return p + R * x; }
};

/// A contact candidate: chart coordinates, surface point and outward normal (object frame).
struct SurfaceSample {
  Vec2 uv = Vec2::Zero();
  int chart = 0;  ///< the chart uv refers to (SurfaceCoords::chart; 0 on a one-chart object)
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  FreeBall ball;  ///< a free ball tangent at the point (contact_ball): certifies the links near a fingertip there

  SurfaceCoords coords() const { return {uv.x(), uv.y(), 0, chart}; }  ///< (u, v, 0) of chart `chart`
};

/// The contacts without finger i's: the grasp that holds the object while finger i is away.
inline std::vector<SurfaceSample> contacts_without(const std::vector<SurfaceSample>& contacts, int i) {
  std::vector<SurfaceSample> rest;
  for (std::size_t k = 0; k < contacts.size(); ++k)
    if (static_cast<int>(k) != i) rest.push_back(contacts[k]);
  return rest;
}

/// The free ball tangent at a contact point (tangent_ball with a0 = half the object's diagonal).
FreeBall contact_ball(const Object& object, const Vec3& point);

/// Planning resolution: the planner checks IK every this many radians / length units.
inline constexpr double kAngleResolution = 0.05;
inline constexpr double kLengthResolution = 0.05;
/// Flows smaller than this are rounding noise of the decomposition (e.g. phi_x of a rotation
/// about z): dropped, which changes the final pose by less than 1e-13.
inline constexpr double kNegligibleFlow = 1e-13;
/// Peak speed (length units per second) of a free fingertip moving over the chart: a chart
/// flow lasts at least as long as this needs at the leg's sampled stretch |d tip| / |d(u, v)|.
/// Above every free fingertip speed of the paper's egg (peak 3.33 at the default chart speed),
/// so it only slows chart flows where a chart squeezes much surface into little (u, v).
inline constexpr double kMaxFreeTipSpeed = 4.0;
/// Largest joint change (rad) between two planning samples: more means the IK switched branch.
inline constexpr double kMaxJointJump = 0.5;
/// Collision model, as fractions of the object's bounding-box diagonal (docs/planner.md):
/// tolerance of the certified link clearance, smallest contact move of a relocation, and the
/// gap kept between two fingers at planning samples.
inline constexpr double kClearanceTolerance = 1e-4;
inline constexpr double kMinRelocation = 0.01;
inline constexpr double kFingerGap = 0.01;

/// Motion bound between two planning samples of a finger whose tip is fixed on the object:
/// the angle the object turned plus |dq|_1; a link point at chain distance s from the tip moves
/// by at most that times s relative to the object.
double sample_spread(const Pose& a, const Pose& b, const JointVec& qa, const JointVec& qb);

/// Thrown when the candidates of one CandidateSource cannot start or finish the plan (no
/// initial grasp, a finger that touches none of them, the motion stuck): another source may.
struct CandidateFailure : Error {
  using Error::Error;
};

/// Thrown by PlannerContext::lift for (u, v) outside the part of a mesh chart's domain that the
/// chart covers: a relocation path through such (u, v) is infeasible (and nothing else is).
struct OutsideChartImage : Error {
  using Error::Error;
};

/// Thrown when PlanRequest::time_limit runs out (plan_manipulation adds how far the search got).
struct TimeLimitReached : Error {
  using Error::Error;
};

/// Where the candidate contacts of steps 1 and 6 come from (docs/planner.md, "Candidates").
enum class CandidateSource {
  chart_grid,      ///< a cell-centred grid over the (u, v) domain
  surface_spread,  ///< points spread evenly over the surface itself, turned into (u, v) by projection
};

/// The source tried first: the chart grid on latitude/longitude charts (analytic surfaces,
/// radial mesh charts: their cells have comparable surface areas), surface spread on every
/// other chart (disk parameterisations squeeze most of a closed mesh into a small part of [0, 1]^2).
CandidateSource preferred_candidates(const ChartDomain& domain);

/// The other source (the planner's fallback when the first one cannot plan the task).
CandidateSource other_candidates(CandidateSource source);

/// Candidate contacts spread evenly over the surface of `object`: closest-mode projections of
/// points on concentric Fibonacci spheres about the bounds' centre, thinned by farthest-point
/// sampling (in space) to at most `count`, each lifted back from its (u, v) (smooth mode).
/// Deterministic. Requires a chart.
std::vector<SurfaceSample> surface_spread_samples(const Object& object, int count);

struct CandidateGraph;  // surface_routes.hpp

class PlannerContext {
 public:
  PlannerContext(const Object& object, const Hand& hand, const PlanRequest& request, CandidateSource source);
  ~PlannerContext();

  const Object& object;
  const Hand& hand;
  const PlanRequest& request;
  int fingers = 0;
  ChartDomain domain;       ///< chart 0's
  double torque_scale = 1;  ///< half the largest bounding-box edge
  double chart_span = 1;    ///< max(u span, v span): the chart's unit for sampling
  CandidateSource candidate_source = CandidateSource::chart_grid;
  std::vector<SurfaceSample> candidates;  ///< candidate contacts (steps 1 and 6), see CandidateSource
  /// Relocation policy: prefer new contacts after which every grasp with one finger away is
  /// still force closure (4-edge screen), so that every finger stays relocatable.
  bool keep_relocatable = false;

  /// Domain of chart `chart` of the object (kept: the planner asks for it at every lift).
  const ChartDomain& chart_domain(int chart) const;
  /// Smooth-mode lift of (u, v, z) of chart `chart` (v wrapped into the domain). Throws
  /// OutsideChartImage where a mesh chart would clamp (u, v) (outside its image, Lifted::uv_distance).
  Lifted lift(const Vec2& uv, double z, int chart) const;
  /// Surface point and normal at (u, v) of chart `chart` (lift at z = 0).
  SurfaceSample surface(const Vec2& uv, int chart) const;
  /// Fingertip centre of `finger` at (u, v, z) of chart `chart` in the object frame: lift(u, v, z + tip radius).
  Vec3 tip(int finger, const Vec2& uv, double z, int chart) const;
  /// Ferrari-Canny epsilon of these contacts (object frame) with `edges` cone edges. Memoised
  /// by (edges, contact (u, v)s): the same hold grasps recur across relocation attempts.
  double epsilon(const std::vector<SurfaceSample>& contacts, int edges) const;
  /// min over fingers j != keep of epsilon(contacts without j): the grasps that hold the
  /// object while j is away (keep < 0: over all j). Conservative 4-edge cone when edges = 4.
  double min_hold_epsilon(const std::vector<SurfaceSample>& contacts, int keep, int edges) const;
  /// True if epsilon(contacts, edges) is 0 by the cache or by ferrari_canny_epsilon's cheap
  /// tests (epsilon_is_zero_without_hull; cached as 0 then); false says nothing.
  bool epsilon_zero_without_hull(const std::vector<SurfaceSample>& contacts, int edges) const;
  /// The grasp-quality options of epsilon() with `edges` cone edges.
  GraspQualityOptions epsilon_options(int edges) const;
  /// Number of IK samples for a chart move of |delta|.
  int chart_samples(double delta) const;
  /// The candidates' neighbour graph (surface_routes.hpp), built on first use (thread-safe).
  const CandidateGraph& candidate_graph() const;

  // Collision model (docs/planner.md, "Collision checks").
  double diagonal = 1;             ///< the object's bounding-box diagonal
  double clearance_tolerance = 0;  ///< segment_clearance tolerance: kClearanceTolerance * diagonal
  double min_relocation = 0;       ///< a relocation moves its contact at least this far: kMinRelocation * diagonal
  double finger_gap = 0;           ///< fingers stay this far apart at planning samples: kFingerGap * diagonal
  /// True if finger i at joints q (object at pose) clears the object by `rule` (finger_clearance).
  /// `ball`: a free ball (object frame) that certifies links near the fingertip cheaply.
  /// `planes`: on a convex object, the supporting planes of this finger's previous check in the
  /// same sequence (renewed here; FingerPlanes); without, the check starts from none. Either
  /// way the verdict is the exact check's, and the work is deterministic.
  bool clears_object(int finger, const Pose& pose, const JointVec& q, const ClearanceRule& rule,
                     const FreeBall& ball = {}, FingerPlanes* planes = nullptr) const;
  /// The same for a contact finger carried by the object from (before, q_before) to (pose, q), with
  /// an extra widening of budget * (chain distance from the fingertip) (ClearanceTracker).
  bool holds_clear(int finger, const Pose& before, const JointVec& q_before, const Pose& pose, const JointVec& q,
                   double budget, const FreeBall& ball = {}, FingerPlanes* planes = nullptr) const;
  /// Work of the collision checks so far (PlanSummary::collision_checks, distance_queries).
  mutable std::atomic<long> collision_checks{0}, distance_queries{0};
  /// When the planner gives up (PlanRequest::time_limit from the start of plan_manipulation);
  /// checked with every collision check.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// True if finger i at q_i and finger j at q_j keep finger_gap + motion apart (palm frame).
  bool clears_finger(int i, const JointVec& q_i, int j, const JointVec& q_j, double motion) const;

 private:
  /// Set if object.convex(): the checks certify with supporting planes (FingerPlanes).
  bool convex_ = false;
  std::vector<ChartDomain> domains_;  ///< of every chart
  mutable std::mutex epsilon_mutex_;
  mutable std::map<std::vector<double>, double> epsilon_cache_;
  mutable std::once_flag graph_once_;
  mutable std::unique_ptr<CandidateGraph> graph_;
};

/// Motion budget (rad-equivalent spread, see sample_spread) a clearance check certifies ahead.
inline constexpr double kClearanceBudget = 0.15;
/// Poses checked without the budget after a wider check failed.
inline constexpr int kBudgetRest = 4;

/// The collision checks of one contact finger along a tracked sequence of poses, with the same
/// verdicts as a check at every pose (PlannerContext::holds_clear with that pose's spread) but
/// fewer checks: a pose is first checked with a wider clearance, kClearanceBudget * (chain
/// distance) more, which then also certifies the next poses until their accumulated spread uses
/// the budget up; only if that wider check fails is the pose checked as it is.
class ClearanceTracker {
 public:
  ClearanceTracker(const PlannerContext& ctx, int finger, const FreeBall& ball) : ctx_(ctx), finger_(finger), ball_(ball) {}
  /// True if the finger clears the object at pose with joints q, coming from (before, q_before).
  bool step(const Pose& before, const JointVec& q_before, const Pose& pose, const JointVec& q) {
    // How far the links can have turned about the fingertip: bounds the motion per unit of chain distance.
    const double spread = sample_spread(before, pose, q_before, q);
    if (spread <= budget_) {
      budget_ -= spread;
      return true;
    }
    // The wider check is worth trying only while it tends to pass: after a failure the next
    // kBudgetRest poses are checked as they are.
    if (rest_ == 0) {
      if (ctx_.holds_clear(finger_, before, q_before, pose, q, kClearanceBudget, ball_, &planes_)) {
        budget_ = kClearanceBudget;
        return true;
      }
      rest_ = kBudgetRest;
    } else {
      --rest_;
    }
    budget_ = 0;
    return ctx_.holds_clear(finger_, before, q_before, pose, q, 0.0, ball_, &planes_);
  }

 private:
  const PlannerContext& ctx_;
  int finger_;
  FreeBall ball_;
  double budget_ = 0;
  int rest_ = 0;
  FingerPlanes planes_;  ///< carried from one check of this sequence to the next (convex objects)
};

/// Result of following one finger along a sequence of targets.
struct Track {
  int reached = 0;          ///< targets passed (consecutive, from the first)
  bool ok = true;           ///< all targets passed
  double min_margin = std::numeric_limits<double>::infinity();
  JointVec q = JointVec::Zero();  ///< joints at the last passed target
};

/// One IK step with branch continuity: the within-limits branch closest to q_prev, accepted
/// if its margin is >= margin and it moved by <= kMaxJointJump. Returns false otherwise.
bool ik_step(const Finger& finger, const Vec3& target, const JointVec& q_prev, double margin, JointVec& q_out,
             double& margin_out, double max_jump = kMaxJointJump);

/// True if the fingertip can be lifted there: target reachable with half the margin (branch
/// closest to q, no jump limit). A finger that could not lift could never be relocated.
bool liftable(const Finger& finger, const Vec3& lifted_target, const JointVec& q, double margin);

/// Follows finger from q_start through targets(k), k = 0..count-1 (palm frame); accept(k, q_prev,
/// q) may reject a step that the IK accepted (the collision checks).
template <class Targets, class Accept>
Track follow(const Finger& finger, const JointVec& q_start, int count, Targets&& targets, double margin,
             Accept&& accept, double max_jump = kMaxJointJump) {
  Track t;
  t.q = q_start;
  for (int k = 0; k < count; ++k) {
    JointVec q;
    double m = 0;
    if (!ik_step(finger, targets(k), t.q, margin, q, m, max_jump) || !accept(k, t.q, q)) {
      t.ok = false;
      return t;
    }
    t.q = q;
    t.min_margin = std::min(t.min_margin, m);
    ++t.reached;
  }
  return t;
}

/// One flow of a local step: coordinate (0..5 = p_x..phi_z) and its delta.
struct ObjectFlow {
  int coordinate = 0;
  double delta = 0;
};

/// The non-zero flows of a local step in execution order: phi_x, phi_y, phi_z, p_x, p_y, p_z.
std::vector<ObjectFlow> step_flows(const LocalStep& step);

/// Pose after moving coordinate by amount from pose (rotation: left multiplication).
Pose apply_flow(const Pose& pose, int coordinate, double amount);

/// Appends poses sampled along the flows (every resolution, each flow's end exactly), not the start.
/// flow_end[k] receives the index in out of flow k's last pose (if non-null).
Pose append_flow_poses(const Pose& start, const std::vector<ObjectFlow>& flows, std::vector<Pose>& out,
                       std::vector<int>* flow_end = nullptr);

}  // namespace strata::detail
