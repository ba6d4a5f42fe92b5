#pragma once
// Growing an atlas's charts on a mesh (docs/mesh-charts.md, "Atlas"): which faces each chart
// holds, before any (u, v) is computed.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_atlas.hpp"

namespace strata::detail {

/// One grown chart: a topological disk of faces (edge-connected through manifold, consistently
/// oriented edges only; no two faces meet at a vertex or edge except through the disk).
struct GrownChart {
  int seed = -1;                ///< the face it was grown from
  std::vector<int> faces;       ///< global face indices, in growth order (seed first)
  std::vector<double> distance; ///< geodesic estimate from the seed, per face (face-centroid paths)
  std::vector<char> core;       ///< per face: within the core radius with its whole vertex ring inside the chart
};

/// neighbours[f][k]: the face across edge k of f (faces[f][k] -> faces[f][(k + 1) % 3]) when that
/// edge has exactly two faces traversing it in opposite directions; -1 otherwise (border,
/// non-manifold or misoriented edge, which no chart crosses).
std::vector<std::array<int, 3>> manifold_neighbours(const TriangleMesh& mesh);

/// Grows an atlas's charts on one mesh (which must outlive it).
class ChartGrowth {
 public:
  ChartGrowth(const TriangleMesh& mesh, const AtlasOptions& options);
  ~ChartGrowth();
  /// Grows charts until every non-degenerate face f with todo[f] lies within some chart's core
  /// radius or is a chart's seed. Deterministic: farthest-point seeding from the first such face.
  /// Hands each chart to `take` as soon as it is grown (in seeding order, on the calling thread),
  /// so that the caller can map it while the next seed is found; returns how many there were.
  std::size_t cover(const std::vector<char>& todo, const std::function<void(GrownChart)>& take) const;
  /// The chart from `seed` with its radii scaled by `scale` (thread-safe).
  GrownChart grow(int seed, double scale) const;
  /// Zero-area face: in no chart.
  bool degenerate(int face) const;
  /// manifold_neighbours of the mesh (computed once).
  const std::vector<std::array<int, 3>>& neighbours() const;
  /// The faces around vertex v, ascending: [first, last).
  std::pair<const int*, const int*> faces_around(int v) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata::detail
