// The smooth lift above the shell (SmoothShell::lift_far, docs/smooth-shell.md "Above the shell"):
// equal to lift inside the shell, continuous everywhere, smoothed normals checked against an
// independent geodesic search, and the height it keeps from the surface measured on real meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/smooth_shell.hpp"
#include "test_smooth_shell_support.hpp"

using strata::SmoothShell;
using strata::TriangleMesh;
using strata::Vec3;
using namespace smooth_test;

namespace {

struct FarCase {
  TriangleMesh mesh;
  std::unique_ptr<SmoothShell> shell;
  double diag = 0;
};

FarCase& far_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<FarCase>> cache;
  auto& c = cache[name];
  if (!c) {
    c = std::make_unique<FarCase>();
    c->mesh = read_off(mesh_path(name));
    c->shell = std::make_unique<SmoothShell>(c->mesh);
    c->diag = bbox_diagonal(c->mesh);
  }
  return *c;
}

const char* const kMeshes[] = {"bunny00.off", "fandisk.off", "cow.off", "mushroom.off"};

}  // namespace

// Inside tau(b) (which is >= thickness()) lift_far is lift, bit for bit: the shell's round trip holds.
TEST(SmoothShellFar, IsTheShellLiftInsideTheShell) {
  for (const char* name : kMeshes) {
    FarCase& c = far_case(name);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
    for (int k = 0; k < 2000; ++k) {
      const int f = face(rng);
      const Vec3 b = random_barycentric(rng);
      double tau = 0;
      for (int j = 0; j < 3; ++j) tau += b[j] * c.shell->far_start(c.mesh.faces[f][j]);
      ASSERT_GE(tau, c.shell->thickness() * (1 - 1e-12)) << name << " face " << f;
      if (c.shell->face_thickness(f) > 0) ASSERT_LE(tau, c.shell->face_thickness(f) * (1 + 1e-12)) << name << " face " << f;
      const double z = (2.0 * k / 2000 - 1) * tau;
      const auto a = c.shell->lift_far(f, b, z), e = c.shell->lift(f, b, z);
      ASSERT_EQ(a.point, e.point) << name << " face " << f << " z " << z;
      ASSERT_EQ(a.normal, e.normal);
    }
  }
}

// Continuous across edges (a point on a shared edge lifts to the same place from both faces) and
// in z (across tau).
TEST(SmoothShellFar, IsContinuousAcrossEdgesAndInHeight) {
  for (const char* name : kMeshes) {
    FarCase& c = far_case(name);
    const double z = 0.05 * c.diag;
    std::map<std::pair<int, int>, std::pair<int, int>> edge_face;  // edge -> (face, local index of its start)
    double worst_edge = 0, worst_z = 0;
    for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f) {
      const auto& t = c.mesh.faces[f];
      for (int j = 0; j < 3; ++j) {
        const int a = t[j], b = t[(j + 1) % 3];
        const auto key = std::minmax(a, b);
        auto it = edge_face.find(key);
        if (it == edge_face.end()) {
          edge_face[key] = {f, j};
          continue;
        }
        // The edge's midpoint (0.3 along it) from both faces.
        auto point_on = [&](int face, int from, int to) {
          Vec3 bc = Vec3::Zero();
          const auto& tt = c.mesh.faces[face];
          for (int m = 0; m < 3; ++m) {
            if (tt[m] == from) bc[m] = 0.7;
            if (tt[m] == to) bc[m] = 0.3;
          }
          return c.shell->lift_far(face, bc, z).point;
        };
        const int g = it->second.first;
        worst_edge = std::max(worst_edge, (point_on(f, key.first, key.second) - point_on(g, key.first, key.second)).norm());
      }
      if (f % 7 == 0) {
        const Vec3 bc(0.2, 0.3, 0.5);
        double tau = 0;
        for (int j = 0; j < 3; ++j) tau += bc[j] * c.shell->far_start(t[j]);
        const double eps = 1e-7 * c.diag;
        const Vec3 below = c.shell->lift_far(f, bc, tau).point, above = c.shell->lift_far(f, bc, tau + eps).point;
        // |d lift / dz| is 1 above tau and |sum b n| <= 1 below: a step of eps moves by at most eps.
        worst_z = std::max(worst_z, (above - below).norm() / eps);
      }
    }
    std::printf("[far] %-13s edge gap %.2e of diag, |dp/dz| across tau <= %.6f\n", name, worst_edge / c.diag, worst_z);
    EXPECT_LE(worst_edge, 1e-12 * c.diag) << name;
    EXPECT_LE(worst_z, 1 + 1e-6) << name;
  }
}

