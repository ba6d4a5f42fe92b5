// Global projection onto the analytic surfaces: optimality against brute force, round trips
// within the reach, tightness of the reach, seam, poles, ties, coherent projection.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "test_surface_support.hpp"

namespace strata {
namespace {

using test::kPi;

double scale_of(const Surface& s) { return s.bounds().diagonal(); }

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// Random points near the surface (both sides), inside, around it and far away.
std::vector<Vec3> query_points(const Surface& s, std::mt19937& rng, int n_each) {
  std::uniform_real_distribution<double> U(-1, 1), V(-kPi, kPi), W(0, 1);
  const Box3 b = s.bounds();
  const double L = b.diagonal();
  const Reach r = s.reach();
  std::vector<Vec3> out;
  for (int k = 0; k < n_each; ++k) {
    const double u = std::asin(U(rng)), v = V(rng);
    const SurfaceFrame f = s.frame(u, v);
    out.push_back(f.c + 0.1 * L * U(rng) * f.n);                                    // near
    out.push_back(f.c - (1 + 2 * W(rng)) * r.inside * f.n);                         // deep: beyond the reach
    out.push_back(f.c - 0.99 * r.inside * W(rng) * f.n);                            // inside, up to the reach
    out.push_back(b.center() + 0.5 * (b.hi - b.lo).cwiseProduct(Vec3(U(rng), U(rng), U(rng))));  // in the box
    out.push_back(b.center() + 2 * L * Vec3(U(rng), U(rng), U(rng)));                // around
    out.push_back(100 * L * Vec3(U(rng), U(rng), U(rng)).normalized());             // far
    // Near the medial axis, where two far-apart foot points are almost equally close and the
    // first Newton run is often on the wrong side: interior points close to the mirror planes
    // x = 0 and y = 0, and outside points close to the plane z = 0 (the peanut's waist).
    const Vec3 q = b.center() + 0.45 * (b.hi - b.lo).cwiseProduct(Vec3(U(rng), U(rng), U(rng)));
    out.push_back(Vec3(1e-3 * U(rng), q.y(), q.z()));
    out.push_back(Vec3(q.x(), 1e-3 * U(rng), q.z()));
    const double R = (b.hi.x() - b.lo.x()) * (0.5 + W(rng)), phi = V(rng);
    out.push_back(Vec3(R * std::cos(phi), R * std::sin(phi), 1e-3 * U(rng)));
  }
  return out;
}

class SurfaceProjectTest : public ::testing::TestWithParam<int> {
 protected:
  std::shared_ptr<Surface> shape() const { return test::all_shapes()[GetParam()]; }
};

TEST_P(SurfaceProjectTest, DistanceEqualsBruteForce) {
  const auto s = shape();
  const test::BruteForce brute(*s);
  std::mt19937 rng(1234 + GetParam());
  const double L = scale_of(*s);
  double worst = 0;
  for (const Vec3& p : query_points(*s, rng, 40)) {
    const Projection pr = s->project(p);
    const double ref = brute.distance(p);
    const double err = std::abs(std::abs(pr.coords.z) - ref) / (ref + 1e-6 * L);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-9) << s->name() << " p = " << p.transpose() << " z = " << pr.coords.z << " ref = " << ref;
    // The reported foot point is c(u, v), at distance |z| with p = c + z n.
    EXPECT_LE((s->evaluate(pr.coords.u, pr.coords.v) - pr.point).norm(), 1e-14 * L);
    EXPECT_NEAR((p - pr.point).norm(), std::abs(pr.coords.z), 1e-14 * (L + ref));
    EXPECT_LE((pr.point + pr.coords.z * pr.normal - p).norm(), 1e-9 * (L + ref));
    EXPECT_EQ(pr.face, -1);
    EXPECT_TRUE(pr.has_uv);
  }
  RecordProperty("worst_relative_distance_error", sci(worst));
}

TEST_P(SurfaceProjectTest, RoundTripWithinReach) {
  const auto s = shape();
  const Reach r = s->reach();
  const double L = scale_of(*s);
  const double z_out = std::isfinite(r.outside) ? 0.99 * r.outside : 5 * L;
  std::mt19937 rng(99 + GetParam());
  std::uniform_real_distribution<double> U(-1, 1), V(-kPi, kPi), Z(-0.99 * r.inside, z_out);
  double worst_uv = 0, worst_z = 0;
  for (int k = 0; k < 3000; ++k) {
    const double u = std::asin(U(rng)), v = V(rng);
    double z = Z(rng);
    if (k % 10 == 0) z = 0.99 * -r.inside;  // right at the edge of the guarantee
    if (k % 10 == 1) z = z_out;
    const Lifted lifted = s->lift({u, v, z});
    const Projection pr = s->project(lifted.point);
    ASSERT_NEAR(pr.coords.u, u, 1e-10) << s->name() << " (u, v, z) = " << u << ", " << v << ", " << z;
    ASSERT_NEAR(pr.coords.z, z, 1e-10) << s->name() << " (u, v, z) = " << u << ", " << v << ", " << z;
    if (std::cos(u) > 1e-5) ASSERT_LE(test::angle_diff(pr.coords.v, v), 1e-10) << s->name() << " v = " << v;
    EXPECT_EQ(pr.ties, 1);
    worst_uv = std::max({worst_uv, std::abs(pr.coords.u - u), test::angle_diff(pr.coords.v, v)});
    worst_z = std::max(worst_z, std::abs(pr.coords.z - z));
  }
  RecordProperty("worst_uv_error", sci(worst_uv));
  RecordProperty("worst_z_error", sci(worst_z));
}

std::string shape_name(const ::testing::TestParamInfo<int>& info) {
  static const char* const names[] = {"Egg", "Sphere", "Ellipsoid", "Peanut"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(AllShapes, SurfaceProjectTest, ::testing::Values(0, 1, 2, 3), shape_name);

// The reach is tight, checked against brute force (independent of the reach certificate the
// search uses): at 0.99 reach the lifted point's foot is still the closest point; at 1.2 reach,
// where the curvature is largest, a closer point exists and the round trip breaks.
TEST(SurfaceReach, TightAgainstBruteForce) {
  struct Case {
    std::shared_ptr<Surface> s;
    double u, v;
    bool inside;
  };
  const std::vector<Case> cases = {
      {std::make_shared<Egg>(), -kPi / 2 + 1e-3, 0.3, true},            // curvature 6 at the south pole
      {std::make_shared<Sphere>(1.3), 0.4, 0.1, true},                  // everywhere
      {std::make_shared<Ellipsoid>(1.0, 2.0, 3.0), kPi / 2 - 1e-3, 0.2, true},  // ends of the long axis
      {std::make_shared<Peanut>(), 0.0, 1.0, false},                   // the concave waist
  };
  for (const Case& c : cases) {
    const test::BruteForce brute(*c.s);
    const double reach = c.inside ? c.s->reach().inside : c.s->reach().outside;
    const double sign = c.inside ? -1 : 1;
    const Vec3 ok = c.s->lift({c.u, c.v, sign * 0.99 * reach}).point;
    EXPECT_NEAR(brute.distance(ok), 0.99 * reach, 1e-10) << c.s->name();
    const Projection back = c.s->project(ok);
    EXPECT_NEAR(back.coords.u, c.u, 1e-10) << c.s->name();
    const Vec3 beyond = c.s->lift({c.u, c.v, sign * 1.2 * reach}).point;
    EXPECT_LT(brute.distance(beyond), 1.2 * reach - 1e-6 * reach) << c.s->name();
    const Projection far = c.s->project(beyond);
    EXPECT_GT(std::abs(far.coords.u - c.u) + test::angle_diff(far.coords.v, c.v), 1e-6) << c.s->name();
    EXPECT_NEAR(std::abs(far.coords.z), brute.distance(beyond), 1e-10) << c.s->name();
  }
}

TEST(SurfaceProject, SeamGivesVInHalfOpenRange) {
  const Egg egg;
  // Exactly on the seam (y = 0, x < 0): v = pi, never -pi.
  const Projection a = egg.project(Vec3(-2, 0, 0.3));
  EXPECT_NEAR(a.coords.v, kPi, 1e-12);
  EXPECT_GT(a.coords.v, 0);
  // Both sides of the seam, and values of v outside (-pi, pi] given to lift.
  for (double v : {kPi - 1e-9, -kPi + 1e-9, kPi, 3 * kPi - 0.2, -kPi - 0.2}) {
    const Projection pr = egg.project(egg.lift({0.2, v, 0.1}).point);
    EXPECT_LE(test::angle_diff(pr.coords.v, v), 1e-10) << v;
    EXPECT_GT(pr.coords.v, -kPi);
    EXPECT_LE(pr.coords.v, kPi);
    EXPECT_NEAR(pr.coords.u, 0.2, 1e-10);
  }
}

TEST(SurfaceProject, Poles) {
  const Egg egg;
  // On the axis outside and just inside: the pole itself, v = 0 by convention.
  Projection pr = egg.project(Vec3(0, 0, 2));
  EXPECT_DOUBLE_EQ(pr.coords.u, kPi / 2);
  EXPECT_EQ(pr.coords.v, 0);
  EXPECT_NEAR(pr.coords.z, 0.5, 1e-14);
  EXPECT_EQ(pr.ties, 1);
  EXPECT_NEAR((pr.normal - Vec3(0, 0, 1)).norm(), 0, 1e-14);
  pr = egg.project(Vec3(0, 0, -1.45));
  EXPECT_DOUBLE_EQ(pr.coords.u, -kPi / 2);
  EXPECT_EQ(pr.coords.v, 0);
  EXPECT_NEAR(pr.coords.z, -0.05, 1e-14);
  EXPECT_NEAR((pr.normal - Vec3(0, 0, -1)).norm(), 0, 1e-14);
  // Lift at a pole ignores v.
  EXPECT_NEAR((egg.lift({kPi / 2, 1.234, 0.25}).point - Vec3(0, 0, 1.75)).norm(), 0, 1e-14);
  // Near the poles: u and the foot point round-trip; v as far as it is defined.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> V(-kPi, kPi);
  for (const auto& s : test::all_shapes()) {
    for (double rho : {1e-3, 1e-5, 1e-7}) {
      for (double sign : {-1.0, 1.0}) {
        const double u = sign * (kPi / 2 - rho), v = V(rng), z = 0.5 * s->reach().inside;
        for (double zz : {z, -z}) {
          const Lifted l = s->lift({u, v, zz});
          const Projection q = s->project(l.point);
          EXPECT_NEAR(q.coords.u, u, 1e-10) << s->name() << " rho " << rho;
          EXPECT_NEAR(q.coords.z, zz, 1e-10) << s->name() << " rho " << rho;
          EXPECT_LE((q.point - l.surface_point).norm(), 1e-12) << s->name() << " rho " << rho;
          EXPECT_LE(test::angle_diff(q.coords.v, v), 1e-15 / rho) << s->name() << " rho " << rho;
        }
      }
    }
  }
}

TEST(SurfaceProject, TiesAreReportedDeterministically) {
  // Sphere centre: every point is closest; the rule gives the south pole, v = 0.
  const Sphere sphere(1.5);
  Projection pr = sphere.project(Vec3::Zero());
  EXPECT_EQ(pr.ties, kTiesContinuum);
  EXPECT_DOUBLE_EQ(pr.coords.u, -kPi / 2);
  EXPECT_EQ(pr.coords.v, 0);
  EXPECT_NEAR(pr.coords.z, -1.5, 1e-14);

  // Egg on its axis, deeper than the poles' focal points: a ring, reported with v = 0.
  const Egg egg;
  const test::BruteForce egg_brute(egg);
  for (double zc : {0.0, 0.4, -0.6}) {
    const Vec3 p(0, 0, zc);
    pr = egg.project(p);
    EXPECT_EQ(pr.ties, kTiesContinuum) << zc;
    EXPECT_EQ(pr.coords.v, 0) << zc;
    EXPECT_NEAR(std::abs(pr.coords.z), egg_brute.distance(p), 1e-9) << zc;
    const Projection again = egg.project(p);
    EXPECT_EQ(again.coords.u, pr.coords.u);
    EXPECT_EQ(again.coords.v, pr.coords.v);
  }

  // Ellipsoid centre: two closest points (+-a, 0, 0); the smallest (u, v) is (0, 0).
  const Ellipsoid ell(1, 2, 3);
  pr = ell.project(Vec3::Zero());
  EXPECT_EQ(pr.ties, 2);
  EXPECT_NEAR(pr.coords.u, 0, 1e-12);
  EXPECT_NEAR(pr.coords.v, 0, 1e-12);
  EXPECT_NEAR(pr.coords.z, -1, 1e-14);
  // On the ellipsoid's long axis, deep inside: two mirror foot points in the x-z plane.
  const test::BruteForce ell_brute(ell);
  pr = ell.project(Vec3(0, 0, 1));
  EXPECT_EQ(pr.ties, 2);
  EXPECT_NEAR(std::abs(pr.coords.z), ell_brute.distance(Vec3(0, 0, 1)), 1e-9);
  EXPECT_NEAR(pr.coords.v, 0, 1e-10);  // (u, 0) beats its mirror (u, pi)

  // Peanut: centre sees the waist ring; outside the waist beyond its focal point, two
  // mirror foot points on the lobes, and the one with smaller u (the lower lobe) wins.
  const Peanut peanut;
  pr = peanut.project(Vec3::Zero());
  EXPECT_EQ(pr.ties, kTiesContinuum);
  EXPECT_EQ(pr.coords.v, 0);
  EXPECT_NEAR(pr.coords.u, 0, 1e-10);
  EXPECT_NEAR(pr.coords.z, -peanut.waist(), 1e-14);
  const Vec3 q(peanut.waist() + 1.5 * peanut.reach().outside, 0, 0);
  pr = peanut.project(q);
  EXPECT_EQ(pr.ties, 2);
  EXPECT_LT(pr.coords.u, 0);
  const test::BruteForce pea_brute(peanut);
  EXPECT_NEAR(std::abs(pr.coords.z), pea_brute.distance(q), 1e-9);
  const Projection mirrored = peanut.project(Vec3(q.x(), q.y(), 1e-6));
  EXPECT_GT(mirrored.coords.u, 0);  // an off-plane point picks its own lobe
  EXPECT_EQ(mirrored.ties, 1);
}

TEST(SurfaceProject, NearFollowsTrajectoriesAndMatchesGlobal) {
  for (const auto& s : test::all_shapes()) {
    std::mt19937 rng(5);
    std::normal_distribution<double> N(0, 1);
    const double L = scale_of(*s);
    Vec3 p = s->lift({0.3, 0.5, 0.05 * L}).point;
    Projection prev = s->project(p);
    for (int k = 0; k < 2000; ++k) {
      p += 0.01 * L * Vec3(N(rng), N(rng), N(rng));
      if (p.norm() > 2 * L) p *= 0.5;
      const Projection near = s->project_near(p, prev);
      const Projection global = s->project(p);
      ASSERT_NEAR(near.coords.z, global.coords.z, 1e-12 * L) << s->name() << " step " << k;
      ASSERT_NEAR(near.coords.u, global.coords.u, 1e-9) << s->name() << " step " << k;
      if (std::cos(global.coords.u) > 1e-5)
        ASSERT_LE(test::angle_diff(near.coords.v, global.coords.v), 1e-9) << s->name() << " step " << k;
      prev = near;
    }
    // A stale or empty previous result still gives the global answer.
    const Projection cold = s->project_near(Vec3(0.1, 0.2, 0.3), Projection{});
    EXPECT_NEAR(cold.coords.z, s->project(Vec3(0.1, 0.2, 0.3)).coords.z, 1e-14);
  }
}

TEST(SurfaceProject, RejectsNonFinitePoints) {
  const Egg egg;
  EXPECT_THROW(egg.project(Vec3(std::nan(""), 0, 0)), Error);
  EXPECT_THROW(egg.project_near(Vec3(0, std::numeric_limits<double>::infinity(), 0), Projection{}), Error);
}

}  // namespace
}  // namespace strata
