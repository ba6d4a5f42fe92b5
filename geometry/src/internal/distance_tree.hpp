#pragma once
// Bounding-volume hierarchy for exact closest-point search. Embree's SAH builder
// (rtcBuildBVH) decides a binary hierarchy, which is collapsed to 8 children per node; the
// child boxes of a node are oriented, in one frame chosen per node. Oriented boxes hug flat
// patches, so a query far above a surface prunes the patch beside its foot point, which
// axis-aligned float boxes (Embree's own scene BVH) cannot: that is where most of a point
// query's time goes.
#include <Eigen/Core>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata::detail {

inline constexpr int kLanes = 8;  ///< children per wide node (a multiple of 4: one SSE pass per 4)

/// A node of the 8-wide tree as queries read it: up to eight boxes in float that share one orthonormal
/// frame a (its rows are the axes: principal axes of the node, of a child, or the world's,
/// whichever boxes the children tightest), structure of arrays so that two SSE passes bound all eight. Each
/// box contains its subtree's triangles exactly: in frame coordinates y = a (x - origin) the
/// triangles lie in |y - centre| <= half componentwise, the extents rounded outward against the
/// stored floats. One frame per node instead of one per box keeps a node in five cache lines. Eight
/// lanes instead of four: 30 % fewer nodes per query (armadillo near the surface 17.8 -> 12.2), so a
/// random query waits on fewer dependent fetches.
struct alignas(64) WideNode {
  float cx[kLanes], cy[kLanes], cz[kLanes];  ///< box centres, frame coordinates
  float hx[kLanes], hy[kLanes], hz[kLanes];  ///< half extents along the frame's axes
  float a[3][4];              ///< frame by columns: a[c][r] = row r, column c (lane 3 unused)
  int child[kLanes];          ///< >= 0: wide node index; < 0: leaf, ~child = index of its LeafBlock
  int first_face[kLanes];     ///< a leaf lane's first face (tree order), so its triangles can be fetched early
  int count = 0;              ///< lanes in use (1..kLanes)
};

/// Lower bounds of the distance from q (relative to the tree's origin, in float; q_scale = |q|_1)
/// to the triangles of each lane of n. The float rounding error is bounded and subtracted:
/// with d = a q - centre, the error of the box distance is below 4e-6 (|q|_1 + |d|_1 + |half|_1)
/// (a q in float errs by < 4e-7 |q|_1), and the float frame is orthonormal to 1e-6, hence the
/// factor (1 - 4e-6).
inline void wide_lower_bounds(const WideNode& n, const float q[3], float q_scale, float out[kLanes]) {
#if defined(__SSE2__)
  const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
  const __m128 y = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(n.a[0]), _mm_set1_ps(q[0])),
                                         _mm_mul_ps(_mm_load_ps(n.a[1]), _mm_set1_ps(q[1]))),
                              _mm_mul_ps(_mm_load_ps(n.a[2]), _mm_set1_ps(q[2])));  // a q
  const __m128 y0 = _mm_shuffle_ps(y, y, 0x00), y1 = _mm_shuffle_ps(y, y, 0x55), y2 = _mm_shuffle_ps(y, y, 0xaa);
  const __m128 qs = _mm_set1_ps(q_scale);
  for (int l = 0; l < kLanes; l += 4) {
    const __m128 d0 = _mm_sub_ps(y0, _mm_load_ps(n.cx + l));
    const __m128 d1 = _mm_sub_ps(y1, _mm_load_ps(n.cy + l));
    const __m128 d2 = _mm_sub_ps(y2, _mm_load_ps(n.cz + l));
    const __m128 h0 = _mm_load_ps(n.hx + l), h1 = _mm_load_ps(n.hy + l), h2 = _mm_load_ps(n.hz + l);
    const __m128 a0 = _mm_andnot_ps(sign, d0), a1 = _mm_andnot_ps(sign, d1), a2 = _mm_andnot_ps(sign, d2);
    const __m128 o0 = _mm_max_ps(_mm_sub_ps(a0, h0), zero);
    const __m128 o1 = _mm_max_ps(_mm_sub_ps(a1, h1), zero);
    const __m128 o2 = _mm_max_ps(_mm_sub_ps(a2, h2), zero);
    const __m128 dist =
        _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(o0, o0), _mm_mul_ps(o1, o1)), _mm_mul_ps(o2, o2)));
    const __m128 scale = _mm_add_ps(_mm_add_ps(qs, _mm_add_ps(_mm_add_ps(a0, a1), a2)), _mm_add_ps(_mm_add_ps(h0, h1), h2));
    _mm_storeu_ps(out + l,
                  _mm_sub_ps(_mm_mul_ps(dist, _mm_set1_ps(1 - 4e-6f)), _mm_mul_ps(scale, _mm_set1_ps(4e-6f))));
  }
