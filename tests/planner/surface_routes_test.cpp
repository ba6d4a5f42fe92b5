// Routes over the surface through the surface-spread candidates (planner/src/surface_routes):
// on a sphere against the great-circle distance, around a forbidden region, and on the fitted
// bunny00 atlas, where the straight chord between two contacts jumps across the object.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <random>

#include "../../planner/src/planner_context.hpp"
#include "../../planner/src/surface_routes.hpp"
#include "planner_fixture.hpp"
#include "strata/planner/object_scaling.hpp"

namespace strata::detail {
namespace {

bool share_chart(std::vector<int> a, std::vector<int> b) {
  std::vector<int> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  return !both.empty();
}

// Length of the route from `from` through `route` (candidate indices) to `to`; checks every step
// on the way: at most the graph's reach long, some chart holding both ends, midpoint near the surface.
double checked_length(const PlannerContext& ctx, const SurfaceSample& from, const std::vector<int>& route,
                      const SurfaceSample& to) {
  const CandidateGraph& g = ctx.candidate_graph();
  std::vector<const SurfaceSample*> way{&from};
  for (const int c : route) way.push_back(&ctx.candidates[static_cast<std::size_t>(c)]);
  way.push_back(&to);
  double length = 0;
  for (std::size_t k = 1; k < way.size(); ++k) {
    const Vec3 a = way[k - 1]->point, b = way[k]->point;
    const double d = (b - a).norm();
    length += d;
    EXPECT_LE(d, g.reach * (1 + 1e-12)) << "step " << k;
    if (d == 0) continue;
    EXPECT_TRUE(share_chart(ctx.object.charts_at(way[k - 1]->coords()), ctx.object.charts_at(way[k]->coords())))
        << "step " << k;
    const double z = ctx.object.project(0.5 * (a + b), ProjectionMode::closest).coords.z;
    EXPECT_LE(std::abs(z), kRouteHug * d * (1 + 1e-12)) << "step " << k;
  }
  return length;
}

TEST(SurfaceRoutes, FollowASphereWithinTenPercentOfTheGreatCircle) {
  const double radius = 1.5;
  const auto sphere = make_object("sphere:1.5");
  const PlanRequest request;
  const PlannerContext ctx(*sphere, test::test_hand(), request, CandidateSource::surface_spread);
  ASSERT_GT(ctx.candidates.size(), 1000u);
  const CandidateGraph& g = ctx.candidate_graph();
  EXPECT_GT(g.reach, 0);
  const SurfaceSample& from = ctx.candidates[0];
  SurfaceRoutes routes(ctx, from, [](int) { return true; });
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(1, static_cast<int>(ctx.candidates.size()) - 1);
  double worst = 0;
  for (int k = 0; k < 40; ++k) {
    const int target = pick(rng);
    const SurfaceSample& to = ctx.candidates[static_cast<std::size_t>(target)];
    const std::vector<int> route = routes.route(to);
    ASSERT_FALSE(route.empty());
    EXPECT_EQ(route.back(), target);  // the target is a candidate: the route ends on it
    const double length = checked_length(ctx, from, route, to);
    const double arc = radius * std::acos(std::clamp(from.point.dot(to.point) / (radius * radius), -1.0, 1.0));
    // A polyline of chords through points of the sphere is at least the straight chord.
    EXPECT_GE(length, (to.point - from.point).norm() * (1 - 1e-12));
    worst = std::max(worst, length / arc);
  }
  std::printf("sphere: worst route / great-circle length %.4f (reach %.3f)\n", worst, g.reach);
  EXPECT_LE(worst, 1.10);
}

TEST(SurfaceRoutes, GoAroundCandidatesThatAreNotUsable) {
  const auto sphere = make_object("sphere:1.5");
  const PlanRequest request;
  const PlannerContext ctx(*sphere, test::test_hand(), request, CandidateSource::surface_spread);
  // Two points on the equator, either side of a forbidden cap about +x: the route bends round it.
  auto nearest = [&](const Vec3& p) {
    std::size_t best = 0;
    for (std::size_t c = 0; c < ctx.candidates.size(); ++c)
      if ((ctx.candidates[c].point - p).norm() < (ctx.candidates[best].point - p).norm()) best = c;
    return best;
  };
  const std::size_t a = nearest({0, 1.5, 0}), b = nearest({0, -1.5, 0});
  auto forbidden = [&](int c) { return ctx.candidates[static_cast<std::size_t>(c)].point.x() > 0.2; };
  SurfaceRoutes routes(ctx, ctx.candidates[a], [&](int c) { return !forbidden(c); });
  const std::vector<int> route = routes.route(ctx.candidates[b]);
  ASSERT_FALSE(route.empty());
  for (const int c : route) EXPECT_FALSE(forbidden(c)) << "candidate " << c;
  checked_length(ctx, ctx.candidates[a], route, ctx.candidates[b]);
  // A target whose every neighbour is forbidden (and itself) has no route.
  const std::size_t cap = nearest({1.5, 0, 0});
  EXPECT_TRUE(routes.route(ctx.candidates[cap]).empty());
}

// On the fitted bunny00 the straight chord between far contacts leaves the surface: its closest
// points jump by more than half a unit where it passes through the body, and no chart holds both
// sides of the jump. The routes still join every pair of candidates, one chart per step.
TEST(SurfaceRoutes, JoinFarContactsOnTheBunnyAtlas) {
  const auto bunny = fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/bunny00.off", "atlas"));
  ASSERT_GT(bunny->chart_count(), 1);
  const PlanRequest request;
  const PlannerContext ctx(*bunny, test::test_hand(), request, CandidateSource::surface_spread);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(ctx.candidates.size()) - 1);
  int jumps = 0;
  for (int k = 0; k < 6; ++k) {
    const SurfaceSample& from = ctx.candidates[static_cast<std::size_t>(pick(rng))];
    SurfaceRoutes routes(ctx, from, [](int) { return true; });
    for (int j = 0; j < 8; ++j) {
      const SurfaceSample& to = ctx.candidates[static_cast<std::size_t>(pick(rng))];
      if (&to == &from) continue;
      const std::vector<int> route = routes.route(to);
      ASSERT_FALSE(route.empty());
      checked_length(ctx, from, route, to);
      // Does the chord jump? Its closest points 0.1 apart along it, more than 0.5 apart on the surface.
      const int n = std::max(2, static_cast<int>(std::ceil((to.point - from.point).norm() / 0.1)));
      Vec3 prev = from.point;
      for (int s = 1; s <= n; ++s) {
        const Vec3 p = bunny->project(from.point + (to.point - from.point) * (double(s) / n), ProjectionMode::closest).point;
        if ((p - prev).norm() > 0.5) {
          ++jumps;
          break;
        }
        prev = p;
      }
    }
  }
  std::printf("bunny00: %d of the 48 chords jump across the object\n", jumps);
  EXPECT_GT(jumps, 0);  // the case the routes are for occurs among these pairs
}

}  // namespace
}  // namespace strata::detail
