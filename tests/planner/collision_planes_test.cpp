// Supporting-plane certificates of the collision checks (SupportPlanes, planes_certify, the planes
// carried by finger_clearance): sound on convex objects, checked against independent references
// (dense samples of the surface and of the segments) with seeded random cases, and never changing
// a verdict of the exact check.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "planner_fixture.hpp"
#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/planner/collision.hpp"
#include "strata/planner/object_scaling.hpp"

using namespace strata;
using strata::test::test_hand;

namespace {

struct Named {
  std::string name;
  std::shared_ptr<Object> object;
};

std::vector<Named> convex_objects() {
  return {{"egg", std::make_shared<Egg>()},
          {"sphere", std::make_shared<Sphere>(1.3)},
          {"ellipsoid", std::make_shared<Ellipsoid>(1.2, 0.7, 1.6)},
          {"scaled egg", std::make_shared<ScaledObject>(std::make_unique<Egg>(), 0.6, Vec3(0.2, -0.1, 0.3))}};
}

/// A dense sample of the surface: lift(u, v, 0) on an n x 2n grid of the chart.
std::vector<Vec3> dense_surface(const Object& o, int n) {
  const ChartDomain d = o.domain();
  std::vector<Vec3> out;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double u = d.u_min + (d.u_max - d.u_min) * i / n, v = d.v_min + (d.v_max - d.v_min) * j / (2 * n);
      out.push_back(o.lift({u, v, 0.0}).point);
    }
  return out;
}

Vec3 random_point(const Object& o, std::mt19937& rng, double grow) {
  const Box3 b = o.bounds();
  std::uniform_real_distribution<double> U(0, 1);
  const Vec3 c = b.center(), h = 0.5 * (b.hi - b.lo) * grow;
  return c + Vec3((2 * U(rng) - 1) * h.x(), (2 * U(rng) - 1) * h.y(), (2 * U(rng) - 1) * h.z());
}

}  // namespace

TEST(ObjectConvexity, OnlyProvenClassesClaimIt) {
  EXPECT_TRUE(Egg().convex());
  EXPECT_TRUE(Sphere(2).convex());
  EXPECT_TRUE(Ellipsoid(1, 2, 3).convex());
  EXPECT_FALSE(Peanut().convex());
  EXPECT_TRUE(ScaledObject(std::make_unique<Egg>(), 2.0).convex());
  EXPECT_FALSE(ScaledObject(std::make_unique<Peanut>(), 2.0).convex());
}

// The claim behind every plane certificate: the tangent plane at any foot point supports the
// solid. Reference: a dense sample of the surface (independent of project), every sample on
// the inner side of every tested plane. The same test finds the peanut's waist (not vacuous).
TEST(SupportPlanes, TangentPlanesSupportADenseSampleOfTheSurface) {
  std::mt19937 rng(20261219);
  auto worst_excess = [&](const Object& o) {
    const std::vector<Vec3> dense = dense_surface(o, 400);
    double worst = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 200; ++k) {
      const Projection f = o.project(random_point(o, rng, 1.6));
      const double off = f.normal.dot(f.point);
      for (const Vec3& s : dense) worst = std::max(worst, f.normal.dot(s) - off);
    }
    return worst;
  };
  for (const auto& [name, o] : convex_objects()) EXPECT_LE(worst_excess(*o), 1e-12) << name;
  EXPECT_GT(worst_excess(Peanut()), 0.05) << "the support test must see a non-convex waist";
}

// The plane bound against the signed distance, with an independent upper reference for it: the
// distance to a dense surface sample bounds |d| from above outside, and from below (minus the
// sample spacing) inside.
TEST(SupportPlanes, BoundNeverExceedsTheSignedDistance) {
  std::mt19937 rng(7);
  for (const auto& [name, o] : convex_objects()) {
    const std::vector<Vec3> dense = dense_surface(*o, 300);
    // Largest gap between neighbouring samples: a bound on how far the true surface is from the sample.
    const double spacing = 0.05 * o->bounds().diagonal();
    for (int k = 0; k < 300; ++k) {
      const Vec3 p = random_point(*o, rng, 1.8);
      const Projection f = o->project(random_point(*o, rng, 1.8));
      const double bound = f.normal.dot(p) - f.normal.dot(f.point);
      const Projection exact = o->project(p);
      EXPECT_LE(bound, exact.coords.z + 1e-12) << name << " " << k;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec3& s : dense) nearest = std::min(nearest, (p - s).norm());
      if (exact.coords.z > 0)
        EXPECT_LE(bound, nearest + 1e-12) << name << " " << k;
      else
        EXPECT_LE(bound, -nearest + spacing) << name << " " << k;
    }
  }
}

