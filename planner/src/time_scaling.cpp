#include "strata/planner/time_scaling.hpp"

#include <algorithm>

#include "strata/geometry/error.hpp"

namespace strata {

ScalingValue time_scaling(TimeScaling law, double tau) {
  if (!(tau > 0)) return {0, 0, 0};  // also catches NaN: stays at rest
  if (tau >= 1) return {1, 0, 0};
  const double t = tau, t2 = t * t, t3 = t2 * t;
  if (law == TimeScaling::cubic) return {3 * t2 - 2 * t3, 6 * t - 6 * t2, 6 - 12 * t};
  // Quintic: zero velocity and zero acceleration at both ends.
  return {t3 * (10 - 15 * t + 6 * t2), 30 * t2 * (1 - 2 * t + t2), 60 * t * (1 - 3 * t + 2 * t2)};
}

double peak_rate(TimeScaling law) { return law == TimeScaling::cubic ? 1.5 : 15.0 / 8.0; }

std::string to_string(TimeScaling law) { return law == TimeScaling::cubic ? "cubic" : "quintic"; }

TimeScaling parse_time_scaling(const std::string& name) {
  if (name == "quintic") return TimeScaling::quintic;
  if (name == "cubic") return TimeScaling::cubic;
  throw Error("time scaling '" + name + "' is not known; expected 'quintic' or 'cubic'");
}

}  // namespace strata
