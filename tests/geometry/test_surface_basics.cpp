// Analytic surfaces: argument checks, exact derivatives, outward normals, pole limits,
// curvatures and reach against closed forms, lift and its domain.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/tessellate.hpp"
#include "test_surface_support.hpp"

namespace strata {
namespace {

using test::kPi;

TEST(SurfaceBasics, ConstructorsValidate) {
  EXPECT_THROW(Sphere(0), Error);
  EXPECT_THROW(Sphere(-1), Error);
  EXPECT_THROW(Sphere(std::numeric_limits<double>::infinity()), Error);
  EXPECT_THROW(Ellipsoid(1, 0, 1), Error);
  EXPECT_THROW(Ellipsoid(1, 1, std::nan("")), Error);
  EXPECT_THROW(Peanut(0.7, 1), Error);   // no concave waist above 2/3
  EXPECT_THROW(Peanut(0, 1), Error);
  EXPECT_THROW(Peanut(0.3, -1), Error);
  EXPECT_NO_THROW(Peanut(0.5, 2));
  try {
    Sphere(-2);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
}

TEST(SurfaceBasics, EggIsThePapersFormula) {
  const Egg egg;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-kPi / 2, kPi / 2), V(-kPi, kPi);
  for (int k = 0; k < 100; ++k) {
    const double u = U(rng), v = V(rng), r = (1 + u / kPi) * std::cos(u);
    EXPECT_LE((egg.evaluate(u, v) - Vec3(r * std::cos(v), r * std::sin(v), 1.5 * std::sin(u))).norm(), 1e-15);
  }
  EXPECT_EQ(egg.name(), "egg");
  const Box3 b = egg.bounds();
  EXPECT_NEAR(b.hi.z(), 1.5, 1e-15);
  EXPECT_NEAR(b.lo.z(), -1.5, 1e-15);
}

TEST(SurfaceBasics, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.4, 1.4), V(-kPi, kPi);
  const double h = 1e-5;
  for (const auto& s : test::all_shapes()) {
    for (int k = 0; k < 50; ++k) {
      const double u = U(rng), v = V(rng);
      const SurfaceDerivatives d = s->derivatives(u, v);
      EXPECT_LE((d.c - s->evaluate(u, v)).norm(), 1e-15);
      auto cu = [&](double a, double b) -> Vec3 { return (s->evaluate(a + h, b) - s->evaluate(a - h, b)) / (2 * h); };
      auto cv = [&](double a, double b) -> Vec3 { return (s->evaluate(a, b + h) - s->evaluate(a, b - h)) / (2 * h); };
      EXPECT_LE((d.c_u - cu(u, v)).norm(), 1e-9) << s->name();
      EXPECT_LE((d.c_v - cv(u, v)).norm(), 1e-9) << s->name();
      EXPECT_LE((d.c_uu - (cu(u + h, v) - cu(u - h, v)) / (2 * h)).norm(), 1e-5) << s->name();
      EXPECT_LE((d.c_uv - (cu(u, v + h) - cu(u, v - h)) / (2 * h)).norm(), 1e-5) << s->name();
      EXPECT_LE((d.c_vv - (cv(u, v + h) - cv(u, v - h)) / (2 * h)).norm(), 1e-5) << s->name();
    }
  }
}

// Generalised winding number of a closed triangle mesh around p (Van Oosterom-Strackee):
// an inside test that shares nothing with the surface's normals.
double winding(const TriangleMesh& m, const Vec3& p) {
  double total = 0;
  for (const auto& f : m.faces) {
    const Vec3 a = m.vertices[f[0]] - p, b = m.vertices[f[1]] - p, c = m.vertices[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * kPi);
}

TEST(SurfaceBasics, NormalsPointOutward) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1, 1), V(-kPi, kPi);
  for (const auto& s : test::all_shapes()) {
    const TriangleMesh mesh = tessellate(*s, 200, 400);
    const double eps = 0.02 * s->reach().inside;
    for (int k = 0; k < 40; ++k) {
      const double u = std::asin(U(rng)), v = V(rng);
      const SurfaceFrame f = s->frame(u, v);
      EXPECT_NEAR(f.n.norm(), 1, 1e-14);
      EXPECT_NEAR(f.n.dot(f.c_u), 0, 1e-13);
      EXPECT_NEAR(f.n.dot(f.c_v), 0, 1e-13);
      EXPECT_LT(f.n.dot(f.c_u.cross(f.c_v)), 0) << "c_u x c_v must point inward on a lat/long chart";
      EXPECT_NEAR(winding(mesh, f.c + eps * f.n), 0, 1e-3) << s->name();
      EXPECT_NEAR(winding(mesh, f.c - eps * f.n), 1, 1e-3) << s->name();
      // Moving along +n increases the distance to the surface and keeps p outside (z > 0).
      const Projection out = s->project(f.c + eps * f.n), in = s->project(f.c - eps * f.n);
      EXPECT_NEAR(out.coords.z, eps, 1e-12);
      EXPECT_NEAR(in.coords.z, -eps, 1e-12);
    }
  }
}

