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

namespace strata {

/// Chart id of the space chart in Segment::charts, FingerSample::chart and plan.json.
inline constexpr int kSpaceChart = -1;

/// The space chart's origin o for `object`: its bounds' low corner minus its diagonal on each axis.
inline Vec3 space_chart_origin(const Object& object) {
  const Box3 b = object.bounds();
  return b.lo - Vec3::Constant(b.diagonal());
}

/// True if some segment of the plan has a finger in the space chart.
inline bool uses_space_chart(const Plan& plan) {
  return std::any_of(plan.segments.begin(), plan.segments.end(), [](const Segment& s) {
    return std::find(s.charts.begin(), s.charts.end(), kSpaceChart) != s.charts.end();
  });
}

}  // namespace strata