// planes_certify against a dense sample of the segment: a certified segment has every sample at
// >= threshold - tolerance (what the exact check tests at its nodes), and segment_clearance calls
// it clear. Random planes from the foot points of random points, random thresholds.
TEST(SupportPlanes, CertifiedSegmentsPassTheExactCheckEverywhere) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& [name, o] : convex_objects()) {
    const double tol = 1e-4 * o->bounds().diagonal();
    int certified = 0;
    for (int k = 0; k < 1500; ++k) {
      SupportPlanes planes;
      const int count = 1 + static_cast<int>(U(rng) * SupportPlanes::kMax);
      const Vec3 a = random_point(*o, rng, 2.2);
      const Vec3 b = k % 3 == 0 ? a : random_point(*o, rng, 2.2);
      for (int j = 0; j < count; ++j) {
        // Near the segment (the planner's planes come from nearby feet) or anywhere.
        const Vec3 q = j == 0 ? a + U(rng) * (b - a) : random_point(*o, rng, 1.5);
        const Projection f = o->project(q);
        planes.add(f.point, f.normal);
      }
      const double ta = 0.3 * U(rng), tb = k % 2 ? ta : 0.3 * U(rng);
      if (!planes_certify(planes, a, b, ta, tb, tol)) continue;
      ++certified;
      for (int j = 0; j <= 400; ++j) {
        const double t = j / 400.0;
        const double d = o->project(a + t * (b - a)).coords.z;
        ASSERT_GE(d, ta + t * (tb - ta) - tol) << name << " " << k << " t " << t;
      }
      EXPECT_TRUE(segment_clearance(*o, a, b, ta, tb, tol).clear) << name << " " << k;
    }
    EXPECT_GT(certified, 150) << name << ": the certificate must be useful, not only sound";
  }
}

// The exact minimum of the envelope: a segment that dips below the threshold between two planes'
// crossing is refused even though both ends pass.
TEST(SupportPlanes, CrossingOfTwoPlanesIsChecked) {
  SupportPlanes planes;
  planes.add(Vec3(0, 0, 0), Vec3(1, 0, 0));   // x <= 0
  planes.add(Vec3(0, 0, 0), Vec3(-1, 0, 0));  // x >= 0: together the plane x = 0
  // From (1, 0, 0) to (-1, 0, 0): bound |x|, 1 at both ends, 0 in the middle.
  EXPECT_FALSE(planes_certify(planes, Vec3(1, 0, 0), Vec3(-1, 0, 0), 0.5, 0.5, 1e-4));
  EXPECT_TRUE(planes_certify(planes, Vec3(1, 0, 0), Vec3(0.6, 1, 0), 0.5, 0.5, 1e-4));
  EXPECT_FALSE(planes_certify(SupportPlanes{}, Vec3(1, 0, 0), Vec3(2, 0, 0), 0, 0, 1e-4));
}

