// The search of MeshProjector: every face that could be closer than an upper bound is found
// in the distance tree (Embree-built hierarchy of oriented boxes, see internal/distance_tree.hpp)
// and evaluated exactly in double; only the pruning bounds are float, with their rounding error
// subtracted.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>

#include "internal/mesh_projector_impl.hpp"

namespace strata {
namespace {

// Prefetches the cache lines of `count` objects at p (a 64-byte aligned type: exactly its lines).
template <class T>
void prefetch(const T* p, std::size_t count = 1) {
  const auto start = reinterpret_cast<std::uintptr_t>(p) & ~std::uintptr_t{63};
  constexpr std::size_t extra = alignof(T) % 64 == 0 ? 0 : 1;  // an unaligned run may straddle one more line
  const std::size_t lines = (count * sizeof(T) + 63) / 64 + extra;
  for (std::size_t l = 0; l < lines; ++l) __builtin_prefetch(reinterpret_cast<const char*>(start + 64 * l));
}

}  // namespace

void MeshProjector::Impl::search(const Vec3& p, double radius, std::vector<detail::Candidate>& near) const {
  // Best-first by stack: a node's children that can hold a face within reach are pushed
  // farthest first, so the nearest is opened next and `best` shrinks early; each entry keeps its
  // bound, re-checked on pop. Box and face bounds are float with their rounding error
  // subtracted (distance_tree.hpp), `slack` covers the comparison with the double distance:
  // no face that could be closer is cut.
  struct Entry {
    int code;  ///< >= 0: wide node; < 0: leaf (~code = its LeafBlock)
    float lb;  ///< lower bound of the distance to its faces
  };
  std::array<Entry, 64 * detail::kLanes> stack;  // < kLanes pending siblings per level, depth <= 48
  int top = 0;
  double best = radius;
  const double slack = 1e-13 * ((p - tree.origin).norm() + radius + diag);
  auto reach = [&] { return best + tie_tol + slack; };
  const Vec3 rel = p - tree.origin;
  const float q[3] = {static_cast<float>(rel.x()), static_cast<float>(rel.y()), static_cast<float>(rel.z())};
  const float q_scale = std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]);
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.lb > reach()) continue;
    if (e.code < 0) {
      const detail::LeafBlock& leaf = tree.leaves[~e.code];
      float lb[4];
      detail::leaf_lower_bounds(leaf, q, q_scale, lb);
      for (int k = 0; k < leaf.count; ++k) {
        if (lb[k] > reach()) continue;
        const detail::Candidate c = evaluate(p, leaf.begin + k);
        const double d = std::sqrt(c.d2);
        if (d > best + tie_tol) continue;
        near.push_back(c);
        if (d < best) {
          best = d;
          const double keep = d + tie_tol;
          std::erase_if(near, [&](const detail::Candidate& k) { return std::sqrt(k.d2) > keep; });
        }
      }
      continue;
    }
    const auto& n = tree.nodes[e.code];
    float lb[detail::kLanes];
    detail::wide_lower_bounds(n, q, q_scale, lb);
    const double r = reach();
    Entry kids[detail::kLanes];
    int m = 0;
    for (int k = 0; k < n.count; ++k) {
      if (lb[k] > r) continue;
      // Fetch what the pending entry will read (the nearest is opened next, the others soon): on
      // random queries memory latency, not arithmetic, is most of the cost. A leaf's triangles
      // are fetched with its bounds, long before its faces are evaluated.
      const int code = n.child[k];
      if (code >= 0) {
        prefetch(&tree.nodes[code]);
      } else {
        prefetch(&tree.leaves[~code]);
        prefetch(&tri[n.first_face[k]], 4);  // <= 4 faces (past the last one: harmless)
      }
      const Entry x{code, lb[k]};
      int i = m++;
      for (; i > 0 && kids[i - 1].lb < x.lb; --i) kids[i] = kids[i - 1];  // descending bound
      kids[i] = x;
    }
    for (int k = 0; k < m; ++k) stack[top++] = kids[k];
  }
}

void MeshProjector::Impl::build_grid() {
  // Cells of a box slightly larger than the mesh; each holds the face nearest its centre, whose
  // distance bounds the search of any query in the cell from above. A cell's face is found the
  // first time a query falls in it: points near the surface touch a small part of the 64^3 cells,
  // and finding them all up front cost more than 200k queries (armadillo: ~0.5 s of the setup).
  const Vec3 margin = Vec3::Constant(0.05 * diag);
  grid_lo = box.lo - margin;
  const Vec3 ext = (box.hi + margin) - grid_lo;
  // Finer cells start the search closer to the answer (armadillo near the surface: 5.4 -> 4.6
  // exact evaluations per query at 64 instead of 32); small meshes keep the cheaper grid.
  const double cells_per_axis = faces.size() >= 4096 ? 64.0 : 32.0;
  const double cell = ext.maxCoeff() / cells_per_axis;
  for (int k = 0; k < 3; ++k) grid_dims[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / cell)));
  grid_cell = Vec3::Constant(cell);
  const int n = grid_dims[0] * grid_dims[1] * grid_dims[2];
  grid_face = std::make_unique<std::atomic<int>[]>(n);
  for (int i = 0; i < n; ++i) grid_face[i].store(kUnknownCell, std::memory_order_relaxed);
}

int MeshProjector::Impl::nearest_to_cell_centre(int i) const {
  const int ix = i % grid_dims[0], iy = (i / grid_dims[0]) % grid_dims[1], iz = i / (grid_dims[0] * grid_dims[1]);
  const Vec3 c = grid_lo + Vec3(ix + 0.5, iy + 0.5, iz + 0.5).cwiseProduct(grid_cell);
  thread_local std::vector<detail::Candidate> near;
  near.clear();
  const detail::Candidate start = evaluate(c, 0);  // any face: a finite bound that the search shrinks
  near.push_back(start);
  search(c, std::sqrt(start.d2), near);
  int best = near.front().face;
  double bd = near.front().d2;
  for (const auto& k : near)
    if (k.d2 < bd || (k.d2 == bd && k.face < best)) bd = k.d2, best = k.face;  // deterministic: the same on every thread
  return best;
}

int MeshProjector::Impl::grid_guess(const Vec3& p) const {
  int idx[3];
  for (int k = 0; k < 3; ++k) {
    const double t = (p[k] - grid_lo[k]) / grid_cell[k];
    idx[k] = t <= 0 ? 0 : t >= grid_dims[k] - 1 ? grid_dims[k] - 1 : static_cast<int>(t);
  }
  const int i = idx[0] + grid_dims[0] * (idx[1] + grid_dims[1] * idx[2]);
  // Two threads may find the same cell at once; both store the same face.
  int f = grid_face[i].load(std::memory_order_relaxed);
  if (f == kUnknownCell) grid_face[i].store(f = nearest_to_cell_centre(i), std::memory_order_relaxed);
  return f;
}

}  // namespace strata
