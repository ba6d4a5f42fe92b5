#pragma once
// Disk maps for the atlas's charts (implemented in parameterize.cpp, next to the one-chart
// disk parameterisation, whose CGAL set-up they share).
#include <optional>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

/// Least-squares conformal map (CGAL LSCM_parameterizer_3, free border) of a topological disk,
/// scaled uniformly into [0, 1]^2. Not checked for bijectivity: constructing a MeshChart from it
/// does that (once), and throws if the double-precision map folds.
ChartAttempt conformal_disk_chart(const TriangleMesh& disk);

namespace detail {
/// MeshChart(corner_uv, domain, label), or none where that would throw, for callers that drop a
/// refused chart without its reason (the atlas): the check of a refused chart stops at the first
/// overlapping pair instead of counting them all. The same charts are accepted.
struct ChartOrNone {
  static std::optional<MeshChart> make(std::vector<std::array<Vec2, 3>> corner_uv, const ChartDomain& domain);
};

/// Whether some uv triangle from index `first` on overlaps another of `uv`: MeshChart::check's
/// separating-axis test and tolerances (not periodic), by a linear scan, without the pairs among
/// the first `first` (those of a chart that passed the check). What the atlas needs to try one
/// more face on a large chart without checking it all again.
bool overlaps_from(const std::vector<std::array<Vec2, 3>>& uv, std::size_t first);
}  // namespace detail

}  // namespace strata
