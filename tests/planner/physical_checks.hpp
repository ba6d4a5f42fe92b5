#pragma once
// Shared by the planner tests: is a realised plan one a real hand could execute? Checked the
// way a roboticist would, independently of the planner's own checks (planner/src/collision.cpp):
// the links are rebuilt from the trajectory's joint angles with joint_frames (not finger_links),
// sampled densely along each link, and every sample point is tested with the object's
// closest-mode signed distance. With spacing `step`, any penetration deeper than step / 2 is
// seen (the distance is 1-Lipschitz); the verdicts use tolerance `tol`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata::test {

struct PhysicalMeasures {
  double min_link_clearance = std::numeric_limits<double>::infinity();  ///< signed distance - link radius
  std::size_t worst_sample = 0;
  int worst_finger = -1;
  double min_peak_lift = std::numeric_limits<double>::infinity();  ///< min over relocations of the highest tip clearance
  double min_leg_clearance = std::numeric_limits<double>::infinity();  ///< tip clearance at full lift (legs)
  double min_move = std::numeric_limits<double>::infinity();  ///< min over relocations of the contact's move
  double min_finger_separation = std::numeric_limits<double>::infinity();
  int relocations = 0;  ///< distinct relocation ids in the segments
};

/// Points of finger's links at q (palm frame), every `step` along each, from joint_frames.
inline std::vector<Vec3> link_points(const Finger& f, const JointVec& q, double step) {
  const FingerFrames fr = joint_frames(f, q);
  const Vec3 base = f.base_position;
  const Vec3 joints[4] = {base, fr.frames[1].translation(), fr.frames[2].translation(), fr.frames[3].translation()};
  std::vector<Vec3> out;
  for (int l = 0; l < 3; ++l) {
    const double len = (joints[l + 1] - joints[l]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int k = 0; k <= n; ++k) out.push_back(joints[l] + (joints[l + 1] - joints[l]) * (double(k) / n));
  }
  return out;
}

/// Brute-force distance between two point sets (the fingers' link samples).
inline double set_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& x : a)
    for (const Vec3& y : b) best = std::min(best, (x - y).norm());
  return best;
}

/// Measures the physical rules of issue 11 on every `stride`-th sample (and every sample of the
/// relocations' tips), and expects them with tolerance tol (fraction of the bounding-box diagonal).
inline PhysicalMeasures check_physical(const Plan& plan, const Trajectory& tr, const Object& object, const Hand& hand,
                                       std::size_t stride = 1, double tol = 1e-3) {
  PhysicalMeasures m;
  const double diag = object.bounds().diagonal();
  const double step = 2e-3 * diag, eps = tol * diag;
  const double h = plan.request.lift_height;
  std::vector<double> peak(plan.relocations.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < tr.samples.size(); ++k) {
    const TrajectorySample& s = tr.samples[k];
    const bool dense = k % stride == 0 || k + 1 == tr.samples.size();
    // The segment of this sample (for the relocation id of a free finger).
    const PlanState st = evaluate(plan, s.t);
    const Segment& seg = plan.segments[static_cast<std::size_t>(std::max(st.segment, 0))];
    std::vector<std::vector<Vec3>> pts(s.fingers.size());
    for (std::size_t i = 0; i < s.fingers.size(); ++i) {
      const Finger& f = hand.fingers[i];
      const FingerSample& fs = s.fingers[i];
      const Vec3 tip_obj = s.R.transpose() * (fingertip(f, fs.q) - s.p);
      if (!fs.contact && seg.relocation >= 0) {
        const double c = object.project(tip_obj).coords.z - f.tip_radius;
        peak[static_cast<std::size_t>(seg.relocation)] = std::max(peak[static_cast<std::size_t>(seg.relocation)], c);
        // A u or v flow, or any move in the space chart: the tip at full lift height.
        const bool leg = StateLayout::which_of_index(seg.coordinate) != 2 || seg.charts[i] == kSpaceChart;
        if (leg) m.min_leg_clearance = std::min(m.min_leg_clearance, c);
      }
      if (!dense) continue;
      pts[i] = link_points(f, fs.q, step);
      for (const Vec3& p : pts[i]) {
        const double c = object.project(s.R.transpose() * (p - s.p)).coords.z - f.link_radius;
        if (c < m.min_link_clearance) m.min_link_clearance = c, m.worst_sample = k, m.worst_finger = static_cast<int>(i);
      }
    }
    if (dense && k % (stride * 10) == 0)
      for (std::size_t i = 0; i < pts.size(); ++i)
        for (std::size_t j = i + 1; j < pts.size(); ++j)
          m.min_finger_separation =
              std::min(m.min_finger_separation, set_distance(pts[i], pts[j]) - hand.fingers[i].link_radius -
                                                    hand.fingers[j].link_radius);
  }
  for (const double p : peak) m.min_peak_lift = std::min(m.min_peak_lift, p);
  std::vector<int> ids;
  for (const Segment& sg : plan.segments)
    if (sg.relocation >= 0 && std::find(ids.begin(), ids.end(), sg.relocation) == ids.end()) ids.push_back(sg.relocation);
  m.relocations = static_cast<int>(ids.size());
  for (const Relocation& r : plan.relocations) {
    const Lifted a = object.lift({r.from.x(), r.from.y(), 0, r.from_chart}, ProjectionMode::smooth);
    const Lifted b = object.lift({r.to.x(), r.to.y(), 0, r.to_chart}, ProjectionMode::smooth);
    m.min_move = std::min(m.min_move, (a.point - b.point).norm());
  }
  EXPECT_GE(m.min_link_clearance, -eps) << "a link is inside the object at sample " << m.worst_sample << ", finger "
                                        << m.worst_finger + 1;
  EXPECT_GE(m.min_finger_separation, step) << "two fingers touch";
  EXPECT_EQ(m.relocations, plan.summary.relocations);
  EXPECT_EQ(m.relocations, static_cast<int>(plan.relocations.size()));
  if (!plan.relocations.empty()) {
    EXPECT_GE(m.min_peak_lift, h * (1 - 1e-6)) << "a relocation does not rise to the lift height";
    EXPECT_GE(m.min_leg_clearance, 0.5 * h * (1 - 1e-6)) << "a free fingertip comes within half the lift height";
    EXPECT_GE(m.min_move, 0.01 * diag * (1 - 1e-9)) << "a relocation does not move its finger";
  }
  return m;
}

}  // namespace strata::test