#else
  float y[3];
  for (int r = 0; r < 3; ++r) y[r] = n.a[0][r] * q[0] + n.a[1][r] * q[1] + n.a[2][r] * q[2];
  for (int k = 0; k < kLanes; ++k) {
    const float c[3] = {n.cx[k], n.cy[k], n.cz[k]}, h[3] = {n.hx[k], n.hy[k], n.hz[k]};
    float s = 0, scale = q_scale;
    for (int r = 0; r < 3; ++r) {
      const float d = std::abs(y[r] - c[r]);
      const float o = std::max(d - h[r], 0.0f);
      s += o * o;
      scale += d + h[r];
    }
    out[k] = std::sqrt(s) * (1 - 4e-6f) - 4e-6f * scale;
  }
#endif
}

/// A leaf's faces (at most 4, contiguous in tree order) with a float bound per face. Each face
/// lies in the slab |n . (x - c)| <= t, in the ball |x - c| <= r about its centroid c, and on the
/// inner side of its three edges: m_e . (x - c) <= k_e with m_e the in-plane outward unit normal of
/// edge e (c relative to the tree's origin; n unit, n and m zero for a degenerate face; t, r, k
/// fitted in double against the stored floats and rounded outward).
struct alignas(16) LeafBlock {
  float cx[4], cy[4], cz[4];
  float nx[4], ny[4], nz[4];
  float mx[3][4], my[3][4], mz[3][4];  ///< edge e of lane k: (mx[e][k], my[e][k], mz[e][k])
  float k[3][4];
  float t[4], r[4];
  int begin = 0, count = 0;  ///< faces [begin, begin + count) in tree order
};

