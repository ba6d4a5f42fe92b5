#pragma once
// The search limit of the planner tests' long plans on meshes.
#include <cstdlib>

#include "strata/planner/plan_request.hpp"

namespace strata::test {

/// PlanRequest::time_limit's default (120 s, as `strata plan`), times STRATA_TEST_TIME_SCALE when
/// that is set to a number above 1. scripts/sanitize.sh sets it: under ASan + UBSan on shared
/// cores the planner runs ~4-8x slower, and cow.off 360 deg (34 s in a normal build) stopped at
/// 120 s. The limit only stops the search (planner_context.cpp), so a plan found within it is the
/// same plan; a normal build keeps the plain default, and with it the check that these plans fit.
inline double test_time_limit() {
  const char* s = std::getenv("STRATA_TEST_TIME_SCALE");
  const double scale = s ? std::strtod(s, nullptr) : 1;
  return PlanRequest{}.time_limit * (scale > 1 ? scale : 1);
}

}  // namespace strata::test
