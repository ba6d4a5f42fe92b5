#pragma once
// Rest-to-rest time scaling of one flow (Algorithm 1, step 5): a segment moves one
// coordinate by delta as x(t) = x0 + delta * s((t - t0) / (t1 - t0)), with s(0) = 0,
// s(1) = 1 and s'(0) = s'(1) = 0, so the velocity is zero, hence continuous, at every switch.
#include <string>

namespace strata {

/// Which rest-to-rest polynomial: quintic 10t^3-15t^4+6t^5 (also zero acceleration at the
/// ends, the default) or cubic 3t^2-2t^3.
enum class TimeScaling { quintic, cubic };

/// s, ds/dtau and d2s/dtau2 at one normalised time.
struct ScalingValue {
  double s = 0, ds = 0, dds = 0;
};

/// Value of the law at tau, clamped to [0, 1] (s = 0 before, 1 after).
ScalingValue time_scaling(TimeScaling law, double tau);

/// Largest ds/dtau over [0, 1] (15/8 quintic, 3/2 cubic): peak speed = peak_rate * |delta| / T.
double peak_rate(TimeScaling law);

/// "quintic" or "cubic".
std::string to_string(TimeScaling law);

/// Parses "quintic" or "cubic"; throws strata::Error otherwise.
TimeScaling parse_time_scaling(const std::string& name);

}  // namespace strata
