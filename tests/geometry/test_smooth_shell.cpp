// Smooth shell map: round trips, continuity, shell bound, errors (docs/smooth-shell.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <set>

#include "strata/geometry/error.hpp"
#include "strata/geometry/smooth_shell.hpp"
#include "test_smooth_shell_support.hpp"

using strata::SmoothShell;
using strata::TriangleMesh;
using strata::Vec3;
using namespace smooth_test;

namespace {

struct Case {
  std::string name;
  TriangleMesh mesh;
  std::unique_ptr<SmoothShell> shell;
  double diag = 0;
  std::set<int> near_fold;  // faces sharing a vertex with a folded face: no guarantee there
  bool usable(int f) const { return !is_degenerate(mesh, f) && !near_fold.count(f); }
};

// Built once per test binary: the CGAL meshes take a moment to prepare.
Case& get_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Case>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  auto c = std::make_unique<Case>();
  c->name = name;
  if (name == "icosphere") c->mesh = icosphere(4, 2.0);
  else if (name == "uvsphere") c->mesh = uv_sphere(24, 48, 1.5);
  else c->mesh = read_off(mesh_path(name));
  const auto t0 = std::chrono::steady_clock::now();
  c->shell = std::make_unique<SmoothShell>(c->mesh);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c->diag = bbox_diagonal(c->mesh);
  std::set<int> fold_vertices;
  for (int f : c->shell->folded_faces())
    for (int v : c->mesh.faces[f]) fold_vertices.insert(v);
  for (int f : c->shell->defect_faces())
    for (int v : c->mesh.faces[f]) fold_vertices.insert(v);
  for (int f = 0; f < static_cast<int>(c->mesh.faces.size()); ++f)
    for (int v : c->mesh.faces[f])
      if (fold_vertices.count(v)) c->near_fold.insert(f);
  std::printf("[smooth] %-14s %6zu faces  thickness %.4g (%.3g%% of diag)  jacobian %.4g  overlap %.4g  "
              "defect pairs %ld (%zu faces)  folded faces %zu  build %.2fs\n",
              name.c_str(), c->mesh.faces.size(), c->shell->thickness(), 100 * c->shell->thickness() / c->diag,
              c->shell->jacobian_limit(), c->shell->overlap_limit(), c->shell->intersecting_pairs(),
              c->shell->defect_faces().size(), c->shell->folded_faces().size(), secs);
  return *cache.emplace(name, std::move(c)).first->second;
}

const std::vector<std::string> kMeshes = {"icosphere", "uvsphere", "armadillo.off", "bunny00.off",
                                          "fandisk.off", "cow.off"};

bool share_vertex(const TriangleMesh& m, int f, int g) {
  for (int a : m.faces[f])
    for (int b : m.faces[g])
      if (a == b) return true;
  return false;
}

}  // namespace

class SmoothShellMesh : public ::testing::TestWithParam<std::string> {};

// project(lift(f, b, z)) == (f, b, z) for random f, b and |z| < thickness.
TEST_P(SmoothShellMesh, RoundTripRandom) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double T = s.thickness();
  ASSERT_GT(T, 0);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  std::uniform_real_distribution<double> zd(-0.999 * T, 0.999 * T);
  double max_pos = 0, max_z = 0, max_b = 0;
  int other_face = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    int f = face(rng);
    if (!c.usable(f)) continue;
    const Vec3 b = random_barycentric(rng);
    const double z = i % 10 == 0 ? (i % 20 == 0 ? T * 0.999999 : -T * 0.999999) : zd(rng);
    const auto L = s.lift(f, b, z);
    const auto q = s.project(L.point);
    const auto L2 = s.lift(q.face, q.barycentric, q.z);
    max_pos = std::max(max_pos, (L2.point - L.point).norm() / c.diag);
    max_z = std::max(max_z, std::abs(q.z - z) / c.diag);
    // The foot point must be the same too (not only the lifted point).
    max_pos = std::max(max_pos, (L2.surface_point - L.surface_point).norm() / c.diag);
    if (q.face == f) {
      max_b = std::max(max_b, (q.barycentric - b).cwiseAbs().maxCoeff());
    } else {
      ++other_face;
      EXPECT_TRUE(share_vertex(c.mesh, f, q.face)) << "face " << f << " -> " << q.face;
    }
  }
  std::printf("[smooth] %-14s round trip: max |dp| %.2e diag, |dz| %.2e diag, |db| %.2e, other face %d/%d\n",
              c.name.c_str(), max_pos, max_z, max_b, other_face, n);
  EXPECT_LE(max_pos, 1e-10);
  EXPECT_LE(max_z, 1e-10);
  EXPECT_LE(max_b, 1e-8);  // barycentrics are relative to the (small) face: allow h / diag
  EXPECT_EQ(other_face, 0);  // random b is almost surely interior
}

