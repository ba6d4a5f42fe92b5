#pragma once
// Seeded query points for the projection benchmarks: near-surface (surface point plus
// an offset along the face normal, uniform in [-1 %, +5 %] of the bounding-box diagonal),
// far (uniform in a box three times the bounding box) and coherent trajectories
// (small smooth steps that follow the surface at a slowly varying height).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "strata/geometry/mesh.hpp"

namespace strata::bench {

using Points = std::vector<Eigen::Vector3d>;

/// Bounding box of the vertices.
inline Box3 bounding_box(const TriangleMesh& m) {
  Box3 b;
  for (const auto& v : m.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

/// Unit face normal (counter-clockwise = outward), zero for a degenerate face.
inline Eigen::Vector3d face_normal(const TriangleMesh& m, int f) {
  const auto& t = m.faces[f];
  const Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
  const double l = n.norm();
  return l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero();
}

/// Uniformly distributed surface points (area-weighted face, uniform barycentric), with their faces.
inline std::vector<std::pair<Eigen::Vector3d, int>> surface_samples(const TriangleMesh& m, std::size_t n,
                                                                     std::mt19937& rng) {
  std::vector<double> area(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& t = m.faces[f];
    area[f] = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  std::discrete_distribution<int> pick(area.begin(), area.end());
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<std::pair<Eigen::Vector3d, int>> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int f = pick(rng);
    double a = u01(rng), b = u01(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const auto& t = m.faces[f];
    out.emplace_back((1 - a - b) * m.vertices[t[0]] + a * m.vertices[t[1]] + b * m.vertices[t[2]], f);
  }
  return out;
}

/// Near-surface points: surface point + h * face normal, h uniform in [-1 %, +5 %] of the diagonal.
inline Points near_points(const TriangleMesh& m, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  const double diag = bounding_box(m).diagonal();
  std::uniform_real_distribution<double> h(-0.01 * diag, 0.05 * diag);
  Points out;
  for (const auto& [x, f] : surface_samples(m, n, rng)) out.push_back(x + h(rng) * face_normal(m, f));
  return out;  // independent samples: already in random (shuffled) order
}

/// Far points: uniform in the box with the same centre and three times the extent.
inline Points far_points(const TriangleMesh& m, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  const Box3 b = bounding_box(m);
  const Eigen::Vector3d c = b.center(), e = 1.5 * (b.hi - b.lo);
  std::uniform_real_distribution<double> u(-1, 1);
  Points out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(c + Eigen::Vector3d(u(rng) * e.x(), u(rng) * e.y(), u(rng) * e.z()));
  return out;
}

/// Closest point on the mesh and the face holding it (the generator's oracle).
using ClosestFn = std::function<std::pair<Eigen::Vector3d, int>(const Eigen::Vector3d&)>;

/// A coherent trajectory: a fingertip sliding over the surface. Each step moves the foot point
/// by `step` (fraction of the diagonal) along a tangent direction that turns slowly at random,
/// and puts the point at height h(t) = diag * (0.02 + 0.03 sin(2 pi t / 2000)), in [-1 %, +5 %],
/// along the outward direction of the distance field (face normal when on the surface).
inline Points coherent_trajectory(const TriangleMesh& m, std::size_t n, double step, unsigned seed,
                                  const ClosestFn& closest) {
  std::mt19937 rng(seed);
  const double diag = bounding_box(m).diagonal();
  std::normal_distribution<double> turn(0, 0.05);  // radians per step
  auto start = surface_samples(m, 1, rng).front();
  Eigen::Vector3d x = start.first, nrm = face_normal(m, start.second);
  Eigen::Vector3d d = nrm.unitOrthogonal();
  Points out;
  out.reserve(n);
  for (std::size_t t = 0; t < n; ++t) {
    d = Eigen::AngleAxisd(turn(rng), nrm) * d;
    const Eigen::Vector3d q = x + step * diag * d;
    const auto [foot, f] = closest(q);
    const Eigen::Vector3d fn = face_normal(m, f);
    const Eigen::Vector3d off = q - foot;
    // Outward direction: the distance-field gradient, oriented by the face normal.
    Eigen::Vector3d g = off.norm() > 1e-9 * diag ? Eigen::Vector3d(off.normalized()) : fn;
    if (g.dot(fn) < 0) g = -g;
    const double h = diag * (0.02 + 0.03 * std::sin(2 * M_PI * double(t) / 2000.0));
    out.push_back(foot + h * g);
    x = foot;
    nrm = g;
    d = (d - d.dot(nrm) * nrm);
    if (d.norm() < 1e-12) d = nrm.unitOrthogonal();
    d.normalize();
  }
  return out;
}

}  // namespace strata::bench
