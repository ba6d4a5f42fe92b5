#pragma once
// Internal to the planner: Algorithm 1 step 4, the goal converted into local steps of palm-axis
// flows (palm_flows.hpp decomposes each step exactly), and the poses the planner looks ahead.
#include <vector>

#include "planner_context.hpp"
#include "strata/planner/plan_request.hpp"

namespace strata::detail {

/// Local steps the planner looks ahead when it scores contacts (room).
inline constexpr int kLookahead = 4;

/// Fraction of the whole motion in one local step: at most max_step_angle of rotation and
/// max_step_length of translation.
double step_fraction(const PlanRequest& r);

/// Poses of `steps` local steps of fraction f from start, capped at the remaining fraction.
std::vector<Pose> lookahead(const PlanRequest& r, const Pose& start, double f, double remaining, int steps);

}  // namespace strata::detail
