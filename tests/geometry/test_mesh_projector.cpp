// MeshProjector against independent references: brute-force double-precision scan over
// all faces, CGAL's exact-predicate side test, and an O(F) winding number.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_projector.hpp"

using namespace strata;

namespace {

const MeshProjector& projector(const std::string& name) {
  static std::map<std::string, std::unique_ptr<MeshProjector>> cache;
  auto& p = cache[name];
  if (!p) p = std::make_unique<MeshProjector>(load_mesh(std::string(STRATA_MESH_DIR) + "/" + name));
  return *p;
}

// Closest point on a triangle by a different method: minimise over the plane projection
// (if inside) and the three edges, each segment clamped independently.
Vec3 reference_closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  Vec3 best;
  double bd = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec3& x) {
    const double d = (p - x).squaredNorm();
    if (d < bd) bd = d, best = x;
  };
  if (n.squaredNorm() > 0) {
    const Vec3 q = p - n * (n.dot(p - a) / n.squaredNorm());
    const bool inside = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                        n.dot((a - c).cross(q - c)) >= 0;
    if (inside) consider(q);
  }
  const Vec3* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 &s = *v[k], &e = *v[(k + 1) % 3];
    const double len2 = (e - s).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - s).dot(e - s) / len2, 0.0, 1.0) : 0.0;
    consider(s + t * (e - s));
  }
  return best;
}

double brute_force_distance(const TriangleMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : m.faces)
    best = std::min(best, (p - reference_closest_on_triangle(p, m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]])).norm());
  return best;
}

// Points at signed offsets lo..hi (fractions of the diagonal) along face normals of random surface points.
std::vector<Vec3> near_points(const MeshProjector& proj, int n, double lo, double hi, unsigned seed) {
  const auto& m = proj.mesh();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(m.faces.size()) - 1);
  std::uniform_real_distribution<double> U(0, 1), off(lo, hi);
  const double diag = proj.bounds().diagonal();
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    const auto& f = m.faces[pick(rng)];
    double a = U(rng), b = U(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 &A = m.vertices[f[0]], &B = m.vertices[f[1]], &C = m.vertices[f[2]];
    out.push_back(A + a * (B - A) + b * (C - A) + off(rng) * diag * (B - A).cross(C - A).normalized());
  }
  return out;
}