// Points exactly on edges and vertices: the face may change, the point may not.
TEST_P(SmoothShellMesh, RoundTripEdgesAndVertices) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double T = s.thickness();
  std::mt19937 rng(777);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  std::uniform_real_distribution<double> u(0, 1), zd(-0.99 * T, 0.99 * T);
  double max_pos = 0;
  for (int i = 0; i < 1000; ++i) {
    const int f = face(rng);
    if (!c.usable(f)) continue;
    Vec3 b = Vec3::Zero();
    const int k = i % 3;
    if (i % 2 == 0) {
      b[k] = 1;  // vertex
    } else {
      const double t = u(rng);  // edge (k, k+1)
      b[k] = t;
      b[(k + 1) % 3] = 1 - t;
    }
    const auto L = s.lift(f, b, zd(rng));
    const auto q = s.project(L.point);
    EXPECT_TRUE(q.face == f || share_vertex(c.mesh, f, q.face));
    EXPECT_GE(q.barycentric.minCoeff(), -1e-9);
    max_pos = std::max(max_pos, (s.lift(q.face, q.barycentric, q.z).point - L.point).norm() / c.diag);
  }
  EXPECT_LE(max_pos, 1e-10);
}

// The inverse against an independent brute force over all faces (companion-matrix roots):
// exactly one preimage up to faces sharing the foot point, i.e. the shell is a bijection.
TEST_P(SmoothShellMesh, UniquePreimageBruteForce) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double T = s.thickness();
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  std::uniform_real_distribution<double> zd(-0.99 * T, 0.99 * T);
  int violations = 0;
  for (int i = 0; i < 60; ++i) {
    const int f = face(rng);
    if (!c.usable(f)) continue;
    const Vec3 b = random_barycentric(rng);
    const double z = zd(rng);
    const Vec3 p = s.lift(f, b, z).point;
    const auto hits = brute_preimages(c.mesh, s.vertex_normals(), p, T);
    bool found_self = false;
    for (const auto& h : hits) {
      const Vec3 x = s.lift(h.face, h.b / h.b.sum(), 0).surface_point;
      const bool same = (x - s.lift(f, b, 0).surface_point).norm() <= 1e-7 * c.diag &&
                        std::abs(h.z - z) <= 1e-7 * c.diag;
      if (h.face == f && same) found_self = true;
      if (!same) ++violations;
    }
    EXPECT_TRUE(found_self) << "brute force did not find the lifted face " << f;
  }
  EXPECT_EQ(violations, 0) << "a second preimage inside the shell: the thickness is too large";
}

// Per-face thickness: each face's shell is as thick as the mesh allows near it. project inverts
// lift for |z| up to face_thickness(f), and an independent brute force over all faces finds no
// second preimage (face g at |z_g| <= face_thickness(g)) of those points: still a bijection.
TEST_P(SmoothShellMesh, PerFaceThicknessRoundTripsAndStaysABijection) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const int nf = static_cast<int>(c.mesh.faces.size());
  double t_max = 0, area = 0, thick_area = 0;
  for (int f = 0; f < nf; ++f) {
    const double t = s.face_thickness(f);
    if (t == 0) continue;  // degenerate or folded: left out of the shell
    EXPECT_GE(t, s.thickness() * (1 - 1e-12)) << "face " << f;
    t_max = std::max(t_max, t);
    const auto& tri = c.mesh.faces[f];
    const double a = 0.5 * (c.mesh.vertices[tri[1]] - c.mesh.vertices[tri[0]])
                               .cross(c.mesh.vertices[tri[2]] - c.mesh.vertices[tri[0]]).norm();
    area += a;
    if (t >= 0.02 * c.diag) thick_area += a;
  }
  std::printf("[smooth] %-14s per-face thickness: min %.3g, max %.3g diag; >= 2%% diag on %.1f%% of the area\n",
              c.name.c_str(), s.thickness() / c.diag, t_max / c.diag, 100 * thick_area / area);
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> face(0, nf - 1);
  std::uniform_real_distribution<double> frac(-0.99, 0.99);
  double max_pos = 0;
  int violations = 0, brute = 0;
  for (int i = 0; i < 2000; ++i) {
    const int f = face(rng);
    if (!c.usable(f) || s.face_thickness(f) == 0) continue;
    const Vec3 b = random_barycentric(rng);
    const double z = frac(rng) * s.face_thickness(f);
    const auto L = s.lift(f, b, z);
    const auto q = s.project(L.point);
    max_pos = std::max(max_pos, (s.lift(q.face, q.barycentric, q.z).point - L.point).norm() / c.diag);
    max_pos = std::max(max_pos, (s.lift(q.face, q.barycentric, 0).point - L.surface_point).norm() / c.diag);
    if (i % 40 != 0) continue;
    ++brute;
    for (const auto& h : brute_preimages(c.mesh, s.vertex_normals(), L.point, t_max)) {
      if (std::abs(h.z) > s.face_thickness(h.face) * (1 + 1e-9)) continue;  // outside that face's shell
      const Vec3 x = s.lift(h.face, h.b / h.b.sum(), 0).surface_point;
      if ((x - L.surface_point).norm() > 1e-7 * c.diag || std::abs(h.z - z) > 1e-7 * c.diag) ++violations;
    }
  }
  EXPECT_LE(max_pos, 1e-10);
  EXPECT_GT(brute, 20);
  EXPECT_EQ(violations, 0) << "a second preimage inside the per-face shell";
}

