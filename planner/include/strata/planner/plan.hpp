#pragma once
// A plan (Algorithm 1, steps 5-6): a sequence of flows along ONE coordinate of the
// fictitious state x = (p_x, p_y, p_z, phi_x, phi_y, phi_z, u_1, v_1, z_1, ..., u_N, v_N, z_N)
// each (docs/conventions.md), rest-to-rest time-scaled, back to back in time.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "strata/fictitious/state_layout.hpp"
#include "strata/geometry/types.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/planner/plan_request.hpp"

namespace strata {

/// Name of state coordinate `index` for a hand of `fingers` fingers: "p_x" .. "phi_z",
/// "u_<i>", "v_<i>", "z_<i>" with 1-based i. Throws strata::Error if out of range.
std::string coordinate_name(int index, int fingers);

/// Inverse of coordinate_name; throws strata::Error for an unknown name.
int coordinate_index(const std::string& name, int fingers);

/// Index of u_i, v_i or z_i (which = 0, 1, 2) of 0-based finger i in the state.
constexpr int finger_coordinate(int finger, int which) { return StateLayout::finger_index(finger, which); }

/// One flow: coordinate `coordinate` goes from start to start + delta over [t0, t1]
/// as start + delta * s((t - t0) / (t1 - t0)); every other coordinate is constant.
struct Segment {
  double t0 = 0, t1 = 0;
  int coordinate = 0;         ///< index into the fictitious state
  double start = 0;           ///< coordinate value at t0
  double delta = 0;           ///< change over the segment (non-zero)
  std::vector<int> contacts;  ///< 0-based fingers in contact (z = 0) throughout (t0, t1)
  int step = -1;              ///< local manipulation step it belongs to, -1 for relocation flows
  int relocation = -1;        ///< relocation it belongs to, -1 for object flows
  // State at t0, so that any segment can be evaluated (and realised) on its own.
  Eigen::VectorXd x0;             ///< fictitious state at t0 (6 + 3N)
  /// The chart of every finger's (u, v) throughout the segment (SurfaceCoords::chart; all 0 on
  /// a one-chart object). Between two segments a finger's label changes only while it is lifted
  /// (after its lift, between the legs of its relocation), where its (u, v) are relabelled into
  /// another chart of the atlas: the same point (docs/fictitious.md, "Charts in the state").
  std::vector<int> charts;
  Mat3 R0 = Mat3::Identity();     ///< object orientation at t0
  std::vector<JointVec> q0;       ///< joint angles of every finger at t0 (IK branch in use)
};

/// One relocation of one finger (step 6): lift, move in u then v at height h, put down.
struct Relocation {
  int finger = 0;             ///< 0-based
  int before_step = 0;        ///< the local step it prepares
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();  ///< contact (u, v) before and after
  int from_chart = 0, to_chart = 0;             ///< the charts `from` and `to` refer to
  double epsilon = 0;         ///< Ferrari-Canny epsilon of the grasp holding while the finger is away
};

struct PlanSummary {
  int relocations = 0;
  int local_steps = 0;
  double duration = 0;                 ///< s
  double final_position_error = 0;     ///< |p_final - p_goal| (length units)
  double final_orientation_error = 0;  ///< geodesic angle between R_final and R_goal (rad)
  double min_epsilon = std::numeric_limits<double>::infinity();  ///< over grasps held while a finger is away
  double min_joint_margin = std::numeric_limits<double>::infinity();  ///< over the planner's samples (rad)
  double planning_time = 0;            ///< s, wall clock of plan_manipulation
  long collision_checks = 0;           ///< finger-object clearance checks made while planning (all attempts)
  long distance_queries = 0;           ///< object distance queries those checks used
};

struct Plan {
  PlanRequest request;
  std::string object_name, hand_name;
  /// How the object was made, for tools that rebuild it from plan.json (the viewer): the
  /// object SPEC (`make_object`; a mesh file as an absolute path), "" when the caller did not say.
  std::string object_spec;
  /// How a mesh was fitted to the hand: a vertex v sits at fit_scale * (v - fit_center) in the
  /// object frame (scale 1, centre 0 for an object that was not fitted).
  double fit_scale = 1;
  Vec3 fit_center = Vec3::Zero();
  int fingers = 0;
  /// Charts of the object (Object::chart_count): more than 1 for an atlas, whose plans label
  /// every finger's (u, v) with its chart (Segment::charts).
  int chart_count = 1;
  Eigen::VectorXd initial_state;            ///< x at t = 0 (6 + 3N)
  std::vector<int> initial_charts;          ///< chart of each finger's initial (u, v)
  Mat3 initial_rotation = Mat3::Identity(); ///< R_o at t = 0
  std::vector<JointVec> initial_joints;     ///< joint angles at t = 0
  Vec3 goal_position = Vec3::Zero();
  Mat3 goal_rotation = Mat3::Identity();
  std::vector<Segment> segments;            ///< back to back: segments[k].t1 == segments[k+1].t0
  std::vector<Relocation> relocations;
  Eigen::VectorXd final_state;              ///< x at the end
  Mat3 final_rotation = Mat3::Identity();   ///< R_o at the end (ordered product of the flows)
  PlanSummary summary;

  /// End time of the last segment (0 for an empty plan).
  double duration() const { return segments.empty() ? 0.0 : segments.back().t1; }
};

/// Fictitious state and orientation of the plan at time t (clamped to [0, duration]).
struct PlanState {
  Eigen::VectorXd x;          ///< 6 + 3N
  Eigen::VectorXd xdot;       ///< time derivative (one non-zero entry at most)
  Mat3 R = Mat3::Identity();  ///< object orientation
  std::vector<int> charts;    ///< chart of each finger's (u, v)
  int segment = -1;           ///< index of the segment holding t, -1 for an empty plan
};

/// Evaluates the plan at time t (binary search over segments).
PlanState evaluate(const Plan& plan, double t);

/// Evaluates segment k at time t (t clamped to [t0, t1]).
PlanState evaluate_segment(const Plan& plan, int k, double t);

}  // namespace strata
