// MeshChart: round trips uv(locate(u, v)) == (u, v), locate against brute force, the
// bijectivity check, on the tessellated egg (the surface's own chart) and on hand-made cases.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/tessellate.hpp"
#include "test_mesh_chart_support.hpp"
#include "../../geometry/src/charts/disk_maps.hpp"  // detail::ChartOrNone (the atlas's check)

namespace strata {
namespace {

using test_chart::kPi;
using Tri = std::array<Vec2, 3>;

// uv -> locate -> uv and the 3-D point, for random face points.
void expect_face_round_trips(const TriangleMesh& mesh, const MeshChart& chart, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> F(0, static_cast<int>(mesh.faces.size()) - 1);
  double worst_uv = 0, worst_x = 0;
  for (int i = 0; i < samples; ++i) {
    const int f = F(rng);
    const Vec3 b = test_chart::random_barycentric(rng);
    const Vec2 uv = chart.uv(f, b);
    const ChartLocation loc = chart.locate(uv.x(), uv.y());
    ASSERT_GE(loc.face, 0);
    EXPECT_EQ(loc.uv_distance, 0) << "face " << f;
    const Vec2 back = chart.uv(loc.face, loc.barycentric);
    worst_uv = std::max({worst_uv, std::abs(back.x() - uv.x()), test_chart::v_distance(chart.domain(), back.y(), uv.y())});
    worst_x = std::max(worst_x, (test_chart::point_on(mesh, loc.face, loc.barycentric) - test_chart::point_on(mesh, f, b)).norm());
  }
  EXPECT_LE(worst_uv, 1e-12);
  EXPECT_LE(worst_x, 1e-9);  // same point in space: the chart is continuous across the edges it keeps
}

TEST(MeshChart, TessellatedEggCarriesThePapersChartAndRoundTrips) {
  const Egg egg;
  const TriangleMesh mesh = tessellate(egg, 24, 48);
  const MeshChart chart(mesh, "tessellated egg");
  EXPECT_EQ(chart.faces(), mesh.faces.size());
  EXPECT_TRUE(chart.domain().v_periodic);
  EXPECT_TRUE(chart.domain().u_poles);
  expect_face_round_trips(mesh, chart, 5000, 7);
  // The corners are the egg's own (u, v): c(u, v) reproduces the vertices.
  for (std::size_t f = 0; f < mesh.faces.size(); f += 7)
    for (int k = 0; k < 3; ++k) {
      const Vec2 uv = chart.corner_uv()[f][k];
      if (std::abs(uv.x()) < kPi / 2) EXPECT_LE((egg.evaluate(uv.x(), uv.y()) - mesh.vertices[mesh.faces[f][k]]).norm(), 1e-12);
    }
}

TEST(MeshChart, LocateAgreesWithBruteForceEverywhereInTheDomain) {
  const TriangleMesh mesh = tessellate(Egg(), 8, 16);
  const MeshChart chart(mesh, "egg");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-kPi / 2, kPi / 2), V(-kPi, kPi);
  int inside = 0, clamped = 0;
  for (int i = 0; i < 3000; ++i) {
    const double u = U(rng), v = V(rng);
    const ChartLocation loc = chart.locate(u, v);
    const double brute = test_chart::brute_uv_distance(chart, u, v);
    ASSERT_GE(loc.face, 0);
    EXPECT_NEAR(loc.uv_distance, brute, 1e-12) << "u " << u << " v " << v;
    const Vec2 back = chart.uv(loc.face, loc.barycentric);
    const double moved = std::hypot(back.x() - u, test_chart::v_distance(chart.domain(), back.y(), v));
    if (brute == 0) {
      ++inside;
      EXPECT_LE(moved, 1e-12);
    } else {
      ++clamped;  // pole caps: the nearest point of the nearest uv triangle
      EXPECT_NEAR(moved, brute, 1e-12);
      EXPECT_GT(std::abs(u), kPi / 2 - kPi / 8 - 1e-12) << "only the pole bands have gaps";
    }
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(clamped, 0);
}

TEST(MeshChart, PeriodicSeamIsCoveredFromBothSides) {
  const TriangleMesh mesh = tessellate(Egg(), 12, 24);
  const MeshChart chart(mesh, "egg");
  for (double v : {kPi, -kPi, kPi - 1e-13, -kPi + 1e-13, kPi + 0.01, -kPi - 0.01}) {
    const ChartLocation loc = chart.locate(0.3, v);
    EXPECT_EQ(loc.uv_distance, 0) << v;
    const Vec2 back = chart.uv(loc.face, loc.barycentric);
    EXPECT_LE(std::abs(back.x() - 0.3), 1e-12);
    EXPECT_LE(test_chart::v_distance(chart.domain(), back.y(), v), 1e-12);
    EXPECT_GT(back.y(), -kPi);  // uv() brings v into (-pi, pi]
    EXPECT_LE(back.y(), kPi);
  }
}

TEST(MeshChart, RefusesFlippedTriangles) {
  TriangleMesh mesh = tessellate(Egg(), 8, 16);
  std::swap(mesh.corner_uv[10][1], mesh.corner_uv[10][2]);
  try {
    MeshChart chart(mesh, "bad egg");
    FAIL() << "a flipped uv triangle was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad egg: (u, v) chart is not bijective: 1 flipped uv triangle (e.g. face 10)"),
              std::string::npos)
        << e.what();
  }
}

