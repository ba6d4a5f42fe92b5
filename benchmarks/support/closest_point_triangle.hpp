#pragma once
// The textbook closest point on a triangle (Ericson, "Real-Time Collision Detection",
// 5.1.5) — the same routine Embree's closest_point tutorial uses. Templated on the
// scalar so the raw-Embree competitor runs it in float (as a user would) and the
// brute-force reference runs it in double.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace strata::bench {

/// Closest point of triangle (a, b, c) to p, by Voronoi region of the vertices/edges/face.
template <class T>
Eigen::Matrix<T, 3, 1> closest_point_triangle(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Matrix<T, 3, 1>& a,
                                              const Eigen::Matrix<T, 3, 1>& b, const Eigen::Matrix<T, 3, 1>& c) {
  using V = Eigen::Matrix<T, 3, 1>;
  const V ab = b - a, ac = c - a, ap = p - a;
  const T d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V bp = p - b;
  const T d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const V cp = p - c;
  const T d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const T vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const T vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const T va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const T denom = T(1) / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace strata::bench
