#pragma once
// Triangle mesh of an analytic surface that carries the surface's own (u, v) chart,
// so that a meshed egg has the paper's coordinates.
#include "strata/geometry/mesh.hpp"
#include "strata/geometry/surface.hpp"

namespace strata {

/// Closed, outward-oriented manifold mesh of s: n_u bands in u (>= 2) and n_v sectors in v (>= 3),
/// one vertex per pole. corner_uv holds the surface's (u, v): across the seam v is unwrapped
/// (a face's corners never jump by 2 pi; corner v lies in [-pi, pi]) and a pole corner takes the
/// mean v of the face's other two corners. uv_domain = s.domain(). Throws strata::Error on bad counts.
TriangleMesh tessellate(const Surface& s, int n_u, int n_v);

}  // namespace strata
