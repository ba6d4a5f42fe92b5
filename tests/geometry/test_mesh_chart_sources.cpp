// Chart sources on real meshes of CGAL's data set: radial charts of star-shaped meshes,
// disk parameterisations of genus-0 non-star-shaped meshes, and no chart (with the message
// that says what to supply) for the others.
#include <gtest/gtest.h>

#include <cstdio>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/tessellate.hpp"
#include "test_mesh_chart_support.hpp"

namespace strata {
namespace {

using test_chart::kPi;
using test_chart::mesh_path;

void expect_round_trips(const TriangleMesh& mesh, const MeshChart& chart, int samples, unsigned seed,
                        double tol_uv = 1e-12) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> F(0, static_cast<int>(mesh.faces.size()) - 1);
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    const int f = F(rng);
    const Vec3 b = test_chart::random_barycentric(rng);
    const Vec2 uv = chart.uv(f, b);
    const ChartLocation loc = chart.locate(uv.x(), uv.y());
    ASSERT_EQ(loc.uv_distance, 0);
    const Vec2 back = chart.uv(loc.face, loc.barycentric);
    worst = std::max({worst, std::abs(back.x() - uv.x()), test_chart::v_distance(chart.domain(), back.y(), uv.y())});
  }
  EXPECT_LE(worst, tol_uv);
}

// blobby (4050 triangles) and ellipsoid (320) are star-shaped from their volume centroids.
class RadialChart : public ::testing::TestWithParam<const char*> {};

TEST_P(RadialChart, IsBijectiveRoundTripsAndUsesTheVertexDirections) {
  const TriangleMesh mesh = load_mesh(mesh_path(GetParam()));
  const MeshReport report = validate_mesh(mesh);
  const ChartAttempt a = radial_chart(mesh, report);
  ASSERT_TRUE(a.ok) << a.reason;
  const MeshChart chart(a.corner_uv, a.domain, GetParam());
  EXPECT_TRUE(chart.domain().v_periodic);
  EXPECT_DOUBLE_EQ(chart.domain().u_max, kPi / 2);
  EXPECT_LE((a.centre - volume_centroid(mesh)).norm(), 0);
  expect_round_trips(mesh, chart, 4000, 3);

  // Every corner off the pole line is the latitude/longitude of its vertex's direction.
  int checked = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec2 uv = chart.corner_uv()[f][k];
      if (std::abs(uv.x()) == kPi / 2) continue;
      const Vec3 d = mesh.vertices[mesh.faces[f][k]] - a.centre;
      // sin and cos of the latitude against the direction (asin alone is ill-conditioned at the poles).
      EXPECT_NEAR(std::sin(uv.x()), d.z() / d.norm(), 1e-12);
      EXPECT_NEAR(std::cos(uv.x()), std::hypot(d.x(), d.y()) / d.norm(), 1e-12);
      EXPECT_LE(test_chart::v_distance(chart.domain(), uv.y(), std::atan2(d.y(), d.x())), 1e-12);
      ++checked;
    }
  EXPECT_GT(checked, static_cast<int>(3 * mesh.faces.size()) - 12);  // only pole faces move a corner
  // The gaps are confined to the two pole caps: most of the domain is covered.
  EXPECT_GT(chart.covered_area() / (2 * kPi * kPi), 0.9);
  EXPECT_LE(chart.covered_area(), 2 * kPi * kPi * (1 + 1e-12));
}

INSTANTIATE_TEST_SUITE_P(StarShapedCgalMeshes, RadialChart, ::testing::Values("blobby.off", "ellipsoid.off"));

// Spherical charts: genus-0 meshes that are not star-shaped (bunny00's ears, fandisk's CAD
// part, armadillo's limbs) get a latitude/longitude chart of a spherical embedding.
class SphericalChart : public ::testing::TestWithParam<const char*> {};