// O(F) sum of signed solid angles (atan2 form, Van Oosterom & Strackee) over 4 pi.
double exact_winding_number(const TriangleMesh& m, const Vec3& p) {
  double w = 0;
  for (const auto& f : m.faces) {
    const Vec3 a = m.vertices[f[0]] - p, b = m.vertices[f[1]] - p, c = m.vertices[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return w / (4 * std::numbers::pi);
}

std::vector<Vec3> box_points(const MeshProjector& proj, int n, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  const Box3 b = proj.bounds();
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) out.push_back(b.center() + scale * Vec3(U(rng), U(rng), U(rng)).cwiseProduct(b.hi - b.lo));
  return out;
}

void expect_matches_brute_force(const MeshProjector& proj, const std::vector<Vec3>& pts) {
  const auto& m = proj.mesh();
  const double diag = proj.bounds().diagonal();
  double worst = 0;
  for (const auto& p : pts) {
    const MeshPoint r = proj.closest(p);
    const double ref = brute_force_distance(m, p);
    worst = std::max(worst, std::abs(std::abs(r.signed_distance) - ref) / diag);
    ASSERT_LE(std::abs(std::abs(r.signed_distance) - ref), 1e-12 * diag) << "p = " << p.transpose();
    // The reported face and barycentric coordinates reproduce the point, which is at that distance.
    const auto& f = m.faces[r.face];
    const Vec3 x = r.barycentric[0] * m.vertices[f[0]] + r.barycentric[1] * m.vertices[f[1]] + r.barycentric[2] * m.vertices[f[2]];
    EXPECT_LE((x - r.point).norm(), 1e-12 * diag);
    EXPECT_NEAR(r.barycentric.sum(), 1.0, 1e-12);
    EXPECT_GE(r.barycentric.minCoeff(), -1e-12);
    EXPECT_LE((r.point + r.signed_distance * r.normal - p).norm(), 1e-12 * diag);
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  }
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

}  // namespace

TEST(MeshProjector, ClosestEqualsBruteForceNearAndFar) {
  for (const char* name : {"armadillo.off", "elephant.off", "mushroom.off", "fandisk.off"}) {
    SCOPED_TRACE(name);
    const MeshProjector& proj = projector(name);
    expect_matches_brute_force(proj, near_points(proj, 300, -0.01, 0.05, 11));
    expect_matches_brute_force(proj, box_points(proj, 100, 3.0, 12));   // far, around the mesh
    expect_matches_brute_force(proj, box_points(proj, 100, 1.0, 13));   // anywhere in the box
  }
}

// The distance tree's float boxes are rounded outward against the tree's origin; these cases
// stress that rounding allowance: a mesh far from the coordinate origin (large coordinates,
// small extent), a flat grid (degenerate principal axes, many exact ties), and meshes of one to
// five faces (the root is a leaf).
TEST(MeshProjector, ClosestIsExactOnTranslatedFlatAndTinyMeshes) {
  TriangleMesh far = load_mesh(std::string(STRATA_MESH_DIR) + "/fandisk.off");
  Box3 b;
  for (const auto& v : far.vertices) b.lo = b.lo.cwiseMin(v), b.hi = b.hi.cwiseMax(v);
  const Vec3 shift = 1e3 * b.diagonal() * Vec3(1, -2, 3).normalized();
  for (auto& v : far.vertices) v += shift;
  const MeshProjector shifted(far);
  expect_matches_brute_force(shifted, near_points(shifted, 300, -0.01, 0.05, 21));
  expect_matches_brute_force(shifted, box_points(shifted, 100, 3.0, 22));

  TriangleMesh grid;  // 20 x 20 unit squares in the plane z = 0, two triangles each
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 20; ++i) grid.vertices.emplace_back(i, j, 0);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const int v = j * 21 + i;
      grid.faces.push_back({v, v + 1, v + 22});
      grid.faces.push_back({v, v + 22, v + 21});
    }
  const MeshProjector flat(grid);
  expect_matches_brute_force(flat, box_points(flat, 300, 1.5, 23));
  const MeshPoint above_vertex = flat.closest(Vec3(7, 9, 2.5));  // a vertex shared by six faces
  EXPECT_EQ(above_vertex.point, Vec3(7, 9, 0));
  EXPECT_EQ(above_vertex.signed_distance, 2.5);  // open mesh: winding number ~0, outside

  for (int n = 1; n <= 5; ++n) {
    TriangleMesh fan;  // n triangles of a fan around the origin, bent out of the plane
    fan.vertices.emplace_back(0, 0, 0);
    for (int k = 0; k <= n; ++k) fan.vertices.emplace_back(std::cos(0.9 * k), std::sin(0.9 * k), 0.1 * k * k);
    for (int k = 0; k < n; ++k) fan.faces.push_back({0, k + 1, k + 2});
    const MeshProjector tiny(fan);
    SCOPED_TRACE(n);
    expect_matches_brute_force(tiny, box_points(tiny, 200, 4.0, 24));
  }
}

