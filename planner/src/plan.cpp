#include "strata/planner/plan.hpp"

#include <algorithm>

#include "strata/geometry/error.hpp"
#include "strata/planner/palm_flows.hpp"

namespace strata {
namespace {

const char* const object_names[6] = {"p_x", "p_y", "p_z", "phi_x", "phi_y", "phi_z"};
const char* const finger_names[3] = {"u_", "v_", "z_"};

}  // namespace

std::string coordinate_name(int index, int fingers) {
  require(index >= 0 && index < 6 + 3 * fingers,
          "state coordinate " + std::to_string(index) + " is out of range for " + std::to_string(fingers) +
              " fingers");
  if (index < 6) return object_names[index];
  return finger_names[(index - 6) % 3] + std::to_string((index - 6) / 3 + 1);
}

int coordinate_index(const std::string& name, int fingers) {
  for (int k = 0; k < 6; ++k)
    if (name == object_names[k]) return k;
  for (int w = 0; w < 3; ++w) {
    const std::string prefix = finger_names[w];
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size()) {
      const std::string digits = name.substr(prefix.size());
      if (std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
          digits.size() < 6) {
        const int i = std::stoi(digits);
        if (i >= 1 && i <= fingers) return finger_coordinate(i - 1, w);
      }
    }
  }
  throw Error("state coordinate '" + name + "' is not one of p_x, p_y, p_z, phi_x, phi_y, phi_z, u_i, v_i, z_i (i = 1.." +
              std::to_string(fingers) + ")");
}

PlanState evaluate_segment(const Plan& plan, int k, double t) {
  const Segment& s = plan.segments.at(static_cast<std::size_t>(k));
  const double T = s.t1 - s.t0;
  const ScalingValue sv = time_scaling(plan.request.time_scaling, T > 0 ? (t - s.t0) / T : 1.0);
  PlanState out;
  out.segment = k;
  out.x = s.x0;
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
