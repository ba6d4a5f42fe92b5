#pragma once
// Internal to the planner: IK tracking of every finger along one local step (Algorithm 1 step 6's
// trigger): joint limits with margin, liftability, links clear of the object and of each other.
#include <string>
#include <utility>
#include <vector>

#include "planner_context.hpp"

namespace strata::detail {

/// Result of checking one local step with the current contacts.
struct StepCheck {
  bool ok = true;
  std::vector<std::pair<int, int>> failing;     ///< (first failing sample, finger), earliest first, each finger once
  std::vector<std::vector<JointVec>> q_after;   ///< per flow, joints of every finger at its end
  double min_margin = std::numeric_limits<double>::infinity();
  /// Why the earliest failure failed, in the user's terms ("" when ok).
  std::string reason;
};

/// Follows every finger through the flows' sampled poses from start (joints q).
StepCheck check_step(const PlannerContext& ctx, const Pose& start, const std::vector<ObjectFlow>& flows,
                     const std::vector<SurfaceSample>& contacts, const std::vector<JointVec>& q);

}  // namespace strata::detail
