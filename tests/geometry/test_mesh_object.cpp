// MeshObject: the meshed egg projects like the analytic egg to O(h^2); round trips on a
// radial-chart mesh in closest and smooth mode; meshes without chart still project.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/smooth_shell.hpp"
#include "strata/geometry/tessellate.hpp"
#include "test_mesh_chart_support.hpp"

namespace strata {
namespace {

using test_chart::kPi;
using test_chart::mesh_path;

struct EggErrors {
  double z = 0;      // |z_mesh - z_egg| for points off the surface
  double foot = 0;   // |foot_mesh - foot_egg| for points on the surface
  double uv = 0;     // (u, v) difference for points on the surface, |u| <= 1.2 (away from the poles)
};

EggErrors egg_errors(int n) {
  const Egg egg;
  const MeshObject mesh(tessellate(egg, n, 2 * n), "tessellated egg");
  EXPECT_EQ(mesh.chart_source(), ChartSource::texture);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(-1.2, 1.2), V(-kPi, kPi), Z(-0.1, 0.3);
  EggErrors e;
  for (int i = 0; i < 400; ++i) {
    const double u = U(rng), v = V(rng), z = Z(rng);
    const Projection a = egg.project(egg.lift({u, v, z}).point);
    const Projection m = mesh.project(egg.lift({u, v, z}).point);
    e.z = std::max(e.z, std::abs(m.coords.z - a.coords.z));
    const Vec3 on = egg.evaluate(u, v);
    const Projection a0 = egg.project(on), m0 = mesh.project(on);
    EXPECT_TRUE(m0.has_uv);
    e.foot = std::max(e.foot, (m0.point - a0.point).norm());
    e.uv = std::max({e.uv, std::abs(m0.coords.u - a0.coords.u),
                     test_chart::v_distance(egg.domain(), m0.coords.v, a0.coords.v)});
  }
  return e;
}

TEST(MeshObject, MeshedEggConvergesToTheAnalyticEggAtSecondOrder) {
  const EggErrors e16 = egg_errors(16), e32 = egg_errors(32), e64 = egg_errors(64);
  for (const auto& [n, e] : {std::pair{16, e16}, std::pair{32, e32}, std::pair{64, e64}})
    std::printf("meshed egg n=%d: max |dz| %.3g  max |d foot| %.3g  max |d(u, v)| %.3g\n", n, e.z, e.foot, e.uv);
  // Halving h divides a second-order error by about 4.
  for (const auto& [a, b] : {std::pair{e16, e32}, std::pair{e32, e64}}) {
    std::printf("ratios z %.2f foot %.2f uv %.2f\n", a.z / b.z, a.foot / b.foot, a.uv / b.uv);
    EXPECT_GT(a.z / b.z, 3.3);
    EXPECT_LT(a.z / b.z, 5);
    EXPECT_GT(a.foot / b.foot, 3.3);
    EXPECT_LT(a.foot / b.foot, 5);
    EXPECT_GT(a.uv / b.uv, 2.8);
    EXPECT_LT(a.uv / b.uv, 5);
  }
  EXPECT_LT(e64.z, 1e-3);
}

TEST(MeshObject, RadialChartMeshRoundTripsInClosestMode) {
  const MeshObject obj(mesh_path("ellipsoid.off"));
  ASSERT_TRUE(obj.has_chart()) << obj.no_chart_reason();
  EXPECT_EQ(obj.chart_source(), ChartSource::radial);
  EXPECT_NE(obj.name().find("ellipsoid.off"), std::string::npos);
  const double diag = obj.bounds().diagonal();
  const Reach reach = obj.reach();
  EXPECT_EQ(reach.inside, 0);  // a closed mesh has convex edges
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.4, 1.4), V(-kPi, kPi), Z(0, 0.2);
  double worst_uv = 0, worst_z = 0, worst_p = 0;
  for (int i = 0; i < 2000; ++i) {
    const double u = U(rng), v = V(rng);
    if (obj.chart()->locate(u, v).uv_distance > 0) continue;  // pole-cap gap: lift clamps there
    const double z = std::isinf(reach.outside) ? Z(rng) * diag : 0.0;  // convex mesh: any z > 0 inverts
    const Lifted l = obj.lift({u, v, z});
    const Projection p = obj.project(l.point);
    ASSERT_TRUE(p.has_uv);
    worst_uv = std::max({worst_uv, std::abs(p.coords.u - u), test_chart::v_distance(obj.domain(), p.coords.v, v)});
    worst_z = std::max(worst_z, std::abs(p.coords.z - z));
    // And the other way: lift(project(x)) == x when the foot point is inside a face.
    if (p.barycentric.minCoeff() > 1e-6) {
      const Lifted back = obj.lift(p.coords);
      worst_p = std::max(worst_p, (back.point - l.point).norm());
    }
  }
  EXPECT_LE(worst_uv, 1e-10);
  EXPECT_LE(worst_z, 1e-12 * diag);
  EXPECT_LE(worst_p, 1e-11 * diag);
}

TEST(MeshObject, SmoothModeRoundTripsInsideTheShell) {
  const MeshObject obj(mesh_path("blobby.off"));
  ASSERT_TRUE(obj.has_chart()) << obj.no_chart_reason();
  const Reach r = obj.reach(ProjectionMode::smooth);
  ASSERT_GT(r.outside, 0);
  EXPECT_EQ(r.inside, obj.smooth_shell().thickness());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.3, 1.3), V(-kPi, kPi), Z(-0.9, 0.9);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    const SurfaceCoords c{U(rng), V(rng), Z(rng) * r.outside};
    if (obj.chart()->locate(c.u, c.v).uv_distance > 0) continue;
    const Projection p = obj.project(obj.lift(c, ProjectionMode::smooth).point, ProjectionMode::smooth);
    worst = std::max({worst, std::abs(p.coords.u - c.u), test_chart::v_distance(obj.domain(), p.coords.v, c.v),
                      std::abs(p.coords.z - c.z)});
  }
  EXPECT_LE(worst, 1e-10);
}

