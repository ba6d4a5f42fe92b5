#include "strata/planner/plan.hpp"

#include <algorithm>

#include "strata/fictitious/state_layout.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/palm_flows.hpp"

namespace strata {

// Names and indices are the fictitious state layout's (docs/conventions.md); one definition.
std::string coordinate_name(int index, int fingers) { return StateLayout(fingers).name(index); }

int coordinate_index(const std::string& name, int fingers) { return StateLayout(fingers).index(name); }

PlanState evaluate_segment(const Plan& plan, int k, double t) {
  const Segment& s = plan.segments.at(static_cast<std::size_t>(k));
  const double T = s.t1 - s.t0;
  const ScalingValue sv = time_scaling(plan.request.time_scaling, T > 0 ? (t - s.t0) / T : 1.0);
  PlanState out;
  out.segment = k;
  out.x = s.x0;
  out.charts = s.charts;
  out.xdot = Eigen::VectorXd::Zero(s.x0.size());
  out.x[s.coordinate] = s.start + s.delta * sv.s;
  if (T > 0) out.xdot[s.coordinate] = s.delta * sv.ds / T;
  out.R = s.R0;
  if (s.coordinate >= 3 && s.coordinate < 6)  // palm-frame angular velocity: left multiplication
    out.R = axis_rotation(s.coordinate - 3, s.delta * sv.s) * s.R0;
  return out;
}

PlanState evaluate(const Plan& plan, double t) {
  if (plan.segments.empty()) {
    PlanState out;
    out.x = plan.initial_state;
    out.charts = plan.initial_charts;
    out.xdot = Eigen::VectorXd::Zero(plan.initial_state.size());
    out.R = plan.initial_rotation;
    return out;
  }
  // First segment whose end is >= t.
  auto it = std::lower_bound(plan.segments.begin(), plan.segments.end(), t,
                             [](const Segment& s, double value) { return s.t1 < value; });
  if (it == plan.segments.end()) --it;
  return evaluate_segment(plan, static_cast<int>(it - plan.segments.begin()), t);
}

}  // namespace strata
