// How much the atlas's charts distort the surface, against the one-chart disk parameterisation of
// the same mesh: per-triangle singular values s1 >= s2 of the map (u, v) -> surface, measured
// here from the corner (u, v) and the vertices (independent of the chart code).
//  - stretch: s1 in surface length per unit of (u, v), what the planner's speed floor sees;
//  - relative stretch: s1 over the chart's mean scale sqrt(surface area / uv area) (1 = isometric up to scale);
//  - angle distortion: s1 / s2 (1 = conformal);
//  - area distortion: s1 s2 over the chart's mean ratio (surface area / uv area), as max(a, 1/a).
// Quantiles are area-weighted over the surface. Figures: docs/mesh-charts.md, "Atlas".
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>

#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "test_mesh_chart_support.hpp"

namespace strata {
namespace {

using test_chart::mesh_path;

struct Sample {
  double value, weight;
};

// Area-weighted quantile q of the samples.
double quantile(std::vector<Sample> s, double q) {
  std::sort(s.begin(), s.end(), [](const Sample& a, const Sample& b) { return a.value < b.value; });
  double total = 0;
  for (const Sample& x : s) total += x.weight;
  double acc = 0;
  for (const Sample& x : s) {
    acc += x.weight;
    if (acc >= q * total) return x.value;
  }
  return s.empty() ? 0 : s.back().value;
}

struct Distortion {
  std::vector<Sample> stretch, relative, angle, area;
};

// Adds the faces of one chart: faces[i] is the mesh face of uv triangle i.
void add_chart(const TriangleMesh& mesh, const std::vector<int>& faces, const std::vector<std::array<Vec2, 3>>& uv,
               Distortion& d) {
  double area3 = 0, area2 = 0;
  std::vector<Eigen::Vector2d> sv(faces.size());
  std::vector<double> a3(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& t = mesh.faces[faces[i]];
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = mesh.vertices[t[1]] - mesh.vertices[t[0]];
    E.col(1) = mesh.vertices[t[2]] - mesh.vertices[t[0]];
    Eigen::Matrix2d D;
    D.col(0) = uv[i][1] - uv[i][0];
    D.col(1) = uv[i][2] - uv[i][0];
    a3[i] = 0.5 * E.col(0).cross(E.col(1)).norm();
    area3 += a3[i];
    area2 += 0.5 * std::abs(D.determinant());
    const Eigen::Matrix<double, 3, 2> J = E * D.inverse();
    sv[i] = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(J).singularValues();
  }
  const double mean = area3 / area2;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (!(a3[i] > 0)) continue;
    d.stretch.push_back({sv[i][0], a3[i]});
    d.relative.push_back({sv[i][0] / std::sqrt(mean), a3[i]});
    d.angle.push_back({sv[i][0] / sv[i][1], a3[i]});
    const double a = sv[i][0] * sv[i][1] / mean;
    d.area.push_back({std::max(a, 1 / a), a3[i]});
  }
}

void print(const char* mesh, const char* what, const Distortion& d) {
  std::printf("[distortion] %-14s %-6s stretch p50 %.3g max %.3g | relative p50 %.3g p99 %.3g max %.3g | "
              "angle p50 %.3g p90 %.3g p99 %.3g | area p50 %.3g p90 %.3g p99 %.3g\n",
              mesh, what, quantile(d.stretch, 0.5), quantile(d.stretch, 1), quantile(d.relative, 0.5),
              quantile(d.relative, 0.99), quantile(d.relative, 1),
              quantile(d.angle, 0.5), quantile(d.angle, 0.9), quantile(d.angle, 0.99), quantile(d.area, 0.5),
              quantile(d.area, 0.9), quantile(d.area, 0.99));
}

Distortion of_atlas(const TriangleMesh& mesh, const MeshAtlas& atlas) {
  Distortion d;
  for (int id = 0; id < atlas.size(); ++id) {
    std::vector<int> faces;
    for (std::size_t l = 0; l < atlas.chart(id).faces(); ++l) faces.push_back(atlas.global_face(id, static_cast<int>(l)));
    add_chart(mesh, faces, atlas.chart(id).corner_uv(), d);
  }
  return d;
}

class AtlasDistortion : public ::testing::TestWithParam<std::string> {};

// Where the mesh also has a one-chart disk map: the atlas's area distortion (p99) is at least 10x
// smaller and its relative stretch (p99) at least 5x; on armadillo the stretch the planner sees
// (the largest, absolute) falls at least 10x (#12's target). Angles are printed, not compared:
// the whole-mesh mean-value map is nearly conformal except where it squeezes, and atlas charts
// that fall back from the conformal map to the mean-value one are not (docs/mesh-charts.md).
TEST_P(AtlasDistortion, FarBelowTheDiskMap) {
  const TriangleMesh mesh = load_mesh(mesh_path(GetParam()));
  const MeshReport report = validate_mesh(mesh);
  const MeshAtlas atlas(mesh);
  const Distortion a = of_atlas(mesh, atlas);
  print(GetParam().c_str(), "atlas", a);
  const ChartAttempt disk = parameterization_chart(mesh, report);
  ASSERT_TRUE(disk.ok) << disk.reason;
  std::vector<int> all(mesh.faces.size());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  Distortion one;
  add_chart(mesh, all, disk.corner_uv, one);
  print(GetParam().c_str(), "disk", one);
  EXPECT_LE(10 * quantile(a.area, 0.99), quantile(one.area, 0.99));
  EXPECT_LE(5 * quantile(a.relative, 0.99), quantile(one.relative, 0.99));
  if (GetParam() == "armadillo.off") EXPECT_LE(10 * quantile(a.stretch, 1), quantile(one.stretch, 1));
}

INSTANTIATE_TEST_SUITE_P(Meshes, AtlasDistortion,
                         ::testing::Values("armadillo.off", "bunny00.off", "cow.off", "fandisk.off"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

// Genus >= 1 meshes have no disk map to compare with: the atlas's own figures, bounded.
TEST(AtlasDistortion, GenusMeshesStayNearConformal) {
  for (const char* name : {"elephant.off", "knot1.off", "eight.off"}) {
    const TriangleMesh mesh = load_mesh(mesh_path(name));
    const Distortion a = of_atlas(mesh, MeshAtlas(mesh));
    print(name, "atlas", a);
    EXPECT_LT(quantile(a.angle, 0.9), 3) << name;
    EXPECT_LT(quantile(a.area, 0.9), 5) << name;
  }
}

}  // namespace
}  // namespace strata
