// Winding number by counting crossings, for queries near self-intersections of a closed,
// manifold, oriented mesh (where face labels do not apply). From a reference point r whose w is
// known (just outside a labelled face near the foot), w(p) = w(r) + the signed number of faces
// the segment r -> p crosses (+1 entering a face against its normal). Crossings are decided
// with CGAL's exact orientation predicate; a segment that touches an edge, a vertex or a face
// plane at an end is degenerate and the caller evaluates w instead.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>

#include "internal/mesh_projector_impl.hpp"

namespace strata {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void MeshProjector::Impl::build_crossing_references() {
  crossing_reference.clear();
  if (side_label.empty()) return;
  const std::size_t nf = faces.size();
  crossing_reference.assign(nf, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t g = 0; g < nf; ++g) {
    if (side_label[g] == kNoLabel) continue;
    const auto& fv = faces[g];
    if (vertex_labelled[fv[0]] && vertex_labelled[fv[1]] && vertex_labelled[fv[2]]) continue;  // not near a cut
    // The label is w just outside g, so r must be there.
    for (double h = 1e-6 * diag; h > 1e-12 * diag; h *= 1e-2)
      if (const auto r = point_just_outside(static_cast<int>(g), h)) {
        crossing_reference[g] = *r;
        break;
      }
  }
}

std::optional<int> MeshProjector::Impl::winding_by_crossings(const Vec3& p, int foot_face) const {
  if (crossing_reference.empty()) return std::nullopt;
  int g = -1;  // a labelled face with a reference point, sharing a vertex with the foot face
  for (int v : faces[foot_face]) {
    for (int i = vf_start[v]; i < vf_start[v + 1] && g < 0; ++i)
      if (!std::isnan(crossing_reference[vf_faces[i]].x())) g = vf_faces[i];
    if (g >= 0) break;
  }
  if (g < 0) return std::nullopt;
  const Vec3 r = crossing_reference[g];
  const Point P = point(p), R = point(r);
  // Candidate faces: every face within |r - p| / 2 of the midpoint (the segment's ball).
  const Vec3 mid = 0.5 * (p + r);
  const double radius = 0.5 * (r - p).norm() * (1 + 1e-9) + 1e-13 * ((mid - tree.origin).norm() + diag);
  const Vec3 rel = mid - tree.origin;
  const float q[3] = {static_cast<float>(rel.x()), static_cast<float>(rel.y()), static_cast<float>(rel.z())};
  const float q_scale = std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]);
  int w = side_label[g];
  std::array<int, 64 * detail::kLanes> stack;  // < kLanes pending siblings per level, depth <= 48
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int code = stack[--top];
    if (code < 0) {
      const detail::LeafBlock& leaf = tree.leaves[~code];
      float lb[4];
      detail::leaf_lower_bounds(leaf, q, q_scale, lb);
      for (int k = 0; k < leaf.count; ++k) {
        if (lb[k] > radius) continue;
        const auto& t = tri[leaf.begin + k];
        const Point A = point(t[0]), B = point(t[1]), C = point(t[2]);
        const auto op = CGAL::orientation(A, B, C, P), orr = CGAL::orientation(A, B, C, R);
        if (op == CGAL::COPLANAR || orr == CGAL::COPLANAR) return std::nullopt;
        if (op == orr) continue;  // both ends on one side of the plane
        const auto e0 = CGAL::orientation(P, R, A, B), e1 = CGAL::orientation(P, R, B, C),
                   e2 = CGAL::orientation(P, R, C, A);
        if (e0 == CGAL::COPLANAR || e1 == CGAL::COPLANAR || e2 == CGAL::COPLANAR) return std::nullopt;
        if (e0 == e1 && e1 == e2) w += orr == CGAL::POSITIVE ? 1 : -1;  // r -> p enters against the normal
      }
      continue;
    }
    const auto& n = tree.nodes[code];
    float lb[detail::kLanes];
    detail::wide_lower_bounds(n, q, q_scale, lb);
    for (int k = 0; k < n.count; ++k)
      if (lb[k] <= radius) stack[top++] = n.child[k];
  }
  return w;
}

}  // namespace strata