TEST(MeshProjector, ClosestNearEqualsClosestAlongTrajectory) {
  for (const char* name : {"armadillo.off", "camel.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    const MeshProjector& proj = projector(name);
    const double diag = proj.bounds().diagonal();
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    Vec3 p = near_points(proj, 1, 0.02, 0.02, 3)[0], vel = Vec3::Zero();
    MeshPoint prev = proj.closest(p);
    for (int i = 0; i < 5000; ++i) {
      vel = 0.98 * vel + 2e-4 * diag * Vec3(g(rng), g(rng), g(rng));  // smooth random trajectory
      p += vel;
      const MeshPoint a = proj.closest_near(p, prev);
      const MeshPoint b = proj.closest(p);
      ASSERT_EQ(a.face, b.face) << "step " << i;
      ASSERT_EQ(a.signed_distance, b.signed_distance) << "step " << i;
      ASSERT_EQ(a.point, b.point);
      ASSERT_EQ(a.ties, b.ties);
      prev = a;
      if (std::abs(b.signed_distance) > 0.1 * diag) p = b.point, vel.setZero();  // stay near the surface
    }
    // A bad previous result (another face, far away) must not change the answer.
    const Vec3 q = near_points(proj, 1, 0.01, 0.01, 4)[0];
    MeshPoint wrong = proj.closest(near_points(proj, 1, 0.01, 0.01, 99)[0]);
    EXPECT_EQ(proj.closest_near(q, wrong).face, proj.closest(q).face);
    wrong.face = -1;
    EXPECT_EQ(proj.closest_near(q, wrong).face, proj.closest(q).face);
  }
}

TEST(MeshProjector, ClosestAllEqualsClosest) {
  // 4000 points run in input order, 9000 (with points outside the box) in Morton order: both
  // must return closest()'s answer in input order.
  const MeshProjector& proj = projector("armadillo.off");
  for (const std::size_t n : {4000, 9000}) {
    auto pts = near_points(proj, n, -0.01, 0.05, 21);
    const Vec3 outside = proj.bounds().hi + Vec3::Constant(proj.bounds().diagonal());
    pts[n / 2] = outside, pts[n / 3] = -outside;
    const auto all = proj.closest_all(pts);
    ASSERT_EQ(all.size(), pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const MeshPoint r = proj.closest(pts[i]);
      ASSERT_EQ(all[i].face, r.face) << "point " << i << " of " << n;
      ASSERT_EQ(all[i].signed_distance, r.signed_distance) << "point " << i << " of " << n;
      ASSERT_EQ(all[i].point, r.point) << "point " << i << " of " << n;
    }
  }
}

TEST(MeshProjector, SignAgreesWithCgalSideTestOnCleanMeshes) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  for (const char* name : {"armadillo.off", "elephant.off", "fandisk.off", "knot1.off", "bunny00.off"}) {
    SCOPED_TRACE(name);
    const MeshProjector& proj = projector(name);
    ASSERT_TRUE(proj.report().clean()) << proj.report().summary();
    ASSERT_EQ(proj.sign_rule(), SignRule::pseudo_normal);
    SM sm;
    std::vector<SM::Vertex_index> vi;
    for (const auto& v : proj.mesh().vertices) vi.push_back(sm.add_vertex(K::Point_3(v.x(), v.y(), v.z())));
    for (const auto& f : proj.mesh().faces) sm.add_face(vi[f[0]], vi[f[1]], vi[f[2]]);
    CGAL::Side_of_triangle_mesh<SM, K> side(sm);
    const double diag = proj.bounds().diagonal();
    auto pts = near_points(proj, 3000, -0.02, 0.02, 31);
    const auto far = box_points(proj, 1000, 1.2, 32);
    pts.insert(pts.end(), far.begin(), far.end());
    int checked = 0, inside = 0;
    for (const auto& p : pts) {
      const MeshPoint r = proj.closest(p);
      if (std::abs(r.signed_distance) < 1e-9 * diag) continue;
      const auto s = side(K::Point_3(p.x(), p.y(), p.z()));
      ASSERT_NE(s, CGAL::ON_BOUNDARY);
      ASSERT_EQ(r.signed_distance < 0, s == CGAL::ON_BOUNDED_SIDE) << "p = " << p.transpose();
      ++checked, inside += r.signed_distance < 0;
    }
    EXPECT_GT(checked, 3900);
    EXPECT_GT(inside, 500);  // both sides were exercised
  }
}

