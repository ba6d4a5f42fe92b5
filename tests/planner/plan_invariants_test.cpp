// The plan's invariants (issue 3) on the default task and others: one input at a time,
// >= 3 contacts, continuity at switches, exact final pose, no sliding, FK(IK) = x,
// joint limits, epsilon > 0 while a finger is away. References are computed here
// independently (Eigen's AngleAxis goal, the object's own projection, FK).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <set>

#include "planner_fixture.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/planner/palm_flows.hpp"

using namespace strata;
using strata::test::task;
using strata::test::test_hand;

namespace {

struct Case {
  std::string name, spec;
  PlanRequest request;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"default", "egg", PlanRequest{}});
  PlanRequest z90;
  z90.axis = Vec3(0, 0, 1);
  z90.angle = std::numbers::pi / 2;
  c.push_back({"z90", "egg", z90});
  PlanRequest xneg;
  xneg.axis = Vec3(1, 0, 0);
  xneg.angle = -std::numbers::pi;
  xneg.time_scaling = TimeScaling::cubic;
  c.push_back({"x-180-cubic", "egg", xneg});
  PlanRequest tr;
  tr.axis = Vec3(0, 1, 0.5);
  tr.angle = std::numbers::pi / 2;
  tr.translation = Vec3(0.1, -0.05, 0.08);
  c.push_back({"translate", "egg", tr});
  PlanRequest sph;
  sph.axis = Vec3(1, -1, 0);
  sph.angle = std::numbers::pi;
  c.push_back({"sphere", "sphere", sph});
  PlanRequest y720;  // two full turns with a translation (issue 11, "Reach")
  y720.axis = Vec3(0, 1, 0);
  y720.angle = 4 * std::numbers::pi;
  y720.translation = Vec3(0, 0.2, 0);
  c.push_back({"y720-translate", "egg", y720});
  return c;
}

class PlanInvariants : public ::testing::TestWithParam<Case> {
 protected:
  const strata::test::Task& t() { return task(GetParam().name, GetParam().spec, GetParam().request); }
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.name;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

}  // namespace

TEST_P(PlanInvariants, SegmentsAreBackToBackFlowsOfOneCoordinate) {
  const Plan& p = t().plan;
  ASSERT_FALSE(p.segments.empty());
  EXPECT_EQ(p.segments.front().t0, 0.0);
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const Segment& s = p.segments[k];
    EXPECT_GT(s.t1, s.t0);
    EXPECT_NE(s.delta, 0.0);
    if (k + 1 < p.segments.size()) EXPECT_EQ(s.t1, p.segments[k + 1].t0);
    // Exactly one coordinate changes (dense evaluation inside the segment) and one velocity is non-zero.
    for (int j = 1; j < 10; ++j) {
      const double tt = s.t0 + (s.t1 - s.t0) * j / 10.0;
      const PlanState st = evaluate(p, tt);
      int changed = 0, moving = 0;
      for (Eigen::Index c = 0; c < st.x.size(); ++c) {
        changed += st.x[c] != s.x0[c] ? 1 : 0;
        moving += st.xdot[c] != 0 ? 1 : 0;
      }
      EXPECT_EQ(changed, 1) << "segment " << k;
      EXPECT_EQ(moving, 1) << "segment " << k;
      EXPECT_NE(st.x[s.coordinate], s.x0[s.coordinate]);
    }
  }
}

