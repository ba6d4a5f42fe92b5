// Spherical chart of a closed genus-0 mesh (docs/mesh-charts.md, "Spherical charts"): a
// spherical embedding of the vertices, then latitude and longitude as in a radial chart.
// The embedding: one face removed, Floater's mean-value map of the rest into the plane with
// that face's corners fixed on a triangle (an embedding for any triangulated disk: the weights
// are positive and the border convex), the inverse stereographic projection onto the unit
// sphere, then Moebius centring so that the mesh's area is spread over the whole sphere.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <cmath>
#include <map>
#include <numbers>

#include "charts/latitude_longitude.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Moebius centring: steps of the ball automorphism that moves half the area-weighted centre
// of mass to the origin, until the centre is this close to it (or kCentringSteps are done).
constexpr double kCentred = 1e-3;
constexpr int kCentringSteps = 400;

// The conformal automorphism of the unit ball taking a to the origin, on a unit vector x.
Vec3 moebius(const Vec3& a, const Vec3& x) {
  const double a2 = a.squaredNorm();
  const Vec3 d = x - a;
  const Vec3 y = (1 - a2) * d - d.squaredNorm() * a;
  return y / (1 - 2 * a.dot(x) + a2);
}

// The spherical embedding s (unit vectors, one per vertex) with face `outer` removed, or why
// there is none ("" on success).
std::string spherical_embedding(const TriangleMesh& mesh, std::size_t outer, std::vector<Vec3>& s) {
  const std::size_t nv = mesh.vertices.size(), nf = mesh.faces.size();
  std::vector<double> area(nv, 0.0);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    const double a = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    for (int v : t) area[static_cast<std::size_t>(v)] += a / 3;
  }
  // Unknowns: every vertex but the removed face's corners, which sit on a unit triangle in the
  // face's own order (so the disk keeps the mesh's orientation).
  std::vector<int> index(nv, -1);
  std::vector<Vec2> fixed(nv, Vec2::Zero());
  std::vector<char> is_fixed(nv, 0);
  for (int k = 0; k < 3; ++k) {
    const std::size_t v = static_cast<std::size_t>(mesh.faces[outer][k]);
    is_fixed[v] = 1;
    const double a = 2 * std::numbers::pi * k / 3;
    fixed[v] = Vec2(std::cos(a), std::sin(a));
  }
  int n = 0;
  std::vector<char> used(nv, 0);
  for (const auto& t : mesh.faces)
    for (int v : t) used[static_cast<std::size_t>(v)] = 1;
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v] && !is_fixed[v]) index[v] = n++;
  // Mean-value weights (Floater 2003): w_ij += tan(theta_i / 2) / |x_j - x_i| from each face at i.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(9 * nf);
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  for (std::size_t f = 0; f < nf; ++f) {
    if (f == outer) continue;
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = static_cast<std::size_t>(t[k]);
      if (index[i] < 0) continue;
      const std::size_t j = static_cast<std::size_t>(t[(k + 1) % 3]), l = static_cast<std::size_t>(t[(k + 2) % 3]);
      const Vec3 e1 = mesh.vertices[j] - mesh.vertices[i], e2 = mesh.vertices[l] - mesh.vertices[i];
      const double theta = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      const double tn = std::tan(0.5 * theta);
      for (const auto& [other, len] : {std::pair{j, e1.norm()}, std::pair{l, e2.norm()}}) {
        const double w = tn / len;
        entries.emplace_back(index[i], index[i], w);
        if (index[other] >= 0) entries.emplace_back(index[i], index[other], -w);
        else rhs.row(index[i]) += w * fixed[other].transpose();
      }
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) {
    return "spherical chart: the mean-value system could not be factorised";
  }
  const Eigen::MatrixX2d plane = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !plane.allFinite()) {
    return "spherical chart: the mean-value system could not be solved";
  }
  // Inverse stereographic projection (the removed face becomes the cap around the north pole),
  // scaled so that the fixed corners land on the northern hemisphere.
  s.assign(nv, Vec3::Zero());
  const double scale = 2;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    const Vec2 p = scale * (is_fixed[v] ? fixed[v] : Vec2(plane.row(index[v]).transpose()));
    const double r2 = p.squaredNorm();
    s[v] = Vec3(2 * p.x(), 2 * p.y(), r2 - 1) / (r2 + 1);
  }
  // Moebius centring by area.
  double total = 0;
  for (std::size_t v = 0; v < nv; ++v) total += area[v];
  for (int step = 0; step < kCentringSteps; ++step) {
    Vec3 c = Vec3::Zero();
    for (std::size_t v = 0; v < nv; ++v) c += area[v] * s[v];
    c /= total;
    if (c.norm() < kCentred) break;
    for (std::size_t v = 0; v < nv; ++v)
      if (used[v]) s[v] = moebius(0.5 * c, s[v]).normalized();
  }
  // Orientation: the stereographic projection as written reverses it; faces must be
  // counter-clockwise seen from outside, as in a radial chart.
  double volume = 0;
  for (const auto& t : mesh.faces) volume += s[t[0]].dot(s[t[1]].cross(s[t[2]]));
  if (volume < 0)
    for (Vec3& p : s) p.x() = -p.x();
  // Exact: the origin lies strictly on the inner side of every face plane of the embedding
  // (local homeomorphism; the MeshChart check then proves the whole chart bijective).
  const K::Point_3 origin(0, 0, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    auto P = [&](int v) { return K::Point_3(s[v].x(), s[v].y(), s[v].z()); };
    if (CGAL::orientation(P(t[0]), P(t[1]), P(t[2]), origin) != CGAL::NEGATIVE) {
      return "spherical chart: the embedding folds at face " + std::to_string(f) +
             " in double precision (the mesh is too elongated for one spherical map)";
    }
  }
  return "";
}

