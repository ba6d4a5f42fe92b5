// Double-precision BVH for the exact queries. Embree's float BVH needs padded radii and a
// callback per candidate; for a query that starts from a tight upper bound (a descent from a
// nearby face), a small double BVH with exact boxes prunes almost everything at the top
// levels and evaluates only a handful of faces, with no float padding at all.
#include <algorithm>
#include <cmath>

#include "internal/mesh_projector_impl.hpp"

namespace strata {
namespace {

constexpr int kLeafSize = 4;

// Squared distance from p to the box [lo, hi] (0 inside).
inline double box_d2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    s += e * e;
  }
  return s;
}

}  // namespace

void MeshProjector::Impl::build_bvh() {
  const int nf = static_cast<int>(faces.size());
  bvh_faces.resize(nf);
  for (int f = 0; f < nf; ++f) bvh_faces[f] = f;
  std::vector<Vec3> centroid(nf);
  for (int f = 0; f < nf; ++f) centroid[f] = (tri[f][0] + tri[f][1] + tri[f][2]) / 3.0;
  bvh.clear();
  bvh.reserve(2 * (nf / kLeafSize + 1) + 1);
  bvh.emplace_back();
  // Explicit work list (node, begin, end): median split on the longest centroid axis.
  struct Work { int node, begin, end; };
  std::vector<Work> work{{0, 0, nf}};
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    Vec3 clo = lo, chi = hi;
    for (int i = w.begin; i < w.end; ++i) {
      const int f = bvh_faces[i];
      for (const auto& v : tri[f]) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      clo = clo.cwiseMin(centroid[f]), chi = chi.cwiseMax(centroid[f]);
    }
    bvh[w.node].lo = lo;
    bvh[w.node].hi = hi;
    if (w.end - w.begin <= kLeafSize) {
      bvh[w.node].first = w.begin;
      bvh[w.node].count = w.end - w.begin;
      continue;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int mid = (w.begin + w.end) / 2;
    std::nth_element(bvh_faces.begin() + w.begin, bvh_faces.begin() + mid, bvh_faces.begin() + w.end,
                     [&](int a, int b) { return centroid[a][axis] < centroid[b][axis]; });
    const int left = static_cast<int>(bvh.size());
    bvh.emplace_back();
    bvh.emplace_back();
    bvh[w.node].first = left;
    bvh[w.node].count = 0;
    work.push_back({left, w.begin, mid});
    work.push_back({left + 1, mid, w.end});
  }
}

void MeshProjector::Impl::bvh_query(const Vec3& p, double radius, std::vector<detail::Candidate>& near) const {
  double best = radius;
  // Rounding allowance of the box and disc lower bounds (relative error ~1e-16 of these magnitudes).
  const double slack = 1e-13 * (radius + (p - origin).norm() + diag);
  double lim = best + tie_tol + slack;
  struct Entry { int node; double d2; };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_d2(p, bvh[0].lo, bvh[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > lim * lim) continue;
    const detail::BvhNode& n = bvh[e.node];
    if (n.count == 0) {
      const detail::BvhNode& a = bvh[n.first];
      const detail::BvhNode& b = bvh[n.first + 1];
      const double da = box_d2(p, a.lo, a.hi), db = box_d2(p, b.lo, b.hi);
      // Push the farther child first so the nearer one is searched first (tightens best early).
      if (da <= db) {
        if (db <= lim * lim) stack[top++] = {n.first + 1, db};
        if (da <= lim * lim) stack[top++] = {n.first, da};
      } else {
        if (da <= lim * lim) stack[top++] = {n.first, da};
        if (db <= lim * lim) stack[top++] = {n.first + 1, db};
      }
      continue;
    }
    for (int i = n.first; i < n.first + n.count; ++i) {
      const int f = bvh_faces[i];
      if (lower_bound(p, f) > lim) continue;
      const detail::Candidate c = evaluate(p, f);
      if (c.d2 > lim * lim) continue;
      const double d = std::sqrt(c.d2);
      const double limit = best + tie_tol;
      if (d > limit) continue;
      near.push_back(c);
      if (d < best) {
        best = d;
        const double new_limit = d + tie_tol;
        std::erase_if(near, [&](const detail::Candidate& k) { return std::sqrt(k.d2) > new_limit; });
        lim = best + tie_tol + slack;
      }
    }
  }
}

}  // namespace strata