TEST(SurfaceBasics, PoleNormalIsTheLimit) {
  for (const auto& s : test::all_shapes()) {
    for (double sign : {-1.0, 1.0}) {
      for (double v : {0.0, 1.0, -2.5}) {
        const Vec3 at = s->frame(sign * kPi / 2, v).n;
        const Vec3 near = s->frame(sign * (kPi / 2 - 1e-7), v).n;
        EXPECT_LE((at - near).norm(), 1e-6) << s->name();
        EXPECT_LE((at - Vec3(0, 0, sign)).norm(), 1e-14) << s->name();  // all four are symmetric about z
      }
    }
  }
}

TEST(SurfaceBasics, CurvaturesAndReachMatchClosedForms) {
  const Sphere sphere(1.7);
  EXPECT_NEAR(sphere.curvatures(0.3, 0.2).k_max, 1 / 1.7, 1e-14);
  EXPECT_NEAR(sphere.curvatures(0.3, 0.2).k_min, 1 / 1.7, 1e-14);
  EXPECT_NEAR(sphere.reach().inside, 1.7, 1e-12);
  EXPECT_EQ(sphere.reach().outside, std::numeric_limits<double>::infinity());
  // Ellipsoid a <= b <= c: largest curvature c / a^2 at the ends of the long axis.
  const Ellipsoid ell(1, 2, 3);
  EXPECT_NEAR(ell.reach().inside, 1.0 / 3.0, 1e-11);
  EXPECT_NEAR(Ellipsoid(2, 0.5, 1).reach().inside, 0.25 / 2, 1e-11);
  EXPECT_EQ(ell.reach().outside, std::numeric_limits<double>::infinity());
  // Egg: near the south pole r = rho/2 + O(rho^2), z = -1.5 + 0.75 rho^2, so z = -1.5 + 3 r^2:
  // curvature 6 there, the largest on the (convex) egg.
  const Egg egg;
  EXPECT_NEAR(egg.reach().inside, 1.0 / 6.0, 1e-11);
  EXPECT_EQ(egg.reach().outside, std::numeric_limits<double>::infinity());
  // Peanut: concave meridian curvature 2 (1 - 1.5 w) / L^2 at the waist.
  const Peanut peanut(0.3, 1.0);
  EXPECT_NEAR(peanut.reach().outside, 1.0 / (2 * (1 - 0.45)), 1e-11);
  EXPECT_NEAR(peanut.curvatures(0, 0).k_min, -2 * (1 - 0.45), 1e-12);
  EXPECT_NEAR(peanut.curvatures(0, 0).k_max, 1 / 0.3, 1e-12);  // the parallel circle at the waist
  EXPECT_LT(peanut.reach().inside, 0.3);
  // A dense sample never exceeds the computed extremes.
  for (const auto& s : test::all_shapes()) {
    double kmax = 0, kneg = 0;
    for (int i = 1; i < 400; ++i)
      for (int j = 0; j < 64; ++j) {
        const PrincipalCurvatures k = s->curvatures(-kPi / 2 + kPi * i / 400, -kPi + 2 * kPi * j / 64);
        kmax = std::max(kmax, k.k_max);
        kneg = std::max(kneg, -k.k_min);
      }
    EXPECT_LE(kmax, 1 / s->reach().inside * (1 + 1e-12)) << s->name();
    if (std::isfinite(s->reach().outside)) {
      EXPECT_LE(kneg, 1 / s->reach().outside * (1 + 1e-12)) << s->name();
    } else {
      EXPECT_LE(kneg, 1e-12) << s->name();
    }
  }
}

TEST(SurfaceBasics, LiftAndDomain) {
  const Egg egg;
  const ChartDomain d = egg.domain();
  EXPECT_EQ(d.u_min, -kPi / 2);
  EXPECT_EQ(d.u_max, kPi / 2);
  EXPECT_EQ(d.v_min, -kPi);
  EXPECT_EQ(d.v_max, kPi);
  EXPECT_TRUE(d.v_periodic);
  EXPECT_TRUE(d.u_poles);
  EXPECT_TRUE(egg.has_chart());
  const Lifted l = egg.lift({0.4, 2.0, 0.3});
  const SurfaceFrame f = egg.frame(0.4, 2.0);
  EXPECT_LE((l.point - (f.c + 0.3 * f.n)).norm(), 1e-15);
  EXPECT_LE((l.surface_point - f.c).norm(), 0);
  EXPECT_EQ(l.face, -1);
  // Both modes are the same map; v is periodic; u outside the chart is an error.
  EXPECT_LE((egg.lift({0.4, 2.0 + 2 * kPi, 0.3}, ProjectionMode::smooth).point - l.point).norm(), 1e-14);
  EXPECT_THROW(egg.lift({1.6, 0, 0}), Error);
  EXPECT_THROW(egg.lift({0, std::nan(""), 0}), Error);
  EXPECT_EQ(egg.reach(ProjectionMode::smooth).inside, egg.reach().inside);
}

}  // namespace
}  // namespace strata
