// Algorithm 1 step 1: the initial grasp (candidate scoring in grasp_selection.cpp).
#include "initial_grasp.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "reference_conversion.hpp"

namespace strata::detail {

// Step 1. The room of a candidate contact is measured over the first kLookahead local steps;
// if no grasp among the roomy candidates is force closure with any one finger away (a long
// lookahead leaves few candidates on some objects, e.g. a slender ellipsoid turned by 360
// degrees), the room is measured over fewer steps (3, 2, 1): the grasp then needs an earlier
// relocation, which the planner makes anyway.
GraspChoice initial_grasp(const PlannerContext& ctx, double f_max) {
  const PlanRequest& r = ctx.request;
  double best = 0;
  // More steps than the whole motion has would give the same poses.
  const int most = std::clamp(static_cast<int>(std::ceil(1 / f_max)), 1, kLookahead);
  // Then, if none is found, the same with the graded search (detail::initial_grasp, thorough),
  // which is only needed on irregular objects; grasps found the first way stay as they were.
  // Surface-spread candidates (irregular objects) get the graded search at once (it starts with
  // the same ascent).
  std::vector<bool> passes{false, true};
  if (ctx.candidate_source == CandidateSource::surface_spread) passes = {true};
  for (const bool thorough : passes)
    for (int steps = most; steps >= 1; --steps) {
      const GraspChoice g = initial_grasp(ctx, lookahead(r, Pose{}, f_max, 1.0, steps), thorough);
      if (g.found) return g;
      best = std::max(best, g.hold_epsilon);
      if (!r.initial_contacts.empty()) break;  // explicit contacts do not depend on the lookahead
    }
  throw CandidateFailure("no initial grasp found on object '" + ctx.object.name() +
              "' whose grasps with one finger away are force closure (best epsilon " + std::to_string(best) +
              ", need " + std::to_string(r.min_epsilon) + " with mu = " + std::to_string(r.friction) +
              "); try a larger friction coefficient or explicit initial contacts");
}

}  // namespace strata::detail