// Lifting an edge point from the two faces that share the edge gives the same point.
TEST_P(SmoothShellMesh, ContinuousAcrossEdges) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double T = s.thickness();
  std::map<std::pair<int, int>, std::pair<int, int>> edge_face;  // directed edge -> (face, corner)
  for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f)
    for (int k = 0; k < 3; ++k) edge_face[{c.mesh.faces[f][k], c.mesh.faces[f][(k + 1) % 3]}] = {f, k};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1), zd(-T, T);
  double max_gap = 0;
  int checked = 0;
  for (const auto& [e, fk] : edge_face) {
    if (checked >= 3000) break;
    const auto other = edge_face.find({e.second, e.first});
    if (other == edge_face.end()) continue;
    const double t = u(rng), z = zd(rng);
    Vec3 b1 = Vec3::Zero(), b2 = Vec3::Zero();
    b1[fk.second] = 1 - t;             // weight of e.first in face 1
    b1[(fk.second + 1) % 3] = t;       // weight of e.second
    b2[other->second.second] = t;      // face 2 has the edge reversed: (e.second, e.first)
    b2[(other->second.second + 1) % 3] = 1 - t;
    const auto L1 = s.lift(fk.first, b1, z), L2 = s.lift(other->second.first, b2, z);
    max_gap = std::max(max_gap, (L1.point - L2.point).norm() / c.diag);
    max_gap = std::max(max_gap, (L1.normal - L2.normal).norm());
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_LE(max_gap, 1e-14);
}

// At z = 0 the lift is the mesh point; at a vertex it is the vertex, with its normal.
TEST_P(SmoothShellMesh, ZeroHeightIsTheMesh) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  for (int i = 0; i < 500; ++i) {
    const int f = face(rng);
    const Vec3 b = random_barycentric(rng);
    const auto& t = c.mesh.faces[f];
    const Vec3 x = b[0] * c.mesh.vertices[t[0]] + b[1] * c.mesh.vertices[t[1]] + b[2] * c.mesh.vertices[t[2]];
    const auto L = s.lift(f, b, 0.0);
    EXPECT_LE((L.point - x).norm(), 1e-15 * c.diag);
    EXPECT_EQ(L.point, L.surface_point);
    EXPECT_NEAR(L.normal.norm(), 1.0, 1e-14);
    const int k = i % 3;
    const auto V = s.lift(f, Vec3::Unit(k), 0.0);
    EXPECT_EQ(V.point, c.mesh.vertices[t[k]]);
    EXPECT_LE((V.normal - s.surface_normals()[t[k]]).norm(), 1e-15);
    // At a vertex z is the Euclidean distance (unit normal there).
    const double z = 0.5 * s.thickness();
    EXPECT_NEAR((s.lift(f, Vec3::Unit(k), z).point - c.mesh.vertices[t[k]]).norm(), z, 1e-15 * c.diag);
  }
}

