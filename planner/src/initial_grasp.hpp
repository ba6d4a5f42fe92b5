#pragma once
// Internal to the planner: Algorithm 1 step 1, the initial grasp for a whole plan.
#include "grasp_selection.hpp"

namespace strata::detail {

/// The initial contacts and joints for a plan whose local steps are of fraction f_max: the room
/// of a candidate is measured over kLookahead local steps, then fewer (3, 2, 1) if no grasp is
/// found; throws CandidateFailure if none is.
GraspChoice initial_grasp(const PlannerContext& ctx, double f_max);

}  // namespace strata::detail
