// Tessellation of analytic surfaces: closed oriented manifold, volume, and corner (u, v)
// that reproduce the vertices through c(u, v).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/tessellate.hpp"
#include "test_surface_support.hpp"

namespace strata {
namespace {

using test::kPi;

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& f : m.faces) v += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]])) / 6;
  return v;
}

// Volume of a surface of revolution z = h(u), radius r(u): pi * int r^2 h' du, by composite
// Simpson on the formula (independent of the mesh). For the ellipsoid: 4/3 pi abc.
double revolution_volume(const Surface& s) {
  const int n = 20000;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = -kPi / 2 + kPi * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double h = 1e-6;
    const Vec3 c = s.evaluate(u, 0);
    const double dz = (s.evaluate(u + h, 0).z() - s.evaluate(u - h, 0).z()) / (2 * h);
    sum += w * kPi * c.x() * c.x() * dz;
  }
  return sum * (kPi / n) / 3;
}

TEST(Tessellate, ClosedOrientedManifold) {
  for (const auto& s : test::all_shapes()) {
    const int nu = 16, nv = 24;
    const TriangleMesh m = tessellate(*s, nu, nv);
    EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(2 + (nu - 1) * nv));
    EXPECT_EQ(m.faces.size(), static_cast<std::size_t>(2 * nv * (nu - 1)));
    // Every directed edge once, and its reverse once: closed, manifold, consistently oriented.
    std::map<std::pair<int, int>, int> directed;
    for (const auto& f : m.faces)
      for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
    for (const auto& [e, count] : directed) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(directed.count({e.second, e.first}), 1u);
    }
    const long V = static_cast<long>(m.vertices.size()), F = static_cast<long>(m.faces.size());
    const long E = static_cast<long>(directed.size()) / 2;
    EXPECT_EQ(V - E + F, 2) << s->name();
    // Outward: each face normal agrees with the surface normal at its centroid's (u, v).
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& t = m.faces[f];
      const Vec3 fn = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      const Vec2 uv = (m.corner_uv[f][0] + m.corner_uv[f][1] + m.corner_uv[f][2]) / 3;
      EXPECT_GT(fn.dot(s->frame(uv.x(), uv.y()).n), 0) << s->name() << " face " << f;
    }
  }
}

TEST(Tessellate, VolumeConvergesToAnalytic) {
  const Ellipsoid ell(1, 2, 3);
  std::vector<std::pair<std::shared_ptr<Surface>, double>> cases = {
      {std::make_shared<Egg>(), 0}, {std::make_shared<Sphere>(1.3), 4.0 / 3 * kPi * 1.3 * 1.3 * 1.3},
      {std::make_shared<Ellipsoid>(1, 2, 3), 4.0 / 3 * kPi * 6}, {std::make_shared<Peanut>(), 0}};
  for (auto& [s, exact] : cases) {
    if (exact == 0) exact = revolution_volume(*s);
    const double e1 = std::abs(signed_volume(tessellate(*s, 32, 64)) - exact) / exact;
    const double e2 = std::abs(signed_volume(tessellate(*s, 64, 128)) - exact) / exact;
    EXPECT_GT(signed_volume(tessellate(*s, 8, 12)), 0) << s->name();
    EXPECT_LT(e2, 2e-3) << s->name();
    EXPECT_GT(e1 / e2, 3.5) << s->name() << ": O(h^2) convergence expected";
  }
}

TEST(Tessellate, CornerUvReproduceVertices) {
  for (const auto& s : test::all_shapes()) {
    const int nu = 12, nv = 20;
    const TriangleMesh m = tessellate(*s, nu, nv);
    ASSERT_TRUE(m.has_uv());
    ASSERT_TRUE(m.uv_domain.has_value());
    EXPECT_EQ(m.uv_domain->v_periodic, true);
    EXPECT_EQ(m.uv_domain->u_min, -kPi / 2);
    ASSERT_EQ(m.corner_uv.size(), m.faces.size());
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& uv = m.corner_uv[f];
      double area = 0;
      for (int k = 0; k < 3; ++k) {
        const Vec2 a = uv[k], b = uv[(k + 1) % 3];
        area += a.x() * b.y() - b.x() * a.y();
        EXPECT_LE((s->evaluate(a.x(), a.y()) - m.vertices[m.faces[f][k]]).norm(), 1e-15) << s->name();
        EXPECT_GE(a.y(), -kPi);
        EXPECT_LE(a.y(), kPi);
        // Unwrapped seam: no corner jumps across the face by more than one sector.
        EXPECT_LE(std::abs(a.y() - b.y()), 2 * kPi / nv + 1e-12);
      }
      EXPECT_LT(area, 0);  // c_v x c_u outward means clockwise in the (u, v) plane, for every face
      // At a pole corner, v is the mean of the other two corners.
      for (int k = 0; k < 3; ++k)
        if (std::abs(uv[k].x()) == kPi / 2)
          EXPECT_NEAR(uv[k].y(), 0.5 * (uv[(k + 1) % 3].y() + uv[(k + 2) % 3].y()), 1e-15);
    }
  }
}

TEST(Tessellate, RejectsTooFewDivisions) {
  const Egg egg;
  EXPECT_THROW(tessellate(egg, 1, 8), Error);
  EXPECT_THROW(tessellate(egg, 4, 2), Error);
}

}  // namespace
}  // namespace strata