TEST_P(PlanInvariants, ContinuousPositionAndVelocityAtSwitches) {
  const Plan& p = t().plan;
  for (std::size_t k = 0; k + 1 < p.segments.size(); ++k) {
    const PlanState end = evaluate_segment(p, static_cast<int>(k), p.segments[k].t1);
    const PlanState next = evaluate_segment(p, static_cast<int>(k + 1), p.segments[k + 1].t0);
    EXPECT_LT((end.x - next.x).cwiseAbs().maxCoeff(), 1e-12) << "switch " << k;
    EXPECT_LT((end.R - next.R).norm(), 1e-12) << "switch " << k;
    EXPECT_EQ(end.xdot.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(next.xdot.cwiseAbs().maxCoeff(), 0.0);
  }
  // The sampled trajectory has no jumps either: between samples dt apart the state moves
  // by at most peak speed * dt (plus rounding).
  const Trajectory& tr = t().trajectory;
  const PlanRequest& r = p.request;
  const double v_max = peak_rate(r.time_scaling) * 0 + std::max({r.angular_speed, r.linear_speed, r.chart_speed});
  for (std::size_t k = 1; k < tr.samples.size(); ++k) {
    const auto& a = tr.samples[k - 1];
    const auto& b = tr.samples[k];
    const double dt = b.t - a.t;
    EXPECT_LE((b.p - a.p).norm(), v_max * dt * 1.0001 + 1e-12);
    EXPECT_LE((b.phi - a.phi).cwiseAbs().maxCoeff(), v_max * dt * 1.0001 + 1e-12);
  }
}

TEST_P(PlanInvariants, ReachesTheGoalExactly) {
  const auto& tk = t();
  const PlanRequest& r = tk.request;
  const Mat3 goal = Eigen::AngleAxisd(r.angle, r.axis.normalized()).toRotationMatrix();
  EXPECT_LT(rotation_distance(tk.plan.final_rotation, goal), 1e-9);
  EXPECT_LT((tk.plan.final_state.head<3>() - r.translation).norm(), 1e-9);
  EXPECT_LT(tk.plan.summary.final_orientation_error, 1e-9);
  EXPECT_LT(tk.plan.summary.final_position_error, 1e-9);
  const TrajectorySample& last = tk.trajectory.samples.back();
  EXPECT_EQ(last.t, tk.plan.duration());
  EXPECT_LT((last.R - goal).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((last.p - r.translation).norm(), 1e-9);
  // The orientation really is the ordered product of the flows: recompose it here.
  Mat3 R = Mat3::Identity();
  for (const Segment& s : tk.plan.segments)
    if (s.coordinate >= 3 && s.coordinate < 6) R = axis_rotation(s.coordinate - 3, s.delta) * R;
  EXPECT_LT((R - goal).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_P(PlanInvariants, AtLeastThreeContactsAndObjectStillWhileAFingerIsAway) {
  const auto& tk = t();
  const int n = tk.plan.fingers;
  for (const Segment& s : tk.plan.segments) {
    EXPECT_GE(s.contacts.size(), 3u);
    const bool finger_flow = s.coordinate >= 6;
    if (finger_flow) {
      const int i = (s.coordinate - 6) / 3;
      EXPECT_EQ(s.contacts.size(), static_cast<std::size_t>(n - 1));
      EXPECT_EQ(std::count(s.contacts.begin(), s.contacts.end(), i), 0);
    } else {
      EXPECT_EQ(s.contacts.size(), static_cast<std::size_t>(n));  // the object moves only with every finger on it
    }
  }
  EXPECT_GE(tk.trajectory.min_contacts, 3);
  for (const TrajectorySample& s : tk.trajectory.samples) {
    int c = 0;
    for (const FingerSample& f : s.fingers) {
      c += f.contact ? 1 : 0;
      EXPECT_EQ(f.contact, f.z == 0.0);
      EXPECT_GE(f.z, 0.0);
      EXPECT_LE(f.z, tk.request.lift_height + 1e-15);
    }
    EXPECT_GE(c, 3) << "t = " << s.t;
  }
}

TEST_P(PlanInvariants, RelocationsLiftMoveOneParameterAtATimeAndPutDown) {
  const auto& tk = t();
  const Plan& p = tk.plan;
  std::map<int, std::vector<const Segment*>> by_relocation;
  for (const Segment& s : p.segments)
    if (s.relocation >= 0) by_relocation[s.relocation].push_back(&s);
  EXPECT_EQ(by_relocation.size(), p.relocations.size());
  for (const auto& [id, segs] : by_relocation) {
    ASSERT_GE(segs.size(), 2u);
    const int i = p.relocations[static_cast<std::size_t>(id)].finger;
    EXPECT_EQ(segs.front()->coordinate, finger_coordinate(i, 2));
    EXPECT_EQ(segs.front()->delta, tk.request.lift_height);
    EXPECT_EQ(segs.back()->coordinate, finger_coordinate(i, 2));
    EXPECT_EQ(segs.back()->delta, -tk.request.lift_height);
    for (std::size_t k = 1; k + 1 < segs.size(); ++k) {
      const int w = segs[k]->coordinate - finger_coordinate(i, 0);
      EXPECT_TRUE(w == 0 || w == 1);  // u_i or v_i only, at height h
    }
  }
}

TEST_P(PlanInvariants, NoSlidingAndFingertipsWhereTheStateSays) {
  const auto& tk = t();
  const Object& obj = *tk.object;
  const Hand& hand = test_hand();
  const int n = tk.plan.fingers;
  // The material point each finger holds since it last touched down.
  std::vector<Vec3> held(static_cast<std::size_t>(n));
  std::vector<bool> holding(static_cast<std::size_t>(n), false);
  std::vector<Vec2> held_uv(static_cast<std::size_t>(n));
  double worst_contact = 0, worst_free = 0;
  for (const TrajectorySample& s : tk.trajectory.samples) {
    for (int i = 0; i < n; ++i) {
      const FingerSample& f = s.fingers[static_cast<std::size_t>(i)];
      const Vec3 tip = fingertip(hand.fingers[static_cast<std::size_t>(i)], f.q);  // FK of the joints
      if (f.contact) {
        if (!holding[static_cast<std::size_t>(i)]) {
          holding[static_cast<std::size_t>(i)] = true;
          held_uv[static_cast<std::size_t>(i)] = Vec2(f.u, f.v);
          held[static_cast<std::size_t>(i)] = s.R.transpose() * (tip - s.p);
        }
        // (u, v) constant while in contact, and the tip is that material point of the object.
        EXPECT_EQ(f.u, held_uv[static_cast<std::size_t>(i)].x());
        EXPECT_EQ(f.v, held_uv[static_cast<std::size_t>(i)].y());
        worst_contact = std::max(worst_contact, (tip - (s.p + s.R * held[static_cast<std::size_t>(i)])).norm());
        // And that point is on the surface at (u, v): the object's own projection says z = 0.
      } else {
        holding[static_cast<std::size_t>(i)] = false;
        // Free tip: projecting it back gives the state's (u, v, z) (independent of lift).
        const Projection pr = obj.project(s.R.transpose() * (tip - s.p), ProjectionMode::smooth);
        worst_free = std::max(worst_free, std::abs(pr.coords.z - f.z));
      }
    }
  }
  EXPECT_LT(worst_contact, 1e-9);
  EXPECT_LT(worst_free, 1e-9);
  // Contact points lie on the surface.
  for (const TrajectorySample& s : {tk.trajectory.samples.front(), tk.trajectory.samples.back()})
    for (int i = 0; i < n; ++i) {
      const Vec3 tip = s.fingers[static_cast<std::size_t>(i)].tip;
      EXPECT_LT(std::abs(obj.project(s.R.transpose() * (tip - s.p)).coords.z), 1e-9);
    }
}

TEST_P(PlanInvariants, ForwardKinematicsReturnsTheTipAndJointsStayInLimits) {
  const auto& tk = t();
  const Hand& hand = test_hand();
  double fk = 0, jump = 0;
  std::vector<JointVec> prev;
  for (const TrajectorySample& s : tk.trajectory.samples) {
    for (std::size_t i = 0; i < s.fingers.size(); ++i) {
      const Finger& f = hand.fingers[i];
      fk = std::max(fk, (fingertip(f, s.fingers[i].q) - s.fingers[i].tip).norm());
      EXPECT_TRUE(within_limits(f, s.fingers[i].q)) << "finger " << i + 1 << " at t = " << s.t;
      if (!prev.empty()) jump = std::max(jump, (s.fingers[i].q - prev[i]).cwiseAbs().maxCoeff());
    }
    prev.clear();
    for (const auto& f : s.fingers) prev.push_back(f.q);
  }
  EXPECT_LT(fk, 1e-9);
  EXPECT_LT(tk.trajectory.max_fk_error, 1e-9);
  EXPECT_GT(tk.trajectory.min_joint_margin, 0.0);
  EXPECT_LT(jump, 0.05);  // branch continuity: at 1 ms no joint moves by more than 0.05 rad
}

TEST_P(PlanInvariants, ForceClosureWhenAFingerIsAway) {
  const auto& tk = t();
  const Plan& p = tk.plan;
  for (const Segment& s : p.segments) {
    if (s.contacts.size() == static_cast<std::size_t>(p.fingers)) continue;
    std::vector<Vec2> uv;
    for (int c : s.contacts) uv.emplace_back(s.x0[finger_coordinate(c, 0)], s.x0[finger_coordinate(c, 1)]);
    EXPECT_GT(grasp_epsilon(*tk.object, uv, tk.request), 0.0);
  }
  for (const Relocation& r : p.relocations) EXPECT_GE(r.epsilon, tk.request.min_epsilon);
  EXPECT_GT(p.summary.min_epsilon, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Tasks, PlanInvariants, ::testing::ValuesIn(cases()), case_name);

TEST(DefaultTask, NeedsRelocationsAndReportsItsFigures) {
  const auto& tk = task("default", "egg", PlanRequest{});
  const PlanSummary& s = tk.plan.summary;
  EXPECT_GE(s.relocations, 2);  // a full turn needs several relocations
  EXPECT_EQ(tk.plan.request.angle, 2 * std::numbers::pi);
  EXPECT_EQ(tk.plan.request.axis, Vec3(1, 1, 1));
  EXPECT_GT(s.min_joint_margin, 0.0);
  EXPECT_GE(s.min_epsilon, tk.request.min_epsilon);
  EXPECT_GT(s.planning_time, 0.0);
  EXPECT_NEAR(s.duration, tk.plan.duration(), 0);
  std::printf("default task: %d relocations, %d local steps, %zu segments, %.3f s, eps_min %.4g, margin_min %.4g rad "
              "(sampled %.4g), FK error %.3g, planning %.2f ms\n",
              s.relocations, s.local_steps, tk.plan.segments.size(), s.duration, s.min_epsilon, s.min_joint_margin,
              tk.trajectory.min_joint_margin, tk.trajectory.max_fk_error, s.planning_time * 1e3);
}
