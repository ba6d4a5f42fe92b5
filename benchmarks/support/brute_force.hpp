#pragma once
// Brute-force double-precision closest distance: the reference for the accuracy table.
#include <tbb/parallel_for.h>

#include <limits>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "support/closest_point_triangle.hpp"

namespace strata::bench {

/// Distance from every point to the mesh, by testing every face (in parallel over points).
inline std::vector<double> brute_force_distances(const TriangleMesh& m, const std::vector<Eigen::Vector3d>& pts) {
  std::vector<double> d(pts.size());
  tbb::parallel_for(std::size_t(0), pts.size(), [&](std::size_t i) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : m.faces) {
      const Eigen::Vector3d c =
          closest_point_triangle<double>(pts[i], m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      best = std::min(best, (pts[i] - c).squaredNorm());
    }
    d[i] = std::sqrt(best);
  });
  return d;
}

}  // namespace strata::bench
