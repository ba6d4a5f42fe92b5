#pragma once
// What the planner is asked to do (Algorithm 1 inputs): the goal motion of the object,
// the relocation parameters and the timing. Defaults reproduce the paper's section 5.
#include <numbers>
#include <vector>

#include "strata/geometry/types.hpp"
#include "strata/planner/time_scaling.hpp"

namespace strata {

struct PlanRequest {
  // Goal: R_goal = Rot(axis, angle) R_0, p_goal = p_0 + translation (palm frame).
  Vec3 axis = Vec3(1, 1, 1);          ///< rotation axis (palm frame), any non-zero length
  double angle = 2 * std::numbers::pi;///< rotation angle (radians), any sign
  Vec3 translation = Vec3::Zero();    ///< object translation (length units)

  // Finger relocation (step 6).
  double lift_height = 0.2;           ///< h: fingertips lift to z = h while relocating (length units)
  double friction = 0.5;              ///< Coulomb coefficient mu (> 0) of the force-closure test
  int cone_edges = 8;                 ///< edges of the linearised friction cone
  double joint_margin = 0.05;         ///< every joint stays this far (rad) inside its limits
  double min_epsilon = 1e-3;          ///< grasps held while a finger is away need epsilon >= this
  /// Explicit initial contacts (u, v), one per finger; empty: chosen from the geometry (step 1).
  std::vector<Vec2> initial_contacts;

  // Local manipulation steps (step 4).
  double max_step_angle = std::numbers::pi / 6;  ///< largest rotation of one local step (radians)
  double max_step_length = 0.25;                 ///< largest translation of one local step

  // Timing (step 5): each flow's duration = max(min_segment_duration, peak_rate * |delta| / speed).
  TimeScaling time_scaling = TimeScaling::quintic;  ///< rest-to-rest law of every flow
  double angular_speed = 2.0;         ///< peak speed of phi flows (rad/s)
  double linear_speed = 1.0;          ///< peak speed of p and z flows, and of every flow in the space chart (length units/s)
  double chart_speed = 2.0;           ///< peak speed of u and v flows (chart units/s)
  double min_segment_duration = 0.05; ///< shortest flow (s)
  double dt = 1e-3;                   ///< sampling period of the realised trajectory (s)

  // Search budget: the planner gives up (strata::Error, "search budget") once its collision checks
  // have used this many object distance queries, over all its attempts. Deterministic, unlike a
  // time limit; the default task uses ~2.2 M, a stuck mesh plan would otherwise search for minutes.
  double max_distance_queries = 2e7;
  /// A safety net in wall-clock seconds: distance queries cost ~1 us on a clean mesh but far more
  /// where the sign needs winding numbers, so the budget above does not bound the time alone.
  double time_limit = 120;
};

/// Checks the parts of a request that do not depend on the object or the hand (finite
/// numbers, non-zero axis, mu > 0, h > 0, dt > 0, ...); throws strata::Error naming the field.
void validate_request(const PlanRequest& request);

}  // namespace strata