// The smoothed normals against an independent geodesic search: a plain Dijkstra over the whole
// edge graph (std::set, no radius cut-off), then the same weights.
TEST(SmoothShellFar, SmoothedNormalsMatchAnIndependentGeodesicAverage) {
  FarCase& c = far_case("bunny00.off");
  const auto& mesh = c.mesh;
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::set<int>> adj(nv);
  std::vector<double> area(nv, 0.0);
  for (const auto& t : mesh.faces) {
    const double a = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    for (int j = 0; j < 3; ++j) {
      adj[t[j]].insert(t[(j + 1) % 3]);
      adj[t[(j + 1) % 3]].insert(t[j]);
      area[t[j]] += a / 3;
    }
  }
  const double r = 0.05 * c.diag;
  const auto& n = c.shell->vertex_normals();
  double worst = 0;
  for (std::size_t s = 0; s < nv; s += 211) {
    std::vector<double> d(nv, 1e300);
    std::set<std::pair<double, int>> open{{0.0, static_cast<int>(s)}};
    d[s] = 0;
    while (!open.empty()) {
      const auto [dv, v] = *open.begin();
      open.erase(open.begin());
      for (int w : adj[v]) {
        const double nd = dv + (mesh.vertices[v] - mesh.vertices[w]).norm();
        if (nd < d[w]) open.erase({d[w], w}), d[w] = nd, open.insert({nd, w});
      }
    }
    Vec3 sum = Vec3::Zero();
    for (std::size_t v = 0; v < nv; ++v)
      if (d[v] < r) {
        const double x = d[v] / r;
        sum += area[v] * (1 - x * x) * (1 - x * x) * n[v];
      }
    worst = std::max(worst, (sum.normalized() - c.shell->far_normals()[s]).norm());
  }
  EXPECT_LE(worst, 1e-12);
}

// What lift_far is for: a fingertip lifted by z stays about z from the surface. Measured at
// z = 4.7 % of the diagonal (the planner's default lift on an object fitted to the hand) from
// every vertex (barycentric corner) and every face centre, against the exact signed distance;
// the shell's own lift continued (sum b_k (v_k + z n_k)) for comparison.
TEST(SmoothShellFar, KeepsTheLiftHeightFromTheSurface) {
  for (const char* name : kMeshes) {
    FarCase& c = far_case(name);
    const strata::MeshProjector proj(c.mesh);
    const double z = 0.047 * c.diag;
    std::vector<double> far, plain;
    for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f) {
      if (is_degenerate(c.mesh, f)) continue;
      for (const Vec3& b : {Vec3(1, 0, 0), Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3)}) {
        far.push_back(proj.closest(c.shell->lift_far(f, b, z).point).signed_distance / z);
        plain.push_back(proj.closest(c.shell->lift(f, b, z).point).signed_distance / z);
      }
    }
    std::sort(far.begin(), far.end());
    std::sort(plain.begin(), plain.end());
    auto q = [](const std::vector<double>& v, double p) { return v[static_cast<std::size_t>(p * (v.size() - 1))]; };
    std::printf("[far] %-13s distance / z: far min %.3f p1 %.3f p10 %.3f median %.3f | shell lift min %.3f p1 %.3f p10 %.3f median %.3f\n",
                name, far.front(), q(far, 0.01), q(far, 0.1), q(far, 0.5), plain.front(), q(plain, 0.01), q(plain, 0.1),
                q(plain, 0.5));
    EXPECT_GE(q(far, 0.01), q(plain, 0.01)) << name;
  }
}