// finger_clearance with planes carried along a random walk of the joints gives the exact check's
// verdict, failing link, distance and point at every step (with fewer distance queries), on
// convex objects; on the non-convex peanut and cow the same holds with distance balls instead of
// planes (the failing distance to 1e-12 of the diagonal).
TEST(FingerPlanes, CarriedPlanesKeepEveryVerdict) {
  const Hand& hand = test_hand();
  std::vector<Named> objects = convex_objects();
  objects.push_back({"peanut", std::make_shared<Peanut>()});
  // A real mesh (exact distances, a non-convex shape): cow fitted to the egg's size, as the CLI does.
  objects.push_back({"cow", std::shared_ptr<Object>(fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/cow.off", "none")))});
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& [name, o] : objects) {
    const double tol = 1e-4 * o->bounds().diagonal();
    long with = 0, without = 0, clear = 0, steps = 0;
    for (int walk = 0; walk < 40; ++walk) {
      const int fi = walk % hand.size();
      const Finger& f = hand.fingers[static_cast<std::size_t>(fi)];
      JointVec q = f.q_home + 0.3 * JointVec(N(rng), N(rng), N(rng));
      // A contact's ball (with its tangent plane) at the surface point nearest the fingertip.
      const FreeBall ball = tangent_ball(*o, o->project(fingertip(f, q)).point, 0.5 * o->bounds().diagonal(), 0.5 * tol);
      FingerPlanes planes;
      for (int k = 0; k < 60; ++k, ++steps) {
        q += 0.02 * JointVec(N(rng), N(rng), N(rng));
        ClearanceRule rule;
        for (double& m : rule.moved) m = 0.01 * U(rng);
        rule.spread = k % 4 == 0 ? 0.15 : 0.0;
        rule.tip_gap = k % 5 == 0 ? 0.1 : -1.0;
        const FingerLinks links = finger_links(f, q);
        const bool use_ball = k % 2 == 0;
        const FingerClearance a = finger_clearance(*o, Vec3::Zero(), Mat3::Identity(), f, links, rule, tol,
                                                   use_ball ? ball : FreeBall{}, &planes);
        const FingerClearance b =
            finger_clearance(*o, Vec3::Zero(), Mat3::Identity(), f, links, rule, tol, use_ball ? ball : FreeBall{});
        ASSERT_EQ(a.clear, b.clear) << name << " walk " << walk << " step " << k;
        ASSERT_EQ(a.link, b.link) << name << " walk " << walk << " step " << k;
        if (!a.clear && o->convex()) {
          EXPECT_EQ(a.distance, b.distance);
          EXPECT_EQ(a.point, b.point);
        } else if (!a.clear) {
          // The peanut's closest point is found numerically, from the seed project_near is given:
          // the balls' seeds change the last bits of the failing distance, not the failing point.
          EXPECT_NEAR(a.distance, b.distance, 1e-12 * o->bounds().diagonal());
          EXPECT_EQ(a.point, b.point);
        }
        EXPECT_LE(a.evaluations, b.evaluations);
        with += a.evaluations, without += b.evaluations, clear += a.clear;
      }
    }
    std::printf("%s: %ld of %ld poses clear, %ld distance queries with planes, %ld without\n", name.c_str(), clear,
                steps, with, without);
    EXPECT_GT(clear, steps / 10) << name << ": the walk must reach clear poses";
    if (o->convex())
      EXPECT_LT(with, without / 2) << name;
    else
      EXPECT_LT(with, without) << name;  // distance balls (no planes on a non-convex object)
  }
}

// segment_clearance with planes (given ones, the contact's, the nodes') against itself without:
// the same verdict, and on a failure the same failing point and distance; never more queries.
TEST(SupportPlanes, SegmentClearanceVerdictsUnchanged) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& [name, o] : convex_objects()) {
    const double tol = 1e-4 * o->bounds().diagonal();
    int failing = 0, saved = 0;
    for (int k = 0; k < 800; ++k) {
      const Vec3 a = random_point(*o, rng, 1.6), b = random_point(*o, rng, 1.6);
      const double ta = 0.2 * U(rng), tb = 0.2 * U(rng);
      SupportPlanes planes;
      for (int j = 0; j < 2; ++j) {
        const Projection f = o->project(a + U(rng) * (b - a));
        planes.add(f.point, f.normal);
      }
      const FreeBall ball = k % 2 ? tangent_ball(*o, o->project(a).point, 0.5 * o->bounds().diagonal(), 0.5 * tol) : FreeBall{};
      const SegmentClearance with = segment_clearance(*o, a, b, ta, tb, tol, ball, &planes);
      const SegmentClearance without = segment_clearance(*o, a, b, ta, tb, tol, ball);
      ASSERT_EQ(with.clear, without.clear) << name << " " << k;
      if (!with.clear) {
        EXPECT_EQ(with.distance, without.distance) << name << " " << k;
        EXPECT_EQ(with.point, without.point) << name << " " << k;
      }
      EXPECT_LE(with.evaluations, without.evaluations) << name << " " << k;
      failing += !with.clear;
      saved += without.evaluations - with.evaluations;
    }
    std::printf("%s: %d of 800 segments fail; planes saved %d queries\n", name.c_str(), failing, saved);
    EXPECT_GT(failing, 50) << name;
    EXPECT_GT(saved, 0) << name;
  }
}
