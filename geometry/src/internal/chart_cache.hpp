#pragma once
// Disk parameterisations kept in a folder between runs. Computing one is most of a large mesh's
// setup (armadillo, 52k faces: seam, sparse LU, check: about half of `strata project` on 200k
// points); the corners of the same mesh are the same doubles every time, so a run keeps them in
// `folder` under a hash of the mesh and the next run reads them instead. Best effort: a missing,
// unreadable or foreign file is a miss, a failed write is ignored; what is read is checked again.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"

namespace strata::detail {

using CornerUv = std::vector<std::array<Vec2, 3>>;

/// The corners stored for `mesh` in `folder`, if any (exactly as stored: no check).
std::optional<CornerUv> load_cached_parameterization(const std::string& folder, const TriangleMesh& mesh);

/// Stores `corner_uv` (one triple per face of `mesh`) in `folder`, created if needed; written under a
/// temporary name and renamed, so that a concurrent run reads a whole file or none.
void store_cached_parameterization(const std::string& folder, const TriangleMesh& mesh, const CornerUv& corner_uv);

}  // namespace strata::detail
