#pragma once
// Closest point on a triangle in double precision (Ericson, "Real-Time Collision
// Detection", 5.1.5), with barycentric coordinates and the feature (face, edge,
// vertex) that holds the point; the feature decides which pseudo-normal gives the sign.
#include <Eigen/Geometry>

#include <algorithm>

#include "strata/geometry/types.hpp"

namespace strata::detail {

/// Which part of triangle (a, b, c) holds the closest point.
enum class Feature : unsigned char { face, edge_ab, edge_bc, edge_ca, vertex_a, vertex_b, vertex_c };

struct TrianglePoint {
  Vec3 point;
  Vec3 bary;  ///< weights of a, b, c
  Feature feature;
};

/// Closest point of segment [a, b] to p as the parameter t in [0, 1].
inline double segment_parameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

/// Degenerate (collinear) triangle: the closest of its three edges.
inline TrianglePoint closest_on_degenerate(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double t0 = segment_parameter(p, a, b), t1 = segment_parameter(p, b, c), t2 = segment_parameter(p, c, a);
  const Vec3 x0 = a + t0 * (b - a), x1 = b + t1 * (c - b), x2 = c + t2 * (a - c);
  const double e0 = (p - x0).squaredNorm(), e1 = (p - x1).squaredNorm(), e2 = (p - x2).squaredNorm();
  if (e0 <= e1 && e0 <= e2) return {x0, Vec3(1 - t0, t0, 0), Feature::edge_ab};
  if (e1 <= e2) return {x1, Vec3(0, 1 - t1, t1), Feature::edge_bc};
  return {x2, Vec3(t2, 0, 1 - t2), Feature::edge_ca};
}

/// Closest point of triangle (a, b, c) to p. Exact region tests of Ericson's algorithm in double.
inline TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, Vec3(1, 0, 0), Feature::vertex_a};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, Vec3(0, 1, 0), Feature::vertex_b};
  const double vc = d1 * d4 - d3 * d2;
  // The edge branches divide by an edge's squared length (d1 - d3 = |ab|^2, ...): zero on a
  // triangle with a repeated vertex, where 0 / 0 gave a NaN point (found by fuzzing).
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    if (!(d1 - d3 > 0)) return closest_on_degenerate(p, a, b, c);
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Vec3(1 - v, v, 0), Feature::edge_ab};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, Vec3(0, 0, 1), Feature::vertex_c};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    if (!(d2 - d6 > 0)) return closest_on_degenerate(p, a, b, c);
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Vec3(1 - w, 0, w), Feature::edge_ca};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    if (!((d4 - d3) + (d5 - d6) > 0)) return closest_on_degenerate(p, a, b, c);
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Vec3(0, 1 - w, w), Feature::edge_bc};
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) return closest_on_degenerate(p, a, b, c);  // zero-area triangle: no interior
  const double denom = 1.0 / sum;
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, Vec3(1 - v - w, v, w), Feature::face};
}

}  // namespace strata::detail