TEST(MeshObject, MeshWithoutChartStillProjectsAndLiftSaysWhatToSupply) {
  for (const char* name : {"elephant.off", "knot1.off"}) {
    const MeshObject obj(mesh_path(name), MeshObjectOptions{ChartSource::none});
    EXPECT_FALSE(obj.has_chart());
    EXPECT_EQ(obj.chart_count(), 0);
    EXPECT_EQ(obj.chart(), nullptr);
    EXPECT_EQ(obj.atlas(), nullptr);
    EXPECT_NE(obj.name().find("no chart"), std::string::npos);
    // Closest projection works and equals the projector's exact closest point.
    std::mt19937 rng(9);
    const Box3 box = obj.bounds();
    std::uniform_real_distribution<double> X(0, 1);
    for (int i = 0; i < 50; ++i) {
      const Vec3 p = box.lo + (box.hi - box.lo).cwiseProduct(Vec3(X(rng), X(rng), X(rng)));
      const Projection q = obj.project(p);
      EXPECT_FALSE(q.has_uv);
      EXPECT_GE(q.face, 0);
      EXPECT_NEAR(std::abs(q.coords.z), (p - q.point).norm(), 1e-12 * box.diagonal());
      EXPECT_EQ(q.coords.z, obj.projector().closest(p).signed_distance);
    }
    const std::string expected = std::string(name) + ": the (u, v) chart was turned off (chart source none)";
    EXPECT_EQ(obj.no_chart_reason(), expected);
    for (ProjectionMode mode : {ProjectionMode::closest, ProjectionMode::smooth}) {
      try {
        obj.lift({0.1, 0.2, 0.0}, mode);
        FAIL() << "lift without chart";
      } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), expected);
      }
    }
    EXPECT_THROW(obj.domain(), Error);
    EXPECT_THROW(obj.project(box.center(), ProjectionMode::smooth), Error);
  }
}

TEST(MeshObject, GenusAndBordersGetAnAtlasThatProjectsAndLiftsBack) {
  // Genus 3, genus 1, three borders: no single chart exists, an atlas does.
  for (const char* name : {"elephant.off", "knot1.off", "head.off"}) {
    const MeshObject obj(mesh_path(name));
    ASSERT_TRUE(obj.has_chart()) << obj.no_chart_reason();
    EXPECT_EQ(obj.chart_source(), ChartSource::atlas);
    ASSERT_NE(obj.atlas(), nullptr);
    EXPECT_GT(obj.chart_count(), 1);
    EXPECT_EQ(obj.chart(), nullptr);
    EXPECT_NE(obj.name().find("atlas of"), std::string::npos) << obj.name();
    EXPECT_THROW(obj.lift({0.5, 0.5, 0, obj.chart_count()}), Error);
    // Surface points (seeded random face points) project to (chart, u, v, 0) and lift back to
    // themselves in both modes; the chart is the face's home chart.
    const TriangleMesh& mesh = obj.mesh();
    const double tol = 1e-9 * obj.bounds().diagonal();
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> face(0, static_cast<int>(mesh.faces.size()) - 1);
    for (int i = 0; i < 200; ++i) {
      const int f = face(rng);
      const Vec3 x = test_chart::point_on(mesh, f, test::random_barycentric(rng));
      const Projection q = obj.project(x);
      ASSERT_TRUE(q.has_uv);
      EXPECT_EQ(q.coords.chart, obj.atlas()->home_chart(q.face));
      EXPECT_NEAR(q.coords.z, 0, tol);
      for (ProjectionMode mode : {ProjectionMode::closest, ProjectionMode::smooth}) {
        const Lifted l = obj.lift({q.coords.u, q.coords.v, 0, q.coords.chart}, mode);
        EXPECT_LE((l.point - x).norm(), tol) << name << " face " << f;
      }
    }
  }
}