TEST(MeshProjector, WindingNumberMatchesExactSumAndSide) {
  for (const char* name : {"elephant.off", "cow.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    const MeshProjector& proj = projector(name);
    const auto& m = proj.mesh();
    auto exact = [&](const Vec3& p) { return exact_winding_number(m, p); };
    auto pts = near_points(proj, 300, -0.03, 0.03, 41);
    const auto far = box_points(proj, 100, 3.0, 42);
    pts.insert(pts.end(), far.begin(), far.end());
    const bool closed = proj.report().closed();
    double worst = 0;
    for (const auto& p : pts) {
      const double w = proj.winding_number(p), we = exact(p);
      worst = std::max(worst, std::abs(w - we));
      ASSERT_NEAR(w, we, 1e-2) << "p = " << p.transpose();
      if (closed && !proj.report().self_intersecting()) {
        ASSERT_NEAR(we, std::round(we), 1e-6);
      }
      if (proj.sign_rule() == SignRule::winding_number) EXPECT_EQ(proj.closest(p).signed_distance < 0, w > 0.5);
    }
    ::testing::Test::RecordProperty("worst_winding_error", std::to_string(worst));
  }
  // Closed clean mesh: ~1 inside, ~0 outside, agreeing with the sign of z away from the surface.
  const MeshProjector& el = projector("elephant.off");
  for (const auto& p : near_points(el, 500, -0.02, 0.02, 43)) {
    const MeshPoint r = el.closest(p);
    if (std::abs(r.signed_distance) < 1e-3 * el.bounds().diagonal()) continue;
    EXPECT_NEAR(el.winding_number(p), r.signed_distance < 0 ? 1.0 : 0.0, 1e-2);
  }
  // Open mushroom: far away ~0; sign rule is the winding number.
  const MeshProjector& mush = projector("mushroom.off");
  EXPECT_EQ(mush.sign_rule(), SignRule::winding_number);
  for (const auto& p : box_points(mush, 50, 20.0, 44))
    if ((p - mush.bounds().center()).norm() > 3 * mush.bounds().diagonal()) EXPECT_NEAR(mush.winding_number(p), 0.0, 1e-2);
}

// cow and camel are closed, manifold and oriented but self-intersect: their side of z comes
// from per-face labels (an integer w just outside each face no other face cuts). It must agree
// with the exact O(F) winding number everywhere off the surface, including deep inside overlaps.
TEST(MeshProjector, SelfIntersectingClosedMeshesAgreeWithTheExactWindingNumber) {
  for (const char* name : {"cow.off", "camel.off"}) {
    SCOPED_TRACE(name);
    const MeshProjector& proj = projector(name);
    ASSERT_EQ(proj.sign_rule(), SignRule::winding_number);
    ASSERT_GT(proj.report().self_intersecting_faces.size(), 0u);
    ASSERT_LE(proj.report().self_intersecting_faces.size(), 2 * proj.report().self_intersecting_pairs);
    const auto& m = proj.mesh();
    auto exact = [&](const Vec3& p) { return exact_winding_number(m, p); };
    auto pts = near_points(proj, 1500, -0.02, 0.02, 51);
    const auto in_box = box_points(proj, 300, 1.0, 52);
    pts.insert(pts.end(), in_box.begin(), in_box.end());
    // Points next to the self-intersections, where the labels do not apply and w decides.
    const auto& faces_cut = proj.report().self_intersecting_faces;
    for (std::size_t i = 0; i < faces_cut.size(); i += 3) {
      const auto& f = m.faces[faces_cut[i]];
      const Vec3 c = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0;
      const Vec3 n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).normalized();
      pts.push_back(c + 1e-3 * proj.bounds().diagonal() * n);
      pts.push_back(c - 1e-3 * proj.bounds().diagonal() * n);
    }
    int inside = 0;
    for (const auto& p : pts) {
      const MeshPoint r = proj.closest(p);
      if (std::abs(r.signed_distance) < 1e-9 * proj.bounds().diagonal()) continue;
      const double we = exact(p);
      ASSERT_NEAR(we, std::round(we), 1e-6) << "closed mesh: w is an integer off the surface";
      ASSERT_EQ(r.signed_distance < 0, we > 0.5) << "p = " << p.transpose() << ", w = " << we;
      inside += we > 0.5;
    }
    EXPECT_GT(inside, 300);  // both sides are exercised
  }
}

TEST(MeshProjector, TiesGoToTheSmallestFaceIndex) {
  // Cube [-1, 1]^3, 12 triangles: its centre is at distance 1 from all six squares.
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const MeshProjector proj(m);
  ASSERT_TRUE(proj.report().clean()) << proj.report().summary();
  const MeshPoint c = proj.closest(Vec3::Zero());
  EXPECT_EQ(c.face, 0);
  EXPECT_EQ(c.ties, 6);
  EXPECT_DOUBLE_EQ(c.signed_distance, -1.0);
  const MeshPoint off = proj.closest(Vec3(0.1, 0.2, 0.5));
  EXPECT_EQ(off.ties, 1);
  EXPECT_NEAR(off.signed_distance, -0.5, 1e-15);
  EXPECT_GT(proj.closest(Vec3(3, 0.2, 0.1)).signed_distance, 0);
}

TEST(MeshProjector, RejectsBadInput) {
  EXPECT_THROW(MeshProjector(TriangleMesh{}), Error);
  const MeshProjector& proj = projector("elephant.off");
  EXPECT_THROW(proj.closest(Vec3(std::nan(""), 0, 0)), Error);
  EXPECT_THROW(proj.closest_all({Vec3::Zero(), Vec3(0, INFINITY, 0)}), Error);
}