TEST(MeshChart, RefusesOverlapsAndDegenerateTriangles) {
  ChartDomain unit;  // [0, 1]^2, not periodic
  const std::vector<Tri> overlap{Tri{Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)},
                                 Tri{Vec2(0.2, 0.2), Vec2(1.2, 0.2), Vec2(0.2, 1.2)}};
  const ChartCheck c = MeshChart::check(overlap, unit);
  EXPECT_EQ(c.overlapping_pairs, 1u);
  EXPECT_EQ(c.summary(), "1 overlapping pair (e.g. face 0 and 1)");
  EXPECT_THROW(MeshChart(overlap, unit, "x"), Error);

  // Sharing an edge or a vertex exactly is not an overlap.
  const std::vector<Tri> touching{Tri{Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}, Tri{Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)},
                                  Tri{Vec2(1, 1), Vec2(2, 1), Vec2(1, 2)}};
  EXPECT_TRUE(MeshChart::check(touching, unit).ok()) << MeshChart::check(touching, unit).summary();

  const std::vector<Tri> flat{Tri{Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}, Tri{Vec2(0, 0), Vec2(0.5, 0.5), Vec2(1, 1)}};
  EXPECT_EQ(MeshChart::check(flat, unit).degenerate, 1u);

  // Periodic v: a triangle unwrapped past v = pi overlaps one just above v = -pi.
  ChartDomain ll;
  ll.u_min = -kPi / 2;
  ll.u_max = kPi / 2;
  ll.v_min = -kPi;
  ll.v_max = kPi;
  ll.v_periodic = true;
  const std::vector<Tri> seam{Tri{Vec2(0, 3.0), Vec2(0.5, 3.0), Vec2(0, 3.5)},
                              Tri{Vec2(0.05, -3.05), Vec2(0.3, -3.05), Vec2(0.05, -2.9)}};
  EXPECT_EQ(MeshChart::check(seam, ll).overlapping_pairs, 1u);
  ll.v_periodic = false;
  EXPECT_TRUE(MeshChart::check(seam, ll).ok());
}