/// Lower bounds of the distance from q (as in wide_lower_bounds) to each face of the leaf:
/// sqrt(a^2 + b^2) with a = max(0, |h| - t) (h the height over the face plane) and b the larger
/// of max(0, rho - r) (rho the in-plane distance to c) and max(0, max_e m_e . (q - c) - k_e) (how
/// far q lies beyond an edge line). The last term is the exact in-plane distance wherever the
/// closest point is inside the face or on an edge, so the bound is tight except beside a vertex.
/// Every term is taken at the edge of its float error (4e-6 (|q|_1 + |w|_1) + 1e-6 |w|, w = q - c),
/// and the factor (1 - 1e-6) covers the float n, m_e being orthonormal only to ~3e-7.
/// Lanes >= count are meaningless.
inline void leaf_lower_bounds(const LeafBlock& b, const float q[3], float q_scale, float out[4]) {
#if defined(__SSE2__)
  const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
  const __m128 wx = _mm_sub_ps(_mm_set1_ps(q[0]), _mm_load_ps(b.cx));
  const __m128 wy = _mm_sub_ps(_mm_set1_ps(q[1]), _mm_load_ps(b.cy));
  const __m128 wz = _mm_sub_ps(_mm_set1_ps(q[2]), _mm_load_ps(b.cz));
  auto dot = [&](const float* x, const float* y, const float* z) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(x), wx), _mm_mul_ps(_mm_load_ps(y), wy)),
                      _mm_mul_ps(_mm_load_ps(z), wz));
  };
  const __m128 h = _mm_andnot_ps(sign, dot(b.nx, b.ny, b.nz));
  const __m128 w = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(wx, wx), _mm_mul_ps(wy, wy)), _mm_mul_ps(wz, wz)));
  const __m128 w1 = _mm_add_ps(_mm_add_ps(_mm_andnot_ps(sign, wx), _mm_andnot_ps(sign, wy)), _mm_andnot_ps(sign, wz));
  const __m128 err = _mm_add_ps(_mm_mul_ps(_mm_add_ps(_mm_set1_ps(q_scale), w1), _mm_set1_ps(4e-6f)),
                                _mm_mul_ps(w, _mm_set1_ps(1e-6f)));
  const __m128 wl = _mm_max_ps(_mm_sub_ps(w, err), zero), hu = _mm_add_ps(h, err);
  const __m128 rho = _mm_sqrt_ps(_mm_max_ps(_mm_sub_ps(_mm_mul_ps(wl, wl), _mm_mul_ps(hu, hu)), zero));
  __m128 beyond = _mm_sub_ps(dot(b.mx[0], b.my[0], b.mz[0]), _mm_load_ps(b.k[0]));
  for (int e = 1; e < 3; ++e)
    beyond = _mm_max_ps(beyond, _mm_sub_ps(dot(b.mx[e], b.my[e], b.mz[e]), _mm_load_ps(b.k[e])));
  const __m128 a = _mm_max_ps(_mm_sub_ps(_mm_sub_ps(h, err), _mm_load_ps(b.t)), zero);
  const __m128 c = _mm_max_ps(_mm_max_ps(_mm_sub_ps(rho, _mm_load_ps(b.r)), _mm_sub_ps(beyond, err)), zero);
  _mm_storeu_ps(out, _mm_mul_ps(_mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(a, a), _mm_mul_ps(c, c))), _mm_set1_ps(1 - 1e-6f)));
#else
  for (int k = 0; k < 4; ++k) {
    const float wx = q[0] - b.cx[k], wy = q[1] - b.cy[k], wz = q[2] - b.cz[k];
    const float h = std::abs(b.nx[k] * wx + b.ny[k] * wy + b.nz[k] * wz);
    const float w = std::sqrt(wx * wx + wy * wy + wz * wz);
    const float err = 4e-6f * (q_scale + std::abs(wx) + std::abs(wy) + std::abs(wz)) + 1e-6f * w;
    const float wl = std::max(w - err, 0.0f), hu = h + err;
    const float rho = std::sqrt(std::max(wl * wl - hu * hu, 0.0f));
    float beyond = -INFINITY;
    for (int e = 0; e < 3; ++e)
      beyond = std::max(beyond, b.mx[e][k] * wx + b.my[e][k] * wy + b.mz[e][k] * wz - b.k[e][k]);
    const float a = std::max(h - err - b.t[k], 0.0f);
    const float c = std::max(std::max(rho - b.r[k], beyond - err), 0.0f);
    out[k] = std::sqrt(a * a + c * c) * (1 - 1e-6f);
  }
#endif
}

/// The hierarchy over a face set. Faces are renumbered so that every node covers a
/// contiguous range: order[i] is the input index of the i-th face in tree order.
struct DistanceTree {
  std::vector<WideNode> nodes;  ///< nodes[0] is the root
  std::vector<LeafBlock> leaves;
  Vec3 origin = Vec3::Zero();   ///< box and face centres are relative to it
  std::vector<int> order;
};

/// Builds the tree over the triangles (input order); `device` is an Embree RTCDevice.
/// Every box contains its triangles up to a padding of `pad` (absolute); packed nodes are
/// relative to `origin`.
DistanceTree build_distance_tree(const std::vector<std::array<Vec3, 3>>& tri, void* device, double pad,
                                 const Vec3& origin);

}  // namespace strata::detail