TEST_P(SphericalChart, IsBijectiveRoundTripsAndCoversTheSphere) {
  const TriangleMesh mesh = load_mesh(mesh_path(GetParam()));
  const MeshReport report = validate_mesh(mesh);
  ASSERT_FALSE(radial_chart(mesh, report).ok) << "not a case for a spherical chart: it is star-shaped";
  const ChartAttempt a = spherical_chart(mesh, report);
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_TRUE(a.chart.has_value());
  const MeshChart chart(a.corner_uv, a.domain, GetParam());  // checks bijectivity again, independently of the attempt
  EXPECT_TRUE(chart.domain().v_periodic);
  EXPECT_TRUE(chart.domain().u_poles);
  expect_round_trips(mesh, chart, 4000, 5);
  // Covered: a grid of (u, v) away from the pole caps (|latitude| < 80 deg) lands inside some uv
  // triangle, and lifting it gives a point of that face.
  int inside = 0, total = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 80; ++j) {
      const double u = (-80 + 160 * (i + 0.5) / 40) * kPi / 180, v = -kPi + 2 * kPi * (j + 0.5) / 80;
      ++total;
      if (chart.locate(u, v).uv_distance == 0) ++inside;
    }
  std::printf("[spherical] %-14s grid points inside the chart: %d of %d\n", GetParam(), inside, total);
  EXPECT_EQ(inside, total);
}

INSTANTIATE_TEST_SUITE_P(GenusZeroCgalMeshes, SphericalChart, ::testing::Values("bunny00.off", "fandisk.off", "armadillo.off"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(SphericalChart, RefusesWhatItCannotMapWithAReason) {
  // Open (mushroom), genus 3 (elephant): refused up front; cow: its legs squeeze the mean-value
  // map below double precision, reported as such.
  for (const auto& [name, expect] : {std::pair{"mushroom.off", "closed"}, std::pair{"elephant.off", "genus 0"},
                                     std::pair{"cow.off", "folds"}}) {
    const TriangleMesh mesh = load_mesh(mesh_path(name));
    const ChartAttempt a = spherical_chart(mesh, validate_mesh(mesh));
    EXPECT_FALSE(a.ok) << name;
    EXPECT_NE(a.reason.find(expect), std::string::npos) << name << ": " << a.reason;
  }
  const TriangleMesh cow = load_mesh(mesh_path("cow.off"));
  try {
    choose_chart(cow, validate_mesh(cow), ChartSource::spherical, "cow.off");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no spherical (u, v) chart"), std::string::npos) << e.what();
  }
}

TEST(RadialChart, RefusesMeshesThatAreNotStarShaped) {
  const TriangleMesh cow = load_mesh(mesh_path("cow.off"));
  const ChartAttempt a = radial_chart(cow, validate_mesh(cow));
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("not star-shaped from its volume centroid"), std::string::npos) << a.reason;

  const TriangleMesh mushroom = load_mesh(mesh_path("mushroom.off"));
  const ChartAttempt b = radial_chart(mushroom, validate_mesh(mushroom));
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.reason.find("open"), std::string::npos) << b.reason;
}

TEST(RadialChart, RayCastingCatchesWhatThePlaneTestCannot) {
  // Two nested outward spheres: every face plane has the centre on its inner side, but each ray
  // from the centre crosses the surface twice, so the radial map covers the sphere twice.
  TriangleMesh a = tessellate(Sphere(1), 8, 16);
  const TriangleMesh b = tessellate(Sphere(2), 8, 16);
  const int offset = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  a.corner_uv.clear();
  a.uv_domain.reset();
  const ChartAttempt r = radial_chart(a, validate_mesh(a));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("crosses the surface 2 times"), std::string::npos) << r.reason;
}

TEST(RadialChart, TessellatedSurfaceWithoutUvGetsRadialCoordinatesOfItsVertices) {
  // A sphere about the origin: the radial chart must reproduce the sphere's own (u, v) at the vertices.
  const Sphere sphere(2);
  TriangleMesh mesh = tessellate(sphere, 10, 20);
  const auto own = mesh.corner_uv;
  mesh.corner_uv.clear();
  mesh.uv_domain.reset();
  const ChartAttempt a = radial_chart(mesh, validate_mesh(mesh));
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_LE(a.centre.norm(), 1e-12);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (std::abs(own[f][k].x()) < kPi / 2 - 1e-9) {
        EXPECT_NEAR(a.corner_uv[f][k].x(), own[f][k].x(), 1e-9);
        EXPECT_NEAR(std::remainder(a.corner_uv[f][k].y() - own[f][k].y(), 2 * kPi), 0, 1e-9);
      }
  EXPECT_NO_THROW(MeshChart(a.corner_uv, a.domain, "sphere"));
}

