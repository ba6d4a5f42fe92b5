// epsilon_is_zero_without_hull (the planner's shortcut in min_hold_epsilon): a "zero" is
// exactly a 0 of ferrari_canny_epsilon, on seeded random grasps of 2 to 4 contacts on an
// egg-like spread of points and normals; and it is not vacuous.
#include <gtest/gtest.h>

#include <random>

#include "strata/planner/grasp_quality.hpp"

using namespace strata;

TEST(EpsilonZeroWithoutHull, ImpliesZeroEpsilon) {
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0, 1);
  std::uniform_int_distribution<int> count(2, 4);
  int zeros = 0, positive = 0, quick = 0;
  for (int k = 0; k < 600; ++k) {
    std::vector<GraspContact> c;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      const Vec3 d = Vec3(N(rng), N(rng), N(rng)).normalized();
      // Points on a squashed sphere, normals perturbed from radial (not always convex-like).
      const Vec3 x(1.05 * d.x(), 1.05 * d.y(), 1.5 * d.z());
      c.push_back({x, (d + 0.2 * Vec3(N(rng), N(rng), N(rng))).normalized()});
    }
    for (const int edges : {4, 8}) {
      GraspQualityOptions opt;
      opt.friction = 0.5;
      opt.cone_edges = edges;
      opt.torque_scale = 1.5;
      const double e = ferrari_canny_epsilon(c, Vec3::Zero(), opt);
      const bool z = epsilon_is_zero_without_hull(c, Vec3::Zero(), opt);
      if (z) EXPECT_EQ(e, 0.0) << k << " edges " << edges;
      quick += z;
      zeros += e == 0;
      positive += e > 0;
    }
  }
  std::printf("%d zero epsilons, %d of them shown without a hull; %d positive\n", zeros, quick, positive);
  EXPECT_GT(quick, 100);
  EXPECT_GT(positive, 50);
}
