#pragma once
// Batch helpers around Object shared by the command line and the Python package, so that both
// accept the same mode names and report a bad row the same way.
#include <string>
#include <vector>

#include "strata/geometry/object.hpp"

namespace strata {

/// "closest" or "smooth"; throws strata::Error ("--mode must be 'closest' or 'smooth', not '...'").
ProjectionMode parse_projection_mode(const std::string& mode);

/// object.lift of every row, in order. A row that cannot be lifted throws strata::Error
/// "<source>: row <1-based row>: <lift's message>".
std::vector<Lifted> lift_all(const Object& object, const std::vector<SurfaceCoords>& coords, ProjectionMode mode,
                             const std::string& source);

}  // namespace strata