TEST(ParameterizationChart, ArmadilloIsGenusZeroNotStarShapedAndGetsABijectiveDiskChart) {
  const TriangleMesh mesh = load_mesh(mesh_path("armadillo.off"));
  const MeshReport report = validate_mesh(mesh);
  ASSERT_TRUE(report.closed());
  ASSERT_EQ(report.genus, 0);
  EXPECT_FALSE(radial_chart(mesh, report).ok);
  const ChartChoice choice = choose_chart(mesh, report, ChartSource::automatic, "armadillo.off");
  ASSERT_TRUE(choice.chart.has_value()) << choice.reason;
  EXPECT_EQ(choice.source, ChartSource::parameterization);
  const MeshChart& chart = *choice.chart;
  EXPECT_TRUE(MeshChart::check(chart.corner_uv(), chart.domain()).ok());
  EXPECT_FALSE(chart.domain().v_periodic);
  EXPECT_EQ(chart.domain().u_min, 0);
  EXPECT_EQ(chart.domain().u_max, 1);
  // Circle border: every corner in the disk of radius 1/2 about (1/2, 1/2), the disk nearly covered.
  double r_max = 0;
  for (const auto& t : chart.corner_uv())
    for (const Vec2& p : t) r_max = std::max(r_max, (p - Vec2(0.5, 0.5)).norm());
  EXPECT_LE(r_max, 0.5 + 1e-12);
  EXPECT_GT(chart.covered_area(), 0.999 * kPi / 4);
  EXPECT_LE(chart.covered_area(), kPi / 4);
  expect_round_trips(mesh, chart, 4000, 5);
}

TEST(ChooseChart, AutomaticOrderAndMessages) {
  // Tessellated egg: its own texture coordinates.
  const TriangleMesh egg = tessellate(Egg(), 8, 16);
  EXPECT_EQ(choose_chart(egg, validate_mesh(egg), ChartSource::automatic, "egg").source, ChartSource::texture);
  TriangleMesh bare = egg;
  bare.corner_uv.clear();
  bare.uv_domain.reset();
  EXPECT_EQ(choose_chart(bare, validate_mesh(bare), ChartSource::automatic, "egg").source, ChartSource::radial);
  EXPECT_THROW(choose_chart(bare, validate_mesh(bare), ChartSource::texture, "egg"), Error);

  const TriangleMesh elephant = load_mesh(mesh_path("elephant.off"));
  const MeshReport er = validate_mesh(elephant);
  // Genus 3: no single chart, so automatic falls through to an atlas of several.
  const ChartChoice many = choose_chart(elephant, er, ChartSource::automatic, "elephant.off");
  EXPECT_FALSE(many.chart.has_value());
  ASSERT_TRUE(many.atlas);
  EXPECT_EQ(many.source, ChartSource::atlas);
  EXPECT_GT(many.atlas->size(), 1);
  try {
    choose_chart(elephant, er, ChartSource::parameterization, "elephant.off");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("genus 3"), std::string::npos) << e.what();
  }
  // An explicit atlas on a genus-0 mesh that would get a disk map automatically.
  const ChartChoice egg_atlas = choose_chart(bare, validate_mesh(bare), ChartSource::atlas, "egg");
  EXPECT_EQ(egg_atlas.source, ChartSource::atlas);
  ASSERT_TRUE(egg_atlas.atlas);
  EXPECT_FALSE(egg_atlas.chart.has_value());

  EXPECT_FALSE(choose_chart(egg, validate_mesh(egg), ChartSource::none, "egg").chart.has_value());
}

}  // namespace
}  // namespace strata
