#pragma once
// Internal: the latitude/longitude chart of a mesh whose vertices are given directions from a
// centre (radial charts: the vertices themselves; spherical charts: a spherical embedding).
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

/// Corner (u, v) = (latitude, longitude) of each face's vertex directions, seam faces unwrapped,
/// pole faces bounded by the pole line (docs/mesh-charts.md); `what` names the chart in reasons.
/// Not checked for bijectivity (the MeshChart constructor does that).
ChartAttempt latitude_longitude_chart(const TriangleMesh& mesh, const std::vector<Vec3>& directions,
                                      const std::string& what);

}  // namespace strata