// The face at the middle of a longest breadth-first path over the faces (two sweeps): the
// mean-value map squeezes a part the more edges it lies from the fixed face, so fixing a face
// in the middle of the mesh squeezes elongated parts (legs, limbs) least.
std::size_t central_face(const TriangleMesh& mesh) {
  const std::size_t nf = mesh.faces.size();
  std::map<std::pair<int, int>, std::vector<std::size_t>> edge_faces;
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) edge_faces[std::minmax(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3])].push_back(f);
  std::vector<std::vector<std::size_t>> adj(nf);
  for (const auto& [e, fs] : edge_faces)
    for (std::size_t a : fs)
      for (std::size_t b : fs)
        if (a != b) adj[a].push_back(b);
  std::vector<std::size_t> parent;
  auto sweep = [&](std::size_t from) {
    std::vector<char> seen(nf, 0);
    parent.assign(nf, nf);
    std::vector<std::size_t> queue{from};
    seen[from] = 1;
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (std::size_t g : adj[queue[q]])
        if (!seen[g]) seen[g] = 1, parent[g] = queue[q], queue.push_back(g);
    return queue.back();
  };
  const std::size_t a = sweep(0);
  const std::size_t b = sweep(a);
  std::vector<std::size_t> path{b};
  while (path.back() != a) path.push_back(parent[path.back()]);
  return path[path.size() / 2];
}

}  // namespace

ChartAttempt spherical_chart(const TriangleMesh& mesh, const MeshReport& report) {
  ChartAttempt out;
  if (!(report.closed() && report.manifold() && report.misoriented_edges == 0 && report.genus == 0 &&
        report.components == 1)) {
    out.reason = "a spherical chart needs a closed, manifold, consistently oriented mesh of genus 0 in one component (this one: " +
                 report.summary() + ")";
    return out;
  }
  if (report.degenerate_faces > 0) {
    out.reason = "a spherical chart needs faces of non-zero area (" + std::to_string(report.degenerate_faces) +
                 " are degenerate)";
    return out;
  }
  // The removed face: the central one, then the largest. Each embedding is tried with the polar
  // axis along z, x and y: a face that straddles a pole can flip in latitude/longitude (one
  // flipped triangle on fandisk and on armadillo with z alone).
  std::size_t largest = 0;
  double best = -1;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const double a = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    if (a > best) best = a, largest = f;
  }
  const std::size_t central = central_face(mesh);
  std::vector<std::size_t> outers{central};
  if (largest != central) outers.push_back(largest);
  for (const std::size_t outer : outers) {
    std::vector<Vec3> s;
    out.reason = spherical_embedding(mesh, outer, s);
    if (!out.reason.empty()) continue;
    for (int axis = 0; axis < 3; ++axis) {
      // A cyclic permutation of the coordinates is a rotation: the orientation is kept.
      std::vector<Vec3> d(s.size());
      for (std::size_t v = 0; v < s.size(); ++v) d[v] = Vec3(s[v][(axis + 1) % 3], s[v][(axis + 2) % 3], s[v][axis]);
      ChartAttempt a = latitude_longitude_chart(mesh, d, "spherical chart");
      if (!a.ok) {
        out.reason = a.reason;
        continue;
      }
      ChartCheck found;
      a.chart = MeshChart::if_bijective(a.corner_uv, a.domain, found);
      if (a.chart) return a;
      out.reason = "spherical chart: the latitude/longitude map is not bijective: " + found.summary();
    }
  }
  return out;
}

}  // namespace strata
