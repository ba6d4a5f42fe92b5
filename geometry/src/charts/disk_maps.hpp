#pragma once
// Disk maps for the atlas's charts (implemented in parameterize.cpp, next to the one-chart
// disk parameterisation, whose CGAL set-up they share).
#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

/// Least-squares conformal map (CGAL LSCM_parameterizer_3, free border) of a topological disk,
/// scaled uniformly into [0, 1]^2. Not checked for bijectivity: constructing a MeshChart from it
/// does that (once), and throws if the double-precision map folds.
ChartAttempt conformal_disk_chart(const TriangleMesh& disk);

}  // namespace strata