// A path at constant z over a chain of faces (centroid -> shared-edge midpoint -> next
// centroid) is continuous: the largest jump between samples shrinks with the step. With
// face normals instead (negative control) it would not.
TEST_P(SmoothShellMesh, ConstantHeightPathIsContinuous) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double z = 0.8 * s.thickness();
  std::map<std::pair<int, int>, int> edge_face;
  for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f)
    for (int k = 0; k < 3; ++k) edge_face[{c.mesh.faces[f][k], c.mesh.faces[f][(k + 1) % 3]}] = f;
  // Random walk over edge-adjacent faces: a chain of 200 faces.
  std::mt19937 rng(2024);
  std::vector<std::pair<int, int>> steps;  // (face, local corner index of the exit edge)
  int f = 0;
  while (!c.usable(f)) ++f;
  std::set<int> seen{f};
  int prev_face = -1;
  for (int i = 0; i < 200; ++i) {
    int next = -1, corner = -1;
    const int start = std::uniform_int_distribution<int>(0, 2)(rng);
    for (int d = 0; d < 6 && next < 0; ++d) {  // first unseen faces, then any but the last
      const int k = (start + d) % 3;
      const auto it = edge_face.find({c.mesh.faces[f][(k + 1) % 3], c.mesh.faces[f][k]});
      // prefer unseen faces; never step straight back
      if (it != edge_face.end() && it->second != prev_face && c.usable(it->second) &&
          (!seen.count(it->second) || d >= 3)) {
        next = it->second;
        corner = k;
      }
    }
    if (next < 0) break;
    steps.push_back({f, corner});
    seen.insert(next);
    prev_face = f;
    f = next;
  }
  ASSERT_EQ(steps.size(), 200u);
  // Sample: in face f from its centroid to the exit edge midpoint, then in the next face
  // from that midpoint (its own barycentrics) to its centroid.
  auto max_jump = [&](int samples_per_leg, bool face_normals) {
    std::vector<Vec3> pts;
    auto lift = [&](int face, const Vec3& b) {
      const auto L = s.lift(face, b, z);
      if (!face_normals) return L.point;
      const auto& t = c.mesh.faces[face];
      const Vec3 n = (c.mesh.vertices[t[1]] - c.mesh.vertices[t[0]]).cross(c.mesh.vertices[t[2]] - c.mesh.vertices[t[0]]).normalized();
      return Vec3(L.surface_point + z * n);
    };
    const Vec3 centroid(1.0 / 3, 1.0 / 3, 1.0 / 3);
    for (const auto& [face, k] : steps) {
      Vec3 mid = Vec3::Zero();
      mid[k] = 0.5;
      mid[(k + 1) % 3] = 0.5;
      for (int i = 0; i <= samples_per_leg; ++i) {
        const double t = double(i) / samples_per_leg;
        pts.push_back(lift(face, (1 - t) * centroid + t * mid));
      }
      const auto it = edge_face.find({c.mesh.faces[face][(k + 1) % 3], c.mesh.faces[face][k]});
      const int g = it->second;
      Vec3 mid2 = Vec3::Zero();
      for (int j = 0; j < 3; ++j)
        if (c.mesh.faces[g][j] == c.mesh.faces[face][k] || c.mesh.faces[g][j] == c.mesh.faces[face][(k + 1) % 3]) mid2[j] = 0.5;
      for (int i = 0; i <= samples_per_leg; ++i) {
        const double t = double(i) / samples_per_leg;
        pts.push_back(lift(g, (1 - t) * mid2 + t * centroid));
      }
    }
    double m = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) m = std::max(m, (pts[i] - pts[i - 1]).norm());
    return m / c.diag;
  };
  // The face-normal discontinuity at the crossed edges: z |n_f - n_g|.
  double edge_jump = 0;
  for (const auto& [face, k] : steps) {
    const int g = edge_face.at({c.mesh.faces[face][(k + 1) % 3], c.mesh.faces[face][k]});
    auto fn = [&](int h) {
      const auto& t = c.mesh.faces[h];
      return Vec3((c.mesh.vertices[t[1]] - c.mesh.vertices[t[0]]).cross(c.mesh.vertices[t[2]] - c.mesh.vertices[t[0]]).normalized());
    };
    edge_jump = std::max(edge_jump, z * (fn(face) - fn(g)).norm() / c.diag);
  }
  const double j10 = max_jump(10, false), j100 = max_jump(100, false), j1000 = max_jump(1000, false);
  EXPECT_LE(j100, 0.15 * j10);
  EXPECT_LE(j1000, 0.15 * j100);
  // Negative control: face normals jump at edges, and the jump does not shrink.
  const double f10 = max_jump(10, true), f1000 = max_jump(1000, true);
  std::printf("[smooth] %-14s path max jump: %.2e %.2e %.2e (face normals: %.2e %.2e, edge jump %.2e)\n",
              c.name.c_str(), j10, j100, j1000, f10, f1000, edge_jump);
  EXPECT_GT(edge_jump, 0);
  EXPECT_GE(f1000, 0.999 * edge_jump);  // the metric sees a discontinuity when there is one
}

