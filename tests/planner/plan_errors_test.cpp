// Bad requests get a strata::Error with a message, never a NaN or a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "planner_fixture.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/plan_job.hpp"

using namespace strata;
using strata::test::test_hand;

namespace {

void expect_error(const PlanRequest& r, const std::string& fragment, const Hand& hand = test_hand()) {
  const auto egg = make_object("egg");
  try {
    plan_manipulation(*egg, hand, r);
    FAIL() << "expected strata::Error containing '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PlanErrors, BadRequests) {
  PlanRequest r;
  r.axis = Vec3::Zero();
  expect_error(r, "axis");
  r = PlanRequest{};
  r.friction = 0;
  expect_error(r, "friction");
  r.friction = -1;
  expect_error(r, "friction");
  r = PlanRequest{};
  r.angle = NAN;
  expect_error(r, "angle");
  r = PlanRequest{};
  r.translation = Vec3(INFINITY, 0, 0);
  expect_error(r, "translation");
  r = PlanRequest{};
  r.dt = 0;
  expect_error(r, "dt");
  r = PlanRequest{};
  r.lift_height = -0.1;
  expect_error(r, "lift height");
  r = PlanRequest{};
  r.initial_contacts = {Vec2(0, 0)};
  expect_error(r, "initial contacts");
  r.initial_contacts = {Vec2(0, 0.78), Vec2(0, 2.36), Vec2(0, -2.36), Vec2(5, -0.78)};
  expect_error(r, "u = 5");
}

TEST(PlanErrors, UnreachableGoalAndUntouchableObject) {
  PlanRequest far;
  far.angle = 0;
  far.translation = Vec3(3, 0, 0);  // the object would leave the hand
  expect_error(far, "not reachable");
  Hand moved = test_hand();
  for (Finger& f : moved.fingers) f.base_position += Vec3(10, 0, 0);
  expect_error(PlanRequest{}, "cannot touch", moved);
}

// The wall-clock safety net: one line with the limit as given (not "0.001000"), no crash.
TEST(PlanErrors, TimeLimitIsReported) {
  PlanRequest r;
  r.time_limit = 1e-3;
  r.angle = 4 * std::numbers::pi;  // far more work than a millisecond
  expect_error(r, "planning stopped: the time limit of 0.001 s was reached before the goal");
}

// A plan longer than --max-samples samples at dt is refused before it is realised, with a dt
// that fits; that dt is then accepted.
TEST(PlanErrors, TooManySamplesIsRefusedWithTheDtThatFits) {
  PlanJob job;
  job.angle_deg = 10;
  job.max_samples = 100;
  std::string message;
  try {
    run_plan(prepare_plan(job));
    FAIL() << "expected strata::Error";
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("more than --max-samples 100; pass --dt "), std::string::npos) << message;
  const std::size_t at = message.find("pass --dt ") + std::string("pass --dt ").size();
  job.dt = std::stod(message.substr(at));
  const PlanRun run = run_plan(prepare_plan(job));
  EXPECT_LE(run.trajectory.samples.size(), 100u);
  EXPECT_GE(run.trajectory.samples.size(), 90u);  // the suggested dt is not needlessly coarse
  job.max_samples = 1;
  EXPECT_THROW(prepare_plan(job), Error);
}

TEST(PlanErrors, ExplicitUnreachableContact) {
  PlanRequest r;
  // Finger 1 sits at longitude 45 degrees; the opposite side of the egg is out of its reach.
  r.initial_contacts = {Vec2(0, -2.36), Vec2(0, 2.36), Vec2(0, -2.36), Vec2(0, -0.78)};
  expect_error(r, "finger 1");
}

TEST(PlanErrors, NoMotionIsAnEmptyButValidPlan) {
  PlanRequest r;
  r.angle = 0;
  const auto egg = make_object("egg");
  const Plan p = plan_manipulation(*egg, test_hand(), r);
  EXPECT_TRUE(p.segments.empty());
  EXPECT_EQ(p.summary.final_orientation_error, 0);
  const Trajectory t = realise(p, *egg, test_hand());
  EXPECT_EQ(t.samples.size(), 1u);
}

TEST(ObjectScaling, ScaledSphereMatchesBiggerSphere) {
  auto scaled = ScaledObject(make_object("sphere:1"), 2.0);
  const auto big = make_object("sphere:2");
  for (double u : {-1.0, 0.0, 0.7})
    for (double v : {-2.0, 0.5, 3.0}) {
      const Lifted a = scaled.lift({u, v, 0.3}, ProjectionMode::smooth);
      const Lifted b = big->lift({u, v, 0.3}, ProjectionMode::smooth);
      EXPECT_LT((a.point - b.point).norm(), 1e-12);
      const Projection pa = scaled.project(Vec3(1, 2, 3));
      const Projection pb = big->project(Vec3(1, 2, 3));
      EXPECT_NEAR(pa.coords.z, pb.coords.z, 1e-12);
    }
  EXPECT_NEAR(scaled.bounds().diagonal(), big->bounds().diagonal(), 1e-12);
  const auto fitted = fit_to_egg(make_object("sphere:5"));
  EXPECT_NEAR(fitted->bounds().diagonal(), make_object("egg")->bounds().diagonal(), 1e-9);
}
