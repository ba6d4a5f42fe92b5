#include "leg_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::detail {

double leg_flow_duration(const LegTiming& timing, double delta, double stretch) {
  const double way = peak_rate(timing.law) * std::abs(delta);
  return std::max({timing.min_duration, way / timing.chart_speed, way * stretch / timing.tip_speed});
}

std::vector<LegPiece> cut_leg(const LegTiming& timing, double delta, const std::vector<StretchSample>& profile) {
  double whole_stretch = 0;
  for (const StretchSample& s : profile) whole_stretch = std::max(whole_stretch, s.stretch);
  const double whole = leg_flow_duration(timing, delta, whole_stretch);
  const std::size_t n = profile.size();
  if (n < 2) return {{1.0, whole}};
  // best[j]: shortest total for the leg up to profile[j - 1].t (best[0] = 0 at t = 0); from[j]:
  // where its last flow starts.
  // Each flow also costs one stop of min_duration: where the stretch is even, durations are
  // linear in the way, and without it any cut would be as good as none.
  const double stop = timing.min_duration;
  std::vector<double> best(n + 1, std::numeric_limits<double>::infinity());
  std::vector<double> last(n + 1, 0);  // duration of best[j]'s last flow
  std::vector<std::size_t> from(n + 1, 0);
  best[0] = 0;
  for (std::size_t j = 1; j <= n; ++j) {
    double stretch = 0;  // the largest over profile[i .. j - 1]
    for (std::size_t i = j; i-- > 0;) {
      stretch = std::max(stretch, profile[i].stretch);
      const double t0 = i == 0 ? 0.0 : profile[i - 1].t;
      const double duration = leg_flow_duration(timing, delta * (profile[j - 1].t - t0), stretch);
      if (best[i] + duration + stop < best[j]) {
        best[j] = best[i] + duration + stop;
        last[j] = duration;
        from[j] = i;
      }
    }
  }
  if (best[n] - stop > 0.75 * whole) return {{1.0, whole}};
  std::vector<LegPiece> pieces;
  for (std::size_t j = n; j > 0; j = from[j]) pieces.push_back({profile[j - 1].t, last[j]});
  std::reverse(pieces.begin(), pieces.end());
  pieces.back().t = 1.0;
  return pieces;
}

}  // namespace strata::detail