// The overlap pass runs in parallel (TBB); its counts and its example must not depend on how the
// faces are split between threads: the example is the overlapping pair with the smallest first face.
TEST(MeshChart, OverlapCheckIsTheSameOnOneThreadAndOnAll) {
  TriangleMesh mesh = tessellate(Egg(), 24, 48);  // 2 208 faces: many TBB ranges
  const ChartDomain domain = *mesh.uv_domain;
  ASSERT_TRUE(MeshChart::check(mesh.corner_uv, domain).ok());
  // Faces 150 and 1500 get a copy of a far face's (u, v), nudged so that it overlaps it and its neighbours.
  std::vector<Tri> uv = mesh.corner_uv;
  const Vec2 nudge(1e-3, 2e-3);
  for (const auto& [f, g] : {std::pair{1500, 2000}, std::pair{150, 1800}})
    for (int k = 0; k < 3; ++k) uv[f][k] = uv[g][k] + nudge;
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return MeshChart::check(uv, domain);
  };
  const ChartCheck one = run(1), all = run(4);
  EXPECT_EQ(one.degenerate, 0u);
  EXPECT_EQ(one.flipped, 0u);
  EXPECT_GE(one.overlapping_pairs, 4u);  // each moved face overlaps its new place and its old neighbours
  EXPECT_EQ(one.first_bad_face, 150);     // no face below 150 overlaps anything
  EXPECT_EQ(all.overlapping_pairs, one.overlapping_pairs);
  EXPECT_EQ(all.first_bad_face, one.first_bad_face);
  EXPECT_EQ(all.second_bad_face, one.second_bad_face);
  EXPECT_EQ(all.summary(), one.summary());
}

// The atlas's check (detail::ChartOrNone) stops at the first overlapping pair it finds, scanning
// from the last face; it must accept and refuse exactly what the constructor does.
TEST(MeshChart, AtlasCheckAcceptsAndRefusesWhatTheConstructorDoes) {
  TriangleMesh mesh = tessellate(Egg(), 24, 48);
  ChartDomain domain = *mesh.uv_domain;
  domain.v_periodic = false;  // the backwards scan is for charts without seam, like the atlas's
  auto same = [&](const std::vector<Tri>& uv, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    bool constructed = true;
    try {
      MeshChart(uv, domain, "x");
    } catch (const Error&) {
      constructed = false;
    }
    const std::optional<MeshChart> quick = detail::ChartOrNone::make(uv, domain);
    EXPECT_EQ(quick.has_value(), constructed) << threads << " threads";
    if (quick) EXPECT_EQ(quick->corner_uv(), uv);
    return constructed;
  };
  ASSERT_TRUE(MeshChart::check(mesh.corner_uv, domain).ok());
  EXPECT_TRUE(same(mesh.corner_uv, 1));
  EXPECT_TRUE(same(mesh.corner_uv, 4));
  // One overlap near the start, one near the end, one of each; and a flipped face.
  const Vec2 nudge(1e-3, 2e-3);
  for (const auto& moved : std::vector<std::vector<std::pair<int, int>>>{{{3, 600}}, {{2200, 900}}, {{150, 1800}, {1500, 2000}}}) {
    std::vector<Tri> uv = mesh.corner_uv;
    for (const auto& [f, g] : moved)
      for (int k = 0; k < 3; ++k) uv[f][k] = uv[g][k] + nudge;
    ASSERT_GE(MeshChart::check(uv, domain).overlapping_pairs, 1u);
    EXPECT_FALSE(same(uv, 1));
    EXPECT_FALSE(same(uv, 4));
  }
  std::vector<Tri> flipped = mesh.corner_uv;
  std::swap(flipped[700][1], flipped[700][2]);
  EXPECT_FALSE(same(flipped, 4));
  EXPECT_FALSE(detail::ChartOrNone::make({}, domain).has_value());  // the constructor refuses no faces
}

TEST(MeshChart, MeshWithoutTextureCoordinatesHasNoChartToBuild) {
  TriangleMesh mesh = tessellate(Sphere(1), 6, 12);
  mesh.corner_uv.clear();
  mesh.uv_domain.reset();
  try {
    MeshChart chart(mesh, "ball");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ball: mesh has no texture coordinates"), std::string::npos) << e.what();
  }
}

TEST(MeshChart, ChartSourceNames) {
  for (ChartSource s : {ChartSource::automatic, ChartSource::texture, ChartSource::radial, ChartSource::spherical,
                        ChartSource::parameterization, ChartSource::atlas, ChartSource::none})
    EXPECT_EQ(parse_chart_source(chart_source_name(s)), s);
  EXPECT_THROW(parse_chart_source("conformal"), Error);
}

}  // namespace
}  // namespace strata