TEST(MeshObject, BatchAndCoherentProjectionEqualSingleProjection) {
  const MeshObject obj(mesh_path("blobby.off"));
  std::mt19937 rng(21);
  const Box3 box = obj.bounds();
  std::uniform_real_distribution<double> X(-0.2, 1.2);
  std::vector<Vec3> pts;
  for (int i = 0; i < 300; ++i) pts.push_back(box.lo + (box.hi - box.lo).cwiseProduct(Vec3(X(rng), X(rng), X(rng))));
  const std::vector<Projection> all = obj.project_all(pts);
  ASSERT_EQ(all.size(), pts.size());
  Projection prev = obj.project(pts[0]);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Projection one = obj.project(pts[i]);
    EXPECT_EQ(all[i].coords.z, one.coords.z);
    EXPECT_EQ(all[i].coords.u, one.coords.u);
    EXPECT_EQ(all[i].face, one.face);
    const Projection near = obj.project_near(pts[i], prev);
    EXPECT_NEAR(near.coords.z, one.coords.z, 1e-12 * box.diagonal());
    EXPECT_LE((near.point - one.point).norm(), 1e-12 * box.diagonal());
    prev = near;
  }
}

TEST(MeshObject, ScaleAndRecenterForTheHand) {
  const TriangleMesh raw = load_mesh(mesh_path("ellipsoid.off"));
  MeshObjectOptions o;
  o.recenter = true;
  o.scale = 0.05;
  const MeshObject plain(raw, "ellipsoid"), scaled(raw, "ellipsoid", o);
  EXPECT_LE(scaled.bounds().center().norm(), 1e-15);
  EXPECT_NEAR(scaled.bounds().diagonal(), 0.05 * plain.bounds().diagonal(), 1e-14);
  const Vec3 p(0.3, -0.2, 0.9);
  const Projection a = plain.project(p), b = scaled.project(o.scale * (p - scaled.offset()));
  EXPECT_NEAR(b.coords.z, o.scale * a.coords.z, 1e-14);
  EXPECT_NEAR(b.coords.u, a.coords.u, 1e-12);  // radial chart about the centroid: scale-invariant
  o.scale = -1;
  EXPECT_THROW(MeshObject(raw, "ellipsoid", o), Error);
}

TEST(MeshObject, ClosestModeReachIsConservative) {
  // Convex polyhedron: the face-normal lift inverts for every z > 0; the armadillo has reflex edges.
  TriangleMesh octahedron;
  octahedron.vertices = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  octahedron.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const Reach r = MeshObject(octahedron, "octahedron").reach();
  EXPECT_TRUE(std::isinf(r.outside));
  EXPECT_EQ(r.inside, 0);
  EXPECT_EQ(MeshObject(mesh_path("cow.off"), MeshObjectOptions{ChartSource::none}).reach().outside, 0);
}

TEST(MeshObject, ExplicitChartSourceThatCannotBeBuiltThrows) {
  MeshObjectOptions o;
  o.chart = ChartSource::radial;
  EXPECT_THROW(MeshObject(mesh_path("cow.off"), o), Error);
  o.chart = ChartSource::texture;
  EXPECT_THROW(MeshObject(mesh_path("ellipsoid.off"), o), Error);
}

TEST(MeshObject, ObjTextureCoordinatesBecomeTheChart) {
  // Write the tessellated egg as OBJ with its (u, v) as vt; reading it back must give a texture chart.
  const Egg egg;
  const TriangleMesh mesh = tessellate(egg, 10, 20);
  const std::string path = std::string(STRATA_BINARY_DIR) + "/test_mesh_object_egg.obj";
  {
    std::ofstream out(path);
    out.precision(17);
    for (const Vec3& p : mesh.vertices) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& t : mesh.corner_uv)
      for (const Vec2& uv : t) out << "vt " << uv.x() << " " << uv.y() << "\n";
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      out << "f " << mesh.faces[f][0] + 1 << "/" << 3 * f + 1 << " " << mesh.faces[f][1] + 1 << "/" << 3 * f + 2 << " "
          << mesh.faces[f][2] + 1 << "/" << 3 * f + 3 << "\n";
  }
  const MeshObject obj(path);
  ASSERT_TRUE(obj.has_chart()) << obj.no_chart_reason();
  EXPECT_EQ(obj.chart_source(), ChartSource::texture);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.2, 1.2), V(-3.1, 3.1);
  for (int i = 0; i < 200; ++i) {
    const double u = U(rng), v = V(rng);
    const Projection p = obj.project(obj.lift({u, v, 0}).point);
    EXPECT_NEAR(p.coords.u, u, 1e-10);
    EXPECT_NEAR(p.coords.v, v, 1e-10);
  }
}

TEST(MeshObject, OpenMeshes) {
  // mushroom.off is open with one border (a disk): it gets a disk parameterisation.
  const MeshObject mushroom(mesh_path("mushroom.off"));
  EXPECT_EQ(mushroom.chart_source(), ChartSource::parameterization) << mushroom.no_chart_reason();
  // head.off has three borders: no single chart, an atlas.
  const MeshObject head(mesh_path("head.off"));
  EXPECT_EQ(head.chart_source(), ChartSource::atlas);
  EXPECT_GT(head.chart_count(), 1);
}

}  // namespace
}  // namespace strata
