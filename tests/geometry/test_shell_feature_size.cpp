// The smooth shell's per-face thickness against the geometry's own limit, the local feature size
// (issue 12: ">= 2 % of the diagonal on 90 % of the area, or at the geometry's own limit there").
// The limit at a face is estimated independently of the shell: the radii of the largest balls
// tangent to the face at its centroid, inside and outside the mesh (medial balls, found by the
// shrinking-ball iteration on exact closest-point queries). A normal fibre cannot stay
// injective beyond them, so min(2 % diag, r_in, r_out) is the most a shell can ask for there.
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/smooth_shell.hpp"
#include "test_smooth_shell_support.hpp"

using strata::MeshProjector;
using strata::SmoothShell;
using strata::TriangleMesh;
using strata::Vec3;
using namespace smooth_test;

namespace {

// Radius of the largest ball touching the mesh at c (on a face with unit normal n) from the side
// `side` (+1 outside, -1 inside) whose interior holds no point of the mesh, capped at r_max:
// while the ball's closest mesh point q lies inside it, shrink to the ball through q tangent at c.
double medial_radius(const MeshProjector& mesh, const Vec3& c, const Vec3& n, double side, double r_max) {
  double r = r_max;
  for (int k = 0; k < 100; ++k) {
    const Vec3 centre = c + side * r * n;
    const Vec3 q = mesh.closest(centre).point;
    if ((centre - q).norm() >= r * (1 - 1e-9)) return r;
    const double along = side * (q - c).dot(n);
    if (!(along > 0)) return r;  // q on the tangent plane at c: numerically the face itself
    r = std::min(r, (q - c).squaredNorm() / (2 * along));
  }
  return r;
}

struct FaceLimit {
  double area = 0, thickness = 0, r_in = 0, r_out = 0;
};

std::vector<FaceLimit> face_limits(const TriangleMesh& mesh, const SmoothShell& shell, double r_max) {
  const MeshProjector projector(mesh);
  std::vector<FaceLimit> out(mesh.faces.size());
  tbb::parallel_for(std::size_t{0}, mesh.faces.size(), [&](std::size_t f) {
    const auto& t = mesh.faces[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 cross = (b - a).cross(c - a);
    FaceLimit& l = out[f];
    l.area = 0.5 * cross.norm();
    l.thickness = shell.face_thickness(static_cast<int>(f));
    if (l.area == 0) return;
    const Vec3 n = cross.normalized(), centroid = (a + b + c) / 3;
    l.r_in = medial_radius(projector, centroid, n, -1, r_max);
    l.r_out = medial_radius(projector, centroid, n, +1, r_max);
  });
  return out;
}

// Against an independent reference: the medial radius by bisection on r, each trial ball checked
// against every triangle by brute force (the ball centred c - r n of radius r touches the own face
// at c only, so it is empty iff every other face is at least r from its centre). On a polyhedron
// the inner balls are not the sphere's R: the medial axis of a convex polyhedron reaches every
// edge, so a face's ball is bounded by its distance to the edges over the dihedral angle.
TEST(ShellFeatureSize, MedialRadiiAgreeWithBruteForce) {
  const double R = 2.0;
  const TriangleMesh m = icosphere(3, R);
  const MeshProjector projector(m);
  double worst = 0, smallest = R;
  for (std::size_t f = 0; f < m.faces.size(); f += 37) {
    const auto& t = m.faces[f];
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized(), centroid = (a + b + c) / 3;
    auto empty = [&](double r) {
      const Vec3 o = centroid - r * n;
      for (std::size_t g = 0; g < m.faces.size(); ++g) {
        if (g == f) continue;
        const auto& u = m.faces[g];
        if (triangle_distance(o, m.vertices[u[0]], m.vertices[u[1]], m.vertices[u[2]]) < r) return false;
      }
      return true;
    };
    double lo = 0, hi = 10 * R;
    for (int k = 0; k < 60; ++k) (empty(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    const double r = medial_radius(projector, centroid, n, -1, 10 * R);
    worst = std::max(worst, std::abs(r - lo) / R);
    smallest = std::min(smallest, r);
    EXPECT_EQ(medial_radius(projector, centroid, n, +1, 10 * R), 10 * R);  // nothing outside a convex body
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_LT(smallest, 0.95 * R);  // the polyhedron's, not the sphere's
  EXPECT_GT(smallest, 0.5 * R);
}

// Two parallel plates 0.1 apart (two boxes' facing sides): between them the outer ball of either
// plate is the gap's half, 0.05.
TEST(ShellFeatureSize, MedialRadiusOfAGapIsHalfOfIt) {
  TriangleMesh m;
  auto box = [&](double x0) {
    const int base = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 8; ++k) m.vertices.push_back(Vec3(x0 + (k & 1), (k >> 1 & 1) * 4.0 - 2, (k >> 2 & 1) * 4.0 - 2));
    const int q[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    for (const auto& f : q) {
      m.faces.push_back({base + f[0], base + f[1], base + f[2]});
      m.faces.push_back({base + f[0], base + f[2], base + f[3]});
    }
  };
  box(0);
  box(1.1);
  const MeshProjector projector(m);
  // The first box's +x face (x = 1) at its middle, normal +x, facing the second box at x = 1.1.
  EXPECT_NEAR(medial_radius(projector, Vec3(1, 0, 0), Vec3::UnitX(), +1, 10), 0.05, 1e-12);
  // Its inside: the box is 1 wide, 4 tall: the inner ball is 0.5.
  EXPECT_NEAR(medial_radius(projector, Vec3(1, 0, 0), Vec3::UnitX(), -1, 10), 0.5, 1e-12);
}

struct MeshFloor {
  std::string file;
  double meets, at_half;  // measured area fractions (December 19), less about 3 points
};

class ShellFeatureSizeMesh : public ::testing::TestWithParam<MeshFloor> {};

// Area-weighted: how much of the surface has a shell of 2 % of the diagonal, and how thick the
// shell is against min(2 % diag, local feature size) where it has not. Measures (printed,
// docs/smooth-shell.md) and holds to the measured floors, so that a thinner shell shows.
TEST_P(ShellFeatureSizeMesh, ThicknessAgainstTheLocalFeatureSize) {
  const MeshFloor& floor = GetParam();
  const TriangleMesh m = read_off(mesh_path(floor.file));
  const SmoothShell shell(m);
  const double diag = bbox_diagonal(m), want = 0.02 * diag;
  const std::vector<FaceLimit> limits = face_limits(m, shell, want);
  double area = 0, meets = 0, at_half = 0, at_quarter = 0, lfs_bound = 0;
  for (const FaceLimit& l : limits) {
    if (l.area == 0) continue;
    area += l.area;
    const double limit = std::min({want, l.r_in, l.r_out});
    if (limit < want) lfs_bound += l.area;
    if (l.thickness >= limit) meets += l.area;
    if (l.thickness >= 0.5 * limit) at_half += l.area;
    if (l.thickness >= 0.25 * limit) at_quarter += l.area;
  }
  std::printf("[lfs] %-12s area where the feature size is below 2 %% diag: %.1f%%; shell >= min(2 %% diag, "
              "feature size) on %.1f%%, >= half of it on %.1f%%, >= a quarter on %.1f%%\n",
              floor.file.c_str(), 100 * lfs_bound / area, 100 * meets / area, 100 * at_half / area,
              100 * at_quarter / area);
  ASSERT_GT(area, 0);
  EXPECT_GE(meets / area, floor.meets);
  EXPECT_GE(at_half / area, floor.at_half);
}

// Measured: armadillo 75.7 % / 93.7 %, bunny00 88.2 / 99.9, fandisk 90.4 / 99.5, cow 59.7 / 82.6.
INSTANTIATE_TEST_SUITE_P(Meshes, ShellFeatureSizeMesh,
                         ::testing::Values(MeshFloor{"armadillo.off", 0.72, 0.90}, MeshFloor{"bunny00.off", 0.85, 0.97},
                                           MeshFloor{"fandisk.off", 0.87, 0.97}, MeshFloor{"cow.off", 0.56, 0.79}),
                         [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

}  // namespace
