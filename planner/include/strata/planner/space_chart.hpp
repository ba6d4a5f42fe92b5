#pragma once
// The space chart: coordinates of a lifted fingertip in free space, for relocations whose move
// cannot follow the surface (docs/fictitious.md, "The space chart").
//
// A free finger's (u_i, v_i, z_i) normally live in a chart of the object's surface: (u, v) of its
// foot and z its height along the lift. High above a mesh that lift is no longer invertible (its
// fibres cross), so a move between two lifted fingertips through free space has no (u, v, z) in
// any surface chart. In the space chart the same three coordinates are the fingertip centre's
// object-frame position, offset so that all three stay positive: u, v, z = x - o with
// o = bounds.lo - diagonal * (1, 1, 1). z_i > 0 then still means "not in contact", and the
// chart's vector fields are constant like every other chart's: a move in it is a sequence of
// one-coordinate flows, as the paper's relocation is. A finger enters and leaves the space chart
// only while it is lifted, by relabelling the same point, as between two charts of an atlas.
#include <algorithm>
#include <vector>

#include "strata/geometry/object.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata {

/// Chart id of the space chart in Segment::charts, FingerSample::chart and plan.json.
inline constexpr int kSpaceChart = -1;

/// The space chart of `object`: the map between a fingertip centre's object-frame position and
/// its (u, v, z) there. The origin o is the object's bounds' low corner minus its diagonal on each axis.
class SpaceChart {
 public:
  explicit SpaceChart(const Object& object)
      : origin_(object.bounds().lo - Vec3::Constant(object.bounds().diagonal())) {}
  /// The fingertip centre (object frame) at space-chart coordinates uvz: o + uvz.
  Vec3 point(const Vec3& uvz) const { return origin_ + uvz; }
  /// The space-chart coordinates of fingertip centre p (object frame): p - o.
  Vec3 coords(const Vec3& p) const { return p - origin_; }

 private:
  Vec3 origin_;
};

/// True if some segment of the plan has a finger in the space chart.
inline bool uses_space_chart(const Plan& plan) {
  return std::any_of(plan.segments.begin(), plan.segments.end(), [](const Segment& s) {
    return std::find(s.charts.begin(), s.charts.end(), kSpaceChart) != s.charts.end();
  });
}

/// True if some sample of the trajectory has a finger in the space chart.
inline bool uses_space_chart(const Trajectory& trajectory) {
  return std::any_of(trajectory.finger_samples.begin(), trajectory.finger_samples.end(),
                     [](const FingerSample& f) { return f.chart == kSpaceChart; });
}

}  // namespace strata
