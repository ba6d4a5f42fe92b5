#pragma once
// The checks of validate_mesh that throw (no faces, an index out of range, a coordinate that is
// not finite or above kMaxCoordinate), on their own: MeshProjector(TriangleMesh) runs them before
// it builds its tree beside the rest of the validation, which may then assume a well-formed mesh.
#include "strata/geometry/mesh.hpp"

namespace strata::detail {

/// Throws strata::Error with validate_mesh's messages; does nothing for a well-formed mesh.
void check_mesh_input(const TriangleMesh& mesh);

}  // namespace strata::detail
