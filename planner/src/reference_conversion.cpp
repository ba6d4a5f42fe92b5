#include "reference_conversion.hpp"

#include <algorithm>
#include <cmath>

#include "strata/planner/palm_flows.hpp"

namespace strata::detail {

double step_fraction(const PlanRequest& r) {
  double f = 1;
  if (r.angle != 0) f = std::min(f, r.max_step_angle / std::abs(r.angle));
  const double len = r.translation.norm();
  if (len > 0) f = std::min(f, r.max_step_length / len);
  return f;
}

std::vector<Pose> lookahead(const PlanRequest& r, const Pose& start, double f, double remaining, int steps) {
  std::vector<Pose> poses{start};
  Pose pose = start;
  for (int k = 0; k < steps && remaining > 0; ++k) {
    const double fk = std::min(f, remaining);
    remaining -= fk;
    pose = append_flow_poses(pose, step_flows(make_local_step(r.axis, r.angle, r.translation, fk)),
                                     poses);
  }
  return poses;
}

}  // namespace strata::detail
