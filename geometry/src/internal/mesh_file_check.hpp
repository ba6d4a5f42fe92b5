#pragma once
// A look at a mesh file's header before CGAL reads it: CGAL's OFF reader resizes its arrays
// to the counts the header declares, so a 100-byte file that promises 10^9 vertices would
// allocate gigabytes before failing.
#include <string>

namespace strata::detail {

/// Throws strata::Error if the vertex or face counts declared by an OFF or PLY header, or the
/// triangle count of a binary STL, need more bytes than the file has. `ext` is ".off", ".obj",
/// ".ply" or ".stl" (lower case); OBJ has no counts to check.
void check_declared_sizes(const std::string& path, const std::string& ext);

}  // namespace strata::detail
