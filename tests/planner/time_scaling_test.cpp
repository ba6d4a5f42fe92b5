// Rest-to-rest laws: boundary values, derivatives against finite differences, peak rates
// against dense sampling.
#include <gtest/gtest.h>

#include <algorithm>

#include "strata/geometry/error.hpp"
#include "strata/planner/time_scaling.hpp"

using namespace strata;

TEST(TimeScaling, RestToRestBoundaries) {
  for (TimeScaling law : {TimeScaling::quintic, TimeScaling::cubic}) {
    EXPECT_EQ(time_scaling(law, 0).s, 0);
    EXPECT_EQ(time_scaling(law, 1).s, 1);
    EXPECT_EQ(time_scaling(law, 0).ds, 0);
    EXPECT_EQ(time_scaling(law, 1).ds, 0);
    EXPECT_NEAR(time_scaling(law, 1e-12).ds, 0, 1e-10);  // velocity continuous at the switch
    EXPECT_NEAR(time_scaling(law, 1 - 1e-12).ds, 0, 1e-10);
    EXPECT_EQ(time_scaling(law, -0.5).s, 0);
    EXPECT_EQ(time_scaling(law, 1.5).s, 1);
    EXPECT_NEAR(time_scaling(law, 0.5).s, 0.5, 1e-15);  // symmetric laws
  }
  // Quintic also starts and stops with zero acceleration.
  EXPECT_NEAR(time_scaling(TimeScaling::quintic, 1e-9).dds, 0, 1e-6);
  EXPECT_NEAR(time_scaling(TimeScaling::quintic, 1 - 1e-9).dds, 0, 1e-6);
}

TEST(TimeScaling, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (TimeScaling law : {TimeScaling::quintic, TimeScaling::cubic})
    for (double t = 0.05; t < 0.96; t += 0.05) {
      const double ds = (time_scaling(law, t + h).s - time_scaling(law, t - h).s) / (2 * h);
      const double dds = (time_scaling(law, t + h).ds - time_scaling(law, t - h).ds) / (2 * h);
      EXPECT_NEAR(time_scaling(law, t).ds, ds, 1e-8);
      EXPECT_NEAR(time_scaling(law, t).dds, dds, 1e-7);
    }
}

TEST(TimeScaling, PeakRateIsTheMaximumVelocityAndSIsMonotone) {
  for (TimeScaling law : {TimeScaling::quintic, TimeScaling::cubic}) {
    double peak = 0, prev = 0;
    for (int k = 0; k <= 100000; ++k) {
      const ScalingValue v = time_scaling(law, k / 100000.0);
      peak = std::max(peak, v.ds);
      EXPECT_GE(v.s, prev);
      prev = v.s;
    }
    EXPECT_NEAR(peak, peak_rate(law), 1e-9);
  }
}

TEST(TimeScaling, Names) {
  EXPECT_EQ(parse_time_scaling("quintic"), TimeScaling::quintic);
  EXPECT_EQ(parse_time_scaling("cubic"), TimeScaling::cubic);
  EXPECT_EQ(to_string(TimeScaling::cubic), "cubic");
  EXPECT_THROW(parse_time_scaling("linear"), Error);
}