// Outside the shell (distance to the mesh larger than every face's thickness, so that no
// |z| <= face_thickness can reach it, as |N(b)| <= 1): strata::Error naming the thickness
// and the distance.
TEST_P(SmoothShellMesh, OutsideShellThrows) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  double T = 0;
  for (int f = 0; f < static_cast<int>(c.mesh.faces.size()); ++f) T = std::max(T, s.face_thickness(f));
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  std::uniform_real_distribution<double> zd(1.5, 6.0);
  int tested = 0;
  for (int i = 0; i < 200 && tested < 30; ++i) {
    const int f = face(rng);
    const double z = (i % 2 ? 1 : -1) * zd(rng) * T;
    const Vec3 p = s.lift(f, random_barycentric(rng), z).point;
    const double d = brute_distance(c.mesh, p);
    EXPECT_NEAR(s.distance(p), d, 1e-12 * c.diag);
    if (d <= T * 1.001) continue;  // may still be inside the shell of another part
    ++tested;
    try {
      s.project(p);
      ADD_FAILURE() << "no error for a point at distance " << d << " > thickness " << T;
    } catch (const strata::Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("outside the smooth shell"), std::string::npos) << msg;
      EXPECT_NE(msg.find("half-thickness"), std::string::npos) << msg;
      char dist[64];
      std::snprintf(dist, sizeof dist, "%.6g", d);
      EXPECT_NE(msg.find(dist), std::string::npos) << msg << " should contain " << dist;
    }
  }
  EXPECT_GT(tested, 5);
  EXPECT_THROW(s.project(Vec3::Constant(10 * c.diag)), strata::Error);
  EXPECT_THROW(s.project(Vec3(NAN, 0, 0)), strata::Error);
}

// project_near returns exactly project's answer, from a close or a far previous point.
TEST_P(SmoothShellMesh, ProjectNearEqualsProject) {
  Case& c = get_case(GetParam());
  const SmoothShell& s = *c.shell;
  const double T = s.thickness();
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> face(0, static_cast<int>(c.mesh.faces.size()) - 1);
  std::uniform_real_distribution<double> zd(-0.9 * T, 0.9 * T), step(-1, 1);
  // A trajectory: small random steps from a lifted point, kept inside the shell.
  SmoothShell::Point prev = s.project(s.lift(face(rng), random_barycentric(rng), zd(rng)).point);
  for (int i = 0; i < 2000; ++i) {
    Vec3 p;
    if (i % 100 == 0) {
      p = s.lift(face(rng), random_barycentric(rng), zd(rng)).point;  // a far jump
    } else {
      // the next point: lift a nearby (b, z) in the previous face's neighbourhood
      const auto L = s.lift(prev.face, prev.barycentric, prev.z);
      p = L.point + 0.02 * T * Vec3(step(rng), step(rng), step(rng));
    }
    SmoothShell::Point a;
    try {
      a = s.project(p);
    } catch (const strata::Error&) {
      EXPECT_THROW(s.project_near(p, prev), strata::Error);
      continue;
    }
    const auto b = s.project_near(p, prev);
    ASSERT_EQ(a.face, b.face);
    EXPECT_EQ(a.barycentric, b.barycentric);
    EXPECT_EQ(a.z, b.z);
    prev = a;
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, SmoothShellMesh, ::testing::ValuesIn(kMeshes),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('.'));
                           return n;
                         });

// On a sphere mesh with vertices on the sphere the vertex normals are radial up to O(h^2),
// and the offset triangles are scaled copies: the Jacobian vanishes first at z = -R.
TEST(SmoothShell, IcosphereJacobianLimitIsTheRadius) {
  const double R = 2.0;
  const TriangleMesh m = icosphere(3, R);
  SmoothShell s(m);
  double max_dev = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    max_dev = std::max(max_dev, (s.vertex_normals()[v] - m.vertices[v] / R).norm());
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    max_dev = std::max(max_dev, (s.surface_normals()[v] - m.vertices[v] / R).norm());
  EXPECT_LE(max_dev, 0.02);
  // Radial normals are not exact, so the limit is R only to O(normal deviation).
  EXPECT_NEAR(s.jacobian_limit(), R, 0.1 * R);
  EXPECT_LE(s.thickness(), 0.5 * s.jacobian_limit() + 1e-15);
  EXPECT_LE(s.thickness(), 0.1 * bbox_diagonal(m) + 1e-15);
}

