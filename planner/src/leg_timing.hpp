#pragma once
// Internal to the planner: how long the chart legs of a relocation last (Algorithm 1, step 5).
// A leg moves one chart coordinate of the free finger at height h. On a chart that squeezes the
// surface (disk parameterisations of closed meshes) the fingertip moves much further in space
// than in (u, v) near a few points of the leg; one rest-to-rest flow over the whole leg would
// have to crawl everywhere for the sake of those points (cow.off: legs of 1800-2400 s). So a leg
// is cut into consecutive flows of the same coordinate, each timed by its own stretch.
#include <vector>

#include "strata/planner/time_scaling.hpp"

namespace strata::detail {

/// Stretch of one stretch of a leg: the largest |d fingertip| / |d(u, v)| sampled over the
/// leg's parameter interval (previous t, t], t in (0, 1] along the leg.
struct StretchSample {
  double t = 0;
  double stretch = 0;
};

/// What a flow's duration depends on: duration = max(min_duration, peak * |delta| / chart_speed,
/// peak * |delta| * stretch / tip_speed).
struct LegTiming {
  TimeScaling law = TimeScaling::quintic;
  double chart_speed = 1;    ///< chart units per second
  double tip_speed = 1;      ///< largest fingertip speed allowed (already with its margin)
  double min_duration = 0;   ///< shortest flow (s)
};

/// Duration of one flow moving a chart coordinate by delta over a stretch of at most `stretch`.
double leg_flow_duration(const LegTiming& timing, double delta, double stretch);

/// One flow of a cut leg: it ends at parameter t (the last one at 1) and lasts `duration`.
struct LegPiece {
  double t = 1;
  double duration = 0;
};

/// Cuts a leg moving its coordinate by delta, whose stretch profile is `profile` (t increasing,
/// the last at 1), into flows that end at profile points and minimise the total duration plus
/// one min_duration per extra flow (dynamic programming over the cut points). The leg stays one flow unless cutting saves at
/// least a quarter of its time: on charts of low distortion (the analytic surfaces, the paper's
/// egg) legs are one flow, as before. An empty profile gives one flow of stretch 0.
std::vector<LegPiece> cut_leg(const LegTiming& timing, double delta, const std::vector<StretchSample>& profile);

}  // namespace strata::detail
