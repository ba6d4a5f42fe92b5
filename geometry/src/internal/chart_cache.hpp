#pragma once
// Disk parameterisations kept in a folder between runs. Computing one is most of a large mesh's
// setup (armadillo, 52k faces: seam, sparse LU, check: about half of `strata project` on 200k
// points); the corners of the same mesh are the same doubles every time, so a run keeps them in
// `folder` under a hash of the mesh and the next run reads them instead. Best effort: a missing,
// unreadable, foreign, damaged (checksum) or other-build (fingerprint) file is a miss, a failed
// write is ignored.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata::detail {

using CornerUv = std::vector<std::array<Vec2, 3>>;

/// The corners stored for `mesh` in `folder`, if any: exactly as stored, whole and undamaged (a
/// checksum), and written by a strata built from the same sources, compiler and flags (the
/// fingerprint of geometry/CMakeLists.txt), so that they passed this build's bijectivity check
/// before they were stored and are what this build would compute.
std::optional<CornerUv> load_cached_parameterization(const std::string& folder, const TriangleMesh& mesh);

/// Stores `corner_uv` (one triple per face of `mesh`, checked bijective on the default domain) in
/// `folder`, created if needed; written under a temporary name and renamed, so that a concurrent
/// run reads a whole file or none.
void store_cached_parameterization(const std::string& folder, const TriangleMesh& mesh, const CornerUv& corner_uv);

/// The chart of corners that passed MeshChart::check with this build before (no second check).
struct CheckedChart {
  static MeshChart make(CornerUv corner_uv, const ChartDomain& domain);
};

}  // namespace strata::detail
