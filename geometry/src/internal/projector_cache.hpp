#pragma once
// Built projectors kept in a folder between runs, next to the chart cache (chart_cache.hpp). On a
// large mesh validation (CGAL's self-intersection test) and the projector's tree are most of the
// command line's setup (armadillo, 52k faces: ~0.3 s CPU of a 200k-point `strata project`); the
// same mesh gives the same report and the same arrays every time, so a run stores them under a
// hash of the mesh and the next run reads them instead.
//
// A file is used only if it is whole and undamaged (a checksum over all of it), was written by a
// strata built from the same sources with the same compiler, flags, CGAL and Embree (a fingerprint
// computed by CMake, geometry/CMakeLists.txt), holds exactly this mesh (vertices, faces and the
// triangulated-polygon count compared, not only hashed), and its arrays fit together (sizes, index
// ranges). Anything else is a miss: the caller builds the projector and stores it again. A failed
// write is ignored.
#include <optional>
#include <string>

#include "strata/geometry/mesh_projector.hpp"

namespace strata::detail {

struct ProjectorCache {
  /// The projector stored for `mesh` in `folder` (its validation report included), or nullopt.
  static std::optional<MeshProjector> load(const std::string& folder, const TriangleMesh& mesh);
  /// Stores `projector` in `folder` (created if needed), under a temporary name then renamed, so
  /// that a concurrent run reads a whole file or none; only meshes of 4096 faces or more.
  static void store(const std::string& folder, const MeshProjector& projector);
  /// The file `load` reads for `mesh` (for tests and for users who want to delete it).
  static std::string file_name(const TriangleMesh& mesh);
};

}  // namespace strata::detail
