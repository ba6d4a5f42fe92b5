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

// The fibre directions against an independent implementation of the documented smoothing:
// rounds = ceil((5 % of the diagonal / mean edge length)^2) (at most 400) of n_v <- normalised
// (n_v + sum of its neighbours' n_w) over per-vertex neighbour sets, starting from the surface
// normals; then the fold repair, which this mesh does not need (every fibre is within 84 degrees
// of its faces' normals, checked below).
TEST(SmoothShellFar, FibresAreTheDocumentedSmoothing) {
  FarCase& c = far_case("bunny00.off");
  const auto& mesh = c.mesh;
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::set<int>> adj(nv);
  for (const auto& t : mesh.faces)
    for (int j = 0; j < 3; ++j) adj[t[j]].insert(t[(j + 1) % 3]), adj[t[(j + 1) % 3]].insert(t[j]);
  double length = 0;
  long edges = 0;
  for (std::size_t v = 0; v < nv; ++v)
    for (int w : adj[v])
      if (static_cast<int>(v) < w) length += (mesh.vertices[v] - mesh.vertices[w]).norm(), ++edges;
  const int rounds = static_cast<int>(std::min(400.0, std::ceil(std::pow(0.05 * c.diag / (length / edges), 2))));
  std::vector<Vec3> n = c.shell->surface_normals();
  for (int r = 0; r < rounds; ++r) {
    std::vector<Vec3> next(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      Vec3 s = n[v];
      for (int w : adj[v]) s += n[w];
      next[v] = s.norm() > 1e-9 ? Vec3(s.normalized()) : n[v];
    }
    n = next;
  }
  double worst = 0, min_dot = 1;
  for (std::size_t v = 0; v < nv; ++v) worst = std::max(worst, (n[v] - c.shell->vertex_normals()[v]).norm());
  for (const auto& t : mesh.faces) {
    const Vec3 fn = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).normalized();
    for (int v : t) min_dot = std::min(min_dot, fn.dot(c.shell->vertex_normals()[v]));
  }
  std::printf("[far] bunny00 fibres: %d rounds, max difference %.2e, min fibre . face normal %.3f\n", rounds, worst, min_dot);
  EXPECT_GT(rounds, 10);
  EXPECT_GT(min_dot, 0.1);
  EXPECT_LE(worst, 1e-12);
}

// What the fibres and lift_far are for: a fingertip lifted by z stays about z from the surface.
// Measured at z = 4.7 % of the diagonal (the planner's default lift on an object fitted to the
// hand) from every vertex and every face centre, against the exact signed distance; compared
// with the map the shell had before (unsmoothed angle-weighted normals, sum b_k (v_k + z s_k)).
TEST(SmoothShellFar, KeepsTheLiftHeightFromTheSurface) {
  struct Bar {
    const char* mesh;
    double p1;  // the 1st percentile of distance / z must be at least this
  };
  // cow's legs and ears are thinner than 4.7 % of its diagonal: no lift keeps its height there.
  for (const Bar bar : {Bar{"bunny00.off", 0.6}, Bar{"fandisk.off", 0.6}, Bar{"cow.off", -0.3}, Bar{"mushroom.off", 0.9}}) {
    FarCase& c = far_case(bar.mesh);
    const strata::MeshProjector proj(c.mesh);
    const double z = 0.047 * c.diag;
    const auto& sn = c.shell->surface_normals();
    std::vector<double> far, before;
    for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f) {
      if (is_degenerate(c.mesh, f)) continue;
      const auto& t = c.mesh.faces[f];
      for (const Vec3& b : {Vec3(1, 0, 0), Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3)}) {
        far.push_back(proj.closest(c.shell->lift_far(f, b, z).point).signed_distance / z);
        Vec3 old = Vec3::Zero();
        for (int k = 0; k < 3; ++k) old += b[k] * (c.mesh.vertices[t[k]] + z * sn[t[k]]);
        before.push_back(proj.closest(old).signed_distance / z);
      }
    }
    std::sort(far.begin(), far.end());
    std::sort(before.begin(), before.end());
    auto q = [](const std::vector<double>& v, double p) { return v[static_cast<std::size_t>(p * (v.size() - 1))]; };
    std::printf("[far] %-13s distance / z: lift_far min %.3f p1 %.3f p10 %.3f median %.3f | before min %.3f p1 %.3f p10 %.3f median %.3f\n",
                bar.mesh, far.front(), q(far, 0.01), q(far, 0.1), q(far, 0.5), before.front(), q(before, 0.01),
                q(before, 0.1), q(before, 0.5));
    EXPECT_GE(q(far, 0.01), bar.p1) << bar.mesh;
    EXPECT_GE(q(far, 0.01), q(before, 0.01)) << bar.mesh;
  }
}
