#pragma once
// Growing an atlas's charts on a mesh (docs/mesh-charts.md, "Atlas"): which faces each chart
// holds, before any (u, v) is computed.
#include <array>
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

/// Grows charts until every non-degenerate face lies within some chart's core radius or is a chart's seed.
/// Deterministic: farthest-point seeding from the first non-degenerate face.
std::vector<GrownChart> grow_charts(const TriangleMesh& mesh, const AtlasOptions& options);

}  // namespace strata::detail
