#pragma once
// Shared by the planner tests: the plan's invariants, recomputed independently from the plan's
// segments and the realised samples (not from the planner's own summary).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "strata/fictitious/fictitious_system.hpp"
#include "strata/geometry/object.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/palm_flows.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata::test {

/// What check_plan_invariants measured (for the tests' printed numbers).
struct InvariantMeasures {
  double final_rotation_error = 0;  ///< rad, of the product of the segments' rotations
  double final_position_error = 0;
  double min_hold_epsilon = 0;      ///< min over segments with a finger away (request's cone)
  double fk = 0, on_surface = 0, height = 0;
  double min_joint_margin = 0;      ///< over the checked samples (rad)
};

/// Checks every invariant of docs/planner.md on plan p (goal: request's axis, angle, translation)
/// realised as tr, with gtest expectations; samples are checked every `stride`.
inline InvariantMeasures check_plan_invariants(const Plan& p, const Trajectory& tr, const Object& object,
                                               const Hand& hand, const PlanRequest& request, std::size_t stride = 7) {
  InvariantMeasures m;
  const int n = hand.size();
  // Exact final pose: the ordered product of the flows' rotations (palm-frame ω: left
  // multiplication), and the sum of the translations, against the goal.
  Mat3 R = Mat3::Identity();
  Vec3 pos = Vec3::Zero();
  for (const Segment& s : p.segments) {
    if (s.coordinate < 3) pos[s.coordinate] += s.delta;
    if (s.coordinate >= 3 && s.coordinate < 6) R = axis_rotation(s.coordinate - 3, s.delta) * R;
  }
  const Mat3 goal = Eigen::AngleAxisd(request.angle, request.axis.normalized()).toRotationMatrix();
  m.final_rotation_error = rotation_distance(R, goal);
  m.final_position_error = (pos - request.translation).norm();
  EXPECT_LT(m.final_rotation_error, 1e-9);
  EXPECT_LT(m.final_position_error, 1e-9);
  EXPECT_LT(rotation_distance(p.final_rotation, goal), 1e-9);
  // One input per segment, continuous state, >= 3 contacts, the object moves only with every
  // finger on it, a free finger's coordinates move only while it is free.
  m.min_hold_epsilon = std::numeric_limits<double>::infinity();
  const double diag = object.bounds().diagonal();
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const Segment& s = p.segments[k];
    EXPECT_GE(s.contacts.size(), 3u);
    EXPECT_NE(s.delta, 0);
    if (s.coordinate < 6) {
      EXPECT_EQ(static_cast<int>(s.contacts.size()), n) << "object flow " << k << " with a finger away";
    } else {
      const int finger = StateLayout::finger_of_index(s.coordinate);
      EXPECT_EQ(std::find(s.contacts.begin(), s.contacts.end(), finger), s.contacts.end())
          << "segment " << k << " moves finger " << finger + 1 << " while it is in contact";
    }
    EXPECT_EQ(static_cast<int>(s.charts.size()), n) << "segment " << k;
    if (static_cast<int>(s.charts.size()) != n) return m;
    if (k + 1 < p.segments.size()) {
      const Segment& next = p.segments[k + 1];
      Eigen::VectorXd x = s.x0;
      x[s.coordinate] += s.delta;
      // A finger relabelled into another chart (an atlas) between the segments: only while it
      // is free, and at the same point (lifted at its height in both charts); its (u, v) then
      // differ, every other coordinate may not.
      for (int i = 0; i < n && next.charts.size() == s.charts.size(); ++i) {
        const std::size_t fi = static_cast<std::size_t>(i);
        if (s.charts[fi] == next.charts[fi]) continue;
        EXPECT_EQ(std::find(next.contacts.begin(), next.contacts.end(), i), next.contacts.end())
            << "finger " << i + 1 << " relabelled in contact after segment " << k;
        const int u = finger_coordinate(i, 0), v = u + 1, z = u + 2;
        EXPECT_GT(x[z], 0) << "finger " << i + 1 << " relabelled on the surface after segment " << k;
        // The fingertip centre: lifted by its radius in a surface chart, the point itself in the space chart.
        const double rho = hand.fingers[fi].tip_radius;
        auto centre = [&](const Eigen::VectorXd& y, int chart) -> Vec3 {
          if (chart == kSpaceChart) return SpaceChart(object).point(Vec3(y[u], y[v], y[z]));
          return object.lift({y[u], y[v], y[z] + rho, chart}, ProjectionMode::smooth).point;
        };
        EXPECT_LT((centre(x, s.charts[fi]) - centre(next.x0, next.charts[fi])).norm(), 1e-9 * diag)
            << "relabelling moves finger " << i + 1;
        x[u] = next.x0[u], x[v] = next.x0[v];
        // Into or out of the space chart all three coordinates change.
        if (s.charts[fi] == kSpaceChart || next.charts[fi] == kSpaceChart) x[z] = next.x0[z];
      }
      EXPECT_LT((x - next.x0).lpNorm<Eigen::Infinity>(), 1e-12) << "state jumps after segment " << k;
      EXPECT_NEAR(s.t1, next.t0, 1e-12);
    }
    // Force closure whenever a finger is away (the request's cone, recomputed).
    if (static_cast<int>(s.contacts.size()) == n) continue;
    std::vector<SurfaceCoords> uv;
    for (int c : s.contacts)
      uv.push_back({s.x0[finger_coordinate(c, 0)], s.x0[finger_coordinate(c, 1)], 0, s.charts[static_cast<std::size_t>(c)]});
    const double e = grasp_epsilon(object, uv, request);
    m.min_hold_epsilon = std::min(m.min_hold_epsilon, e);
    EXPECT_GE(e, request.min_epsilon * (1 - 1e-9)) << "segment " << k;
  }
  // Each relocation's record names its finger's contact before and after, in the charts the
  // segments use: its first segment starts there, its last ends at the new contact.
  for (std::size_t r = 0; r < p.relocations.size(); ++r) {
    const Relocation& rel = p.relocations[r];
    std::vector<std::size_t> own;
    for (std::size_t k = 0; k < p.segments.size(); ++k)
      if (p.segments[k].relocation == static_cast<int>(r)) own.push_back(k);
    EXPECT_FALSE(own.empty()) << "relocation " << r << " has no segments";
    if (own.empty()) continue;
    const Segment &first = p.segments[own.front()], &last = p.segments[own.back()];
    const int f = rel.finger, u = finger_coordinate(f, 0), v = u + 1;
    const std::size_t fi = static_cast<std::size_t>(f);
    Eigen::VectorXd end = last.x0;
    end[last.coordinate] += last.delta;
    const Vec3 from = object.lift({rel.from.x(), rel.from.y(), 0, rel.from_chart}, ProjectionMode::smooth).point;
    const Vec3 to = object.lift({rel.to.x(), rel.to.y(), 0, rel.to_chart}, ProjectionMode::smooth).point;
    const Vec3 start = object.lift({first.x0[u], first.x0[v], 0, first.charts[fi]}, ProjectionMode::smooth).point;
    const Vec3 stop = object.lift({end[u], end[v], 0, last.charts[fi]}, ProjectionMode::smooth).point;
    EXPECT_LT((from - start).norm(), 1e-9 * diag) << "relocation " << r << " does not start at its 'from' contact";
    EXPECT_LT((to - stop).norm(), 1e-9 * diag) << "relocation " << r << " does not end at its 'to' contact";
  }
  // Realisation: FK of the joints gives the tip back, joints inside the limits, contact tips on
  // the surface (closest-mode distance ~ 0) at a fixed (u, v), free tips at the state's height.
  EXPECT_GE(tr.min_contacts, 3);
  EXPECT_LT(tr.max_fk_error, 1e-9);
  EXPECT_GT(tr.min_joint_margin, 0);
  m.min_joint_margin = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < tr.samples.size(); k += stride) {
    const TrajectorySample& s = tr.samples[k];
    int contacts = 0;
    for (std::size_t i = 0; i < s.fingers.size(); ++i) {
      const FingerSample& f = s.fingers[i];
      EXPECT_TRUE(within_limits(hand.fingers[i], f.q));
      m.min_joint_margin = std::min(m.min_joint_margin, joint_margin(hand.fingers[i], f.q));
      const Vec3 tip = fingertip(hand.fingers[i], f.q);
      m.fk = std::max(m.fk, (tip - f.tip).norm());
      const Vec3 local = s.R.transpose() * (tip - s.p);
      if (f.contact) {
        ++contacts;
        m.on_surface = std::max(m.on_surface, std::abs(object.project(local).coords.z));
        // No sliding: the material point (u, v) it touches is the one the next sample touches.
        if (k + 1 < tr.samples.size() && tr.samples[k + 1].fingers[i].contact) {
          EXPECT_EQ(f.u, tr.samples[k + 1].fingers[i].u);
          EXPECT_EQ(f.v, tr.samples[k + 1].fingers[i].v);
          EXPECT_EQ(f.chart, tr.samples[k + 1].fingers[i].chart);
        }
      } else if (f.chart != kSpaceChart && f.z + hand.fingers[i].tip_radius <= object.reach(ProjectionMode::smooth).outside) {
        // Inside the smooth shell lift and project are inverse; above it the lift goes on along
        // the shell's fibres and is not invertible (physical_checks.hpp checks the clearance there).
        m.height = std::max(m.height, std::abs(object.project(local, ProjectionMode::smooth).coords.z -
                                               (f.z + hand.fingers[i].tip_radius)));
      }
    }
    EXPECT_GE(contacts, 3);
  }
  EXPECT_LT(m.fk, 1e-9);
  EXPECT_LT(m.on_surface, 1e-9);
  EXPECT_LT(m.height, 1e-9);
  return m;
}

}  // namespace strata::test
