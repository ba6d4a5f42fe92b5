// validate_request refuses goals that need more than 10^4 local steps (docs/planner.md,
// "Request limits"): `strata plan --translate 1e300,0,0` used to run for minutes.
#include <gtest/gtest.h>

#include <numbers>

#include "strata/geometry/error.hpp"
#include "strata/planner/plan_request.hpp"

using namespace strata;

namespace {

std::string error_of(const PlanRequest& r) {
  try {
    validate_request(r);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PlanRequestLimits, TranslationAndAngleAreBoundedByTheStepCount) {
  PlanRequest r;
  r.translation = Vec3(2500, 0, 0);  // exactly 10^4 steps of 0.25
  EXPECT_EQ(error_of(r), "");
  r.translation = Vec3(2500.5, 0, 0);
  EXPECT_NE(error_of(r).find("the planner takes at most 10000"), std::string::npos) << error_of(r);
  r.translation = Vec3(1e300, 1e300, 1e300);  // the norm overflows unless computed stably
  EXPECT_NE(error_of(r).find("translation of length 1.73205e+300"), std::string::npos) << error_of(r);
  r.translation = Vec3::Zero();
  r.angle = 1e4 * r.max_step_angle;
  EXPECT_EQ(error_of(r), "");
  r.angle = -1.001e4 * r.max_step_angle;
  EXPECT_NE(error_of(r).find("rotation angle"), std::string::npos) << error_of(r);
  r.angle = 1e4 * std::numbers::pi / 6;
  r.max_step_angle = 0.1;  // the bound follows the step size
  EXPECT_NE(error_of(r).find("local steps of at most 0.1 rad"), std::string::npos) << error_of(r);
}

}  // namespace
