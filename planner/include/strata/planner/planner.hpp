#pragma once
// The finger-relocation planner: Algorithm 1 of the paper, steps 1-6 (step 7, the
// realisation, is in trajectory.hpp). Algorithm, choices and tolerances: docs/planner.md.
#include <vector>

#include "strata/geometry/error.hpp"
#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/plan_request.hpp"

namespace strata {

/// The strata::Error plan_manipulation (and choose_initial_grasp) throws when its search ends
/// without a plan: no initial grasp, a finger that touches none of the candidate contacts, or
/// the motion stuck (the message says where, which finger and which rule). Not for bad input,
/// the time limit or the search budget (plain strata::Error). Catch it to try the task again on
/// another chart of the object (run_plan does, on meshes: docs/planner.md, "Atlases").
class PlanNotFound : public Error {
 public:
  using Error::Error;
};

/// Plans the reorientation (and translation) of `object` held by `hand`. Throws strata::Error
/// for a bad request, an object without a chart, the time limit or the search budget, and
/// PlanNotFound for a goal the hand cannot reach (no grasp, a finger that touches no candidate,
/// the motion stuck).
Plan plan_manipulation(const Object& object, const Hand& hand, const PlanRequest& request);

/// Step 1 on its own: the initial contacts (u, v) per finger chosen from the geometry (or the
/// request's explicit ones, checked): reachable with the joint margin, every grasp without one
/// finger force-closure. Throws PlanNotFound if no such grasp is found.
/// On an atlas, (u, v) of each contact's own chart: choose_initial_grasp_coords says which.
std::vector<Vec2> choose_initial_grasp(const Object& object, const Hand& hand, const PlanRequest& request);
/// The same contacts with their charts (z = 0).
std::vector<SurfaceCoords> choose_initial_grasp_coords(const Object& object, const Hand& hand,
                                                       const PlanRequest& request);

/// The default lift height h of relocating fingertips on `object`: the paper's 0.2, or 2 % of
/// the object's bounding-box diagonal when that is more (so a fingertip always visibly leaves
/// the surface; fitted meshes have the egg's diagonal, where 0.2 is 4.7 % of it).
double default_lift_height(const Object& object);

/// Ferrari-Canny epsilon of contacts (u, v) on the object (object frame; pose-independent),
/// with the request's friction and cone; torques scaled by the object's bounding radius.
double grasp_epsilon(const Object& object, const std::vector<Vec2>& contacts, const PlanRequest& request);
/// The same for contacts with charts (SurfaceCoords::chart; z ignored), as on an atlas.
double grasp_epsilon(const Object& object, const std::vector<SurfaceCoords>& contacts, const PlanRequest& request);

}  // namespace strata