// Exactly radial normals: a mesh whose vertex normals are radial by symmetry (octahedron):
// offset triangles are (1 + z/R)-scaled, so the Jacobian limit is exactly R.
TEST(SmoothShell, OctahedronJacobianLimitExact) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  SmoothShell s(m);
  for (std::size_t v = 0; v < 6; ++v) EXPECT_LE((s.vertex_normals()[v] - m.vertices[v]).norm(), 1e-15);
  for (std::size_t v = 0; v < 6; ++v) EXPECT_LE((s.surface_normals()[v] - m.vertices[v]).norm(), 1e-15);
  EXPECT_NEAR(s.jacobian_limit(), 1.0, 1e-12);
}

// Angle-weighted normals do not depend on the triangulation: cube corners get (1,1,1)/sqrt 3.
TEST(SmoothShell, CubeCornerNormalsAngleWeighted) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  SmoothShell s(m);
  for (int i = 0; i < 8; ++i) {
    const Vec3 expect = (m.vertices[i] - Vec3::Constant(0.5)).normalized();
    EXPECT_LE((s.surface_normals()[i] - expect).norm(), 1e-15) << "vertex " << i;
  }
  // The inner side of a cube collapses at depth 0.5 (offset faces meet at the centre).
  EXPECT_GT(s.thickness(), 0.05);
  EXPECT_LE(s.thickness(), 0.5);
}

// A face that folds back (a vertex normal at > 90 degrees to it, no normal can fix it) is
// reported, left out of the thickness, and never returned by project.
TEST(SmoothShell, FoldIsReported) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 0}, {0, 0, 0}, {0.5, 0.5, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {0, 7, 1}};
  SmoothShell s(m);
  ASSERT_EQ(s.folded_faces(), std::vector<int>{4});
  EXPECT_GT(s.thickness(), 0);
  const Vec3 p = s.lift(0, Vec3(0.2, 0.3, 0.5), 0.5 * s.thickness()).point;
  EXPECT_EQ(s.project(p).face, 0);
}

// The fold repair: a vertex whose angle-weighted normal is at > 84 degrees to an incident
// face gets the most visible direction, which makes every incident face invertible.
TEST(SmoothShell, FoldRepairMakesNormalVisible) {
  // Vertex 0: 270 degrees of flat faces (normal +z) and one 90-degree wall with normal
  // ~(0.86, 0, -0.51). The angle-weighted normal ~(0.33, 0, 0.95) is at 102 degrees to
  // the wall; the repaired normal is their bisector, at 60 degrees to both.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0.6, 0, 1}, {0, -1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 5, 6}};
  SmoothShell s(m);
  const Vec3 wall = Vec3(1, 0, -0.6).normalized();
  const Vec3 n = s.surface_normals()[0];
  EXPECT_NEAR(n.dot(Vec3::UnitZ()), n.dot(wall), 1e-12);
  EXPECT_GT(n.dot(wall), 0.45);
  EXPECT_TRUE(s.folded_faces().empty());
  // and the repaired fan round-trips
  const Vec3 p = s.lift(3, Vec3(0.5, 0.25, 0.25), 0.5 * s.thickness()).point;
  const auto q = s.project(p);
  EXPECT_LE((s.lift(q.face, q.barycentric, q.z).point - p).norm(), 1e-14);
}

TEST(SmoothShell, BadInputsThrow) {
  EXPECT_THROW(SmoothShell(TriangleMesh{}), strata::Error);
  const TriangleMesh m = icosphere(1);
  SmoothShell s(m);
  EXPECT_THROW(s.lift(-1, Vec3(1, 0, 0), 0), strata::Error);
  EXPECT_THROW(s.lift(static_cast<int>(m.faces.size()), Vec3(1, 0, 0), 0), strata::Error);
  EXPECT_THROW(s.lift(0, Vec3(0.5, 0.5, 0.5), 0), strata::Error);
  EXPECT_THROW(s.lift(0, Vec3(1, 0, 0), NAN), strata::Error);
  TriangleMesh bad = m;
  bad.faces[0][1] = 999;
  EXPECT_THROW(SmoothShell{bad}, strata::Error);
}
