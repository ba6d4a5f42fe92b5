// build_distance_tree: Embree's SAH builder (rtcBuildBVH, user node layout) makes the
// hierarchy; it is then flattened, every binary node gets a frame (its principal axes or the
// world's, the smaller box), and it is collapsed to 8-wide nodes whose child boxes share the
// one of those frames that boxes them tightest; boxes are stored in float, rounded outward.
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <new>
#include <span>

#include "internal/distance_tree.hpp"
#include "strata/geometry/error.hpp"

namespace strata::detail {
namespace {

constexpr unsigned kMaxLeaf = 4;  // faces per leaf: a leaf test is a few exact triangle distances
constexpr float kWorld[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // the world axes as a frame (row-major)

// The binary tree as Embree builds it, flattened (siblings adjacent), and the frame of each node.
struct BinaryNode {
  int child = -1;          // first of two adjacent children; -1 for a leaf
  int begin = 0, end = 0;  // faces [begin, end) in tree order
};
struct NodeFrame {
  float axes[9];  // rows: the node's principal axes or the world's, in float
  double size;    // sum of the half extents of the node's box in that frame: ranks children when collapsing
};
struct BinaryTree {
  std::vector<BinaryNode> nodes;
  std::vector<int> order;
};

struct BuildNode {
  bool leaf;
};
struct BuildInner : BuildNode {
  BuildNode* child[2];
  unsigned count;
};
struct BuildLeaf : BuildNode {
  unsigned count;
  unsigned prim[kMaxLeaf];
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildInner), 16)) BuildInner;
  n->leaf = false;
  n->count = 0;
  n->child[0] = n->child[1] = nullptr;
  return n;
}

void set_children(void* node, void** children, unsigned int count, void*) {
  auto* n = static_cast<BuildInner*>(node);
  n->count = count;
  for (unsigned k = 0; k < count && k < 2; ++k) n->child[k] = static_cast<BuildNode*>(children[k]);
}

void set_bounds(void*, const RTCBounds**, unsigned int, void*) {}  // boxes are fitted in double afterwards

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildLeaf), 16)) BuildLeaf;
  n->leaf = true;
  n->count = static_cast<unsigned>(std::min<size_t>(count, kMaxLeaf));
  for (unsigned k = 0; k < n->count; ++k) n->prim[k] = prims[k].primID;
  return n;
}

void flatten(const BuildNode* b, int index, BinaryTree& tree) {
  tree.nodes[index].begin = static_cast<int>(tree.order.size());
  if (b->leaf) {
    const auto* l = static_cast<const BuildLeaf*>(b);
    for (unsigned k = 0; k < l->count; ++k) tree.order.push_back(static_cast<int>(l->prim[k]));
  } else {
    const auto* n = static_cast<const BuildInner*>(b);
    if (n->count == 1) {  // a single child carries no bound of its own
      flatten(n->child[0], index, tree);
      return;
    }
    const int c = static_cast<int>(tree.nodes.size());
    tree.nodes.resize(c + 2);
    tree.nodes[index].child = c;
    flatten(n->child[0], c, tree);
    flatten(n->child[1], c + 1, tree);
  }
  tree.nodes[index].end = static_cast<int>(tree.order.size());
}

// The smallest and largest coordinates of points (in double), and the padded half extents.
struct Extent {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  void add(const Vec3& y) { lo = lo.cwiseMin(y), hi = hi.cwiseMax(y); }
  Vec3 half(double pad) const { return 0.5 * (hi - lo) + Vec3::Constant(pad); }
};

// Padded half extents (in double) of the points' box along the rows of `axes`; the returned
// product of the extents ranks candidate frames.
double fit(std::span<const Vec3> pts, const Eigen::Matrix3d& axes, double pad, Vec3& half) {
  Extent e;
  for (const auto& v : pts) e.add(axes * v);
  half = e.half(pad);
  return half.prod();
}

float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The faces' vertices relative to the origin, three per face in tree order: every node's
// vertices are one contiguous run (a span instead of a gathered copy per node and per lane).
struct TreeVertices {
  std::vector<Vec3> v;
  TreeVertices(const std::vector<std::array<Vec3, 3>>& tri, const std::vector<int>& order, const Vec3& origin)
      : v(3 * order.size()) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = tri[order[i]][k] - origin;
    });
  }
  std::span<const Vec3> of(const BinaryNode& node) const {
    return {v.data() + 3 * node.begin, 3 * static_cast<std::size_t>(node.end - node.begin)};
  }
};

// What a node's frame is chosen from: the count, mean and scatter (sum of (v - mean)(v - mean)^T,
// six distinct entries) of its vertices, and their world-axes box. A leaf's are summed from its
// points; an inner node's are merged from its two children's in O(1) (Chan, Golub and LeVeque's
// pairwise update, as stable as the two-pass sums it replaces), so that the frames cost O(n) point
// visits in all instead of the mean and covariance passes over every node's vertices (O(n log n)).
struct Moments {
  double n = 0;
  Vec3 mean = Vec3::Zero();
  double xx = 0, yx = 0, zx = 0, yy = 0, zy = 0, zz = 0;
  Extent world;
};

Moments moments_of(std::span<const Vec3> pts) {
  Moments m;
  for (const auto& v : pts) m.mean += v, m.world.add(v);
  m.n = static_cast<double>(pts.size());
  m.mean /= m.n;
  for (const auto& v : pts) {
    const Vec3 d = v - m.mean;
    m.xx += d.x() * d.x(), m.yx += d.y() * d.x(), m.zx += d.z() * d.x();
    m.yy += d.y() * d.y(), m.zy += d.z() * d.y(), m.zz += d.z() * d.z();
  }
  return m;
}

Moments merged(const Moments& a, const Moments& b) {
  Moments m;
  m.n = a.n + b.n;
  const Vec3 d = b.mean - a.mean;
  m.mean = a.mean + d * (b.n / m.n);
  const double w = a.n * b.n / m.n;
  m.xx = a.xx + b.xx + w * d.x() * d.x(), m.yx = a.yx + b.yx + w * d.y() * d.x();
  m.zx = a.zx + b.zx + w * d.z() * d.x(), m.yy = a.yy + b.yy + w * d.y() * d.y();
  m.zy = a.zy + b.zy + w * d.z() * d.y(), m.zz = a.zz + b.zz + w * d.z() * d.z();
  m.world.lo = a.world.lo.cwiseMin(b.world.lo), m.world.hi = a.world.hi.cwiseMax(b.world.hi);
  return m;
}

// The node's frame: its principal axes (from its moments) or the world's, whichever gives the
// smaller box; one pass over its vertices fits the principal box. It is a candidate for the shared
// frame of a wide node (fit_wide_node fits the stored boxes).
NodeFrame fit_node(std::span<const Vec3> pts, const Moments& m, double pad) {
  Eigen::Matrix3d cov;
  cov << m.xx, m.yx, m.zx, m.yx, m.yy, m.zy, m.zx, m.zy, m.zz;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Vec3 half = m.world.half(pad);  // the identity frame's box: the world box, exactly
  double volume = half.prod();
  // The closed-form 3x3 solver (the iterative one was most of fit_node once the moments were
  // merged), its first two axes made orthonormal by Gram-Schmidt and the third their cross
  // product: the queries' bounds need an orthonormal frame (to 1e-6 in float), not exact
  // eigenvectors. If the two are (nearly) parallel, the iterative solver decides as before.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Matrix3d principal = eig.eigenvectors().transpose();
  bool ok = eig.info() == Eigen::Success && principal.allFinite();
  if (ok) {
    const Vec3 v0 = principal.row(0).transpose(), v1 = principal.row(1).transpose();
    const Vec3 r0 = v0.normalized(), r1 = v1 - v1.dot(r0) * r0;
    ok = std::abs(v0.norm() - 1) < 1e-6 && r1.norm() > 0.5;
    if (ok) principal.row(0) = r0.transpose(), principal.row(1) = r1.normalized().transpose();
  }
  if (!ok) {
    eig.compute(cov);
    ok = eig.info() == Eigen::Success;
    principal = eig.eigenvectors().transpose();
  }
  if (ok) {
    principal.row(2) = principal.row(0).cross(principal.row(1));
    Vec3 h2;
    const double v2 = fit(pts, principal, pad, h2);
    if (v2 < volume) axes = principal, half = h2, volume = v2;
  }
  NodeFrame out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.axes[3 * r + c] = static_cast<float>(axes(r, c));
  out.size = half.sum();
  return out;
}

// What fitting boxes needs besides the hierarchy.
struct Fitting {
  const TreeVertices& vertices;
  double pad;
  std::span<const Vec3> points(const BinaryNode& node) const { return vertices.of(node); }
};

// Fills lanes [0, count) of `node` with the boxes of the point sets in the frame `axes` (float
// values, taken as exact: centres rounded to float, extents computed against them in double and
// rounded up) and returns the sum of their volumes, which ranks candidate frames.
double fill_lanes(WideNode& node, const float axes[9], const std::vector<std::span<const Vec3>>& lanes, double pad) {
  Eigen::Matrix3d a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) = axes[3 * r + c];
  double volume = 0;
  for (std::size_t k = 0; k < lanes.size(); ++k) {
    Extent e;
    for (const auto& v : lanes[k]) e.add(a * v);
    const Vec3 mid = 0.5 * (e.lo + e.hi);
    const float c[3] = {static_cast<float>(mid.x()), static_cast<float>(mid.y()), static_cast<float>(mid.z())};
    // The largest |y - c| over the points is at lo or hi (y -> y - c rounded is monotone), so this
    // equals, bit for bit, a second pass over the points measuring it against c.
    double reach[3];
    for (int r = 0; r < 3; ++r) reach[r] = std::max(std::abs(e.lo[r] - c[r]), std::abs(e.hi[r] - c[r]));
    float h[3];
    for (int r = 0; r < 3; ++r) h[r] = round_up(reach[r] * (1 + 1e-12) + pad);
    node.cx[k] = c[0], node.cy[k] = c[1], node.cz[k] = c[2];
    node.hx[k] = h[0], node.hy[k] = h[1], node.hz[k] = h[2];
    volume += double(h[0]) * h[1] * h[2];
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) node.a[c][r] = axes[3 * r + c];
  for (int c = 0; c < 3; ++c) node.a[c][3] = 0;
  for (std::size_t k = lanes.size(); k < static_cast<std::size_t>(kLanes); ++k) {  // unused lanes repeat the first box
    node.cx[k] = node.cx[0], node.cy[k] = node.cy[0], node.cz[k] = node.cz[0];
    node.hx[k] = node.hx[0], node.hy[k] = node.hy[0], node.hz[k] = node.hz[0];
  }
  return volume;
}

// The node's shared frame: of the world axes, the frame fitted to the whole node and the frames
// fitted to each child, the one whose child boxes have the least total volume.
void fit_wide_node(WideNode& node, const std::vector<int>& kids, int parent, const BinaryTree& bin,
                   const std::vector<NodeFrame>& node_frames, const Fitting& fitting) {
  std::vector<std::span<const Vec3>> lanes;
  for (int kid : kids) lanes.push_back(fitting.points(bin.nodes[kid]));
  std::vector<const float*> frames{node_frames[parent].axes};
  for (int kid : kids) frames.push_back(node_frames[kid].axes);
  frames.push_back(kWorld);
  // fill_lanes rewrites every box and the frame, so one trial node serves all frames and is copied
  // only when it wins (copying ~320 bytes per frame was a few per cent of the build).
  // Large lanes are ranked on every stride-th vertex (at least kSample of them per lane: the lanes
  // are contiguous in tree order, so a stride samples the whole lane) and only the winner is
  // fitted to all of them; fitting up to ten frames to every vertex of a node was a quarter of the
  // projector's build. The boxes stay exact fits of their vertices; only the choice of frame is
  // estimated, so queries' answers cannot change.
  constexpr std::size_t kSample = 96;
  std::size_t most = 0;
  for (const auto& l : lanes) most = std::max(most, l.size());
  WideNode trial = node;
  double best_volume = std::numeric_limits<double>::infinity();
  if (most < 4 * kSample) {
    for (const float* f : frames) {
      const double v = fill_lanes(trial, f, lanes, fitting.pad);
      if (v < best_volume) best_volume = v, node = trial;
    }
    return;
  }
  std::vector<std::vector<Vec3>> sampled(lanes.size());
  std::vector<std::span<const Vec3>> sample_lanes;
  for (std::size_t k = 0; k < lanes.size(); ++k) {
    const std::size_t stride = std::max<std::size_t>(1, lanes[k].size() / kSample);
    for (std::size_t i = 0; i < lanes[k].size(); i += stride) sampled[k].push_back(lanes[k][i]);
    sample_lanes.emplace_back(sampled[k]);
  }
  const float* best = frames.front();
  for (const float* f : frames) {
    const double v = fill_lanes(trial, f, sample_lanes, fitting.pad);
    if (v < best_volume) best_volume = v, best = f;
  }
  fill_lanes(node, best, lanes, fitting.pad);
}

// What a wide node is made of: the binary node it collapses and the binary nodes of its lanes.
struct WideLayout {
  int binary = -1;
  std::vector<int> lanes;
};

// Collapses the binary subtree at b into wide node `w` (topology only; the boxes are fitted
// afterwards, in parallel): the children are the binary node's descendants obtained by
// repeatedly opening the inner child with the largest box, up to kLanes.
void collapse(const BinaryTree& bin, const std::vector<NodeFrame>& node_frames, int b, int w, DistanceTree& out,
              std::vector<WideLayout>& layout) {
  std::vector<int> kids{bin.nodes[b].child, bin.nodes[b].child + 1};
  while (kids.size() < static_cast<std::size_t>(kLanes)) {
    int open = -1;
    double widest = -1;
    for (std::size_t k = 0; k < kids.size(); ++k) {
      const double size = node_frames[kids[k]].size;
      if (bin.nodes[kids[k]].child >= 0 && size > widest) widest = size, open = static_cast<int>(k);
    }
    if (open < 0) break;
    const int c = bin.nodes[kids[open]].child;
    kids[open] = c;
    kids.push_back(c + 1);
  }
  WideNode node;
  node.count = static_cast<int>(kids.size());
  std::vector<std::pair<int, int>> inner;  // (lane, binary node) still to collapse
  for (int k = 0; k < node.count; ++k) {
    const auto& bn = bin.nodes[kids[k]];
    if (bn.child < 0) node.child[k] = ~(bn.begin << 3 | (bn.end - bn.begin));
    else inner.emplace_back(k, kids[k]);
  }
  for (int k = 0; k < kLanes; ++k) node.first_face[k] = 0;
  for (int k = node.count; k < kLanes; ++k) node.child[k] = -1;  // unused
  for (const auto& [k, c] : inner) {
    node.child[k] = static_cast<int>(out.nodes.size());
    out.nodes.emplace_back();
    layout.emplace_back();
  }
  out.nodes[w] = node;
  layout[w] = {b, std::move(kids)};
  for (const auto& [k, c] : inner) collapse(bin, node_frames, c, out.nodes[w].child[k], out, layout);
}

// The leaf's face bounds, fitted (in double) against the stored float centroid and normal.
LeafBlock make_leaf(const std::vector<std::array<Vec3, 3>>& tri, const std::vector<int>& order, int begin, int count,
                    double pad, const Vec3& origin) {
  LeafBlock b{};
  b.begin = begin, b.count = count;
  for (int k = 0; k < 4; ++k) {
    const auto& t = tri[order[begin + std::min(k, count - 1)]];  // unused lanes repeat a face
    const Vec3 c = (t[0] + t[1] + t[2]) / 3.0 - origin;
    const Vec3 nrm = (t[1] - t[0]).cross(t[2] - t[0]);
    const Vec3 n = nrm.norm() > 0 ? Vec3(nrm.normalized()) : Vec3::Zero();
    b.cx[k] = static_cast<float>(c.x()), b.cy[k] = static_cast<float>(c.y()), b.cz[k] = static_cast<float>(c.z());
    b.nx[k] = static_cast<float>(n.x()), b.ny[k] = static_cast<float>(n.y()), b.nz[k] = static_cast<float>(n.z());
    const Vec3 cf(b.cx[k], b.cy[k], b.cz[k]), nf(b.nx[k], b.ny[k], b.nz[k]);
    double t_max = 0, r_max = 0;
    for (const auto& v : t) {
      t_max = std::max(t_max, std::abs(nf.dot(v - origin - cf)));
      r_max = std::max(r_max, (v - origin - cf).norm());
    }
    b.t[k] = round_up(t_max * (1 + 1e-12) + pad);
    b.r[k] = round_up(r_max * (1 + 1e-12) + pad);
    for (int e = 0; e < 3; ++e) {
      // In-plane outward normal of edge (v_e, v_e+1); k_e is fitted against the float m_e, so the
      // face is on its inner side whatever the rounding (a degenerate face gets m = 0, k = 0).
      const Vec3 m = (t[(e + 1) % 3] - t[e]).cross(n);
      const Vec3 mu = m.norm() > 0 && n.norm() > 0 ? Vec3(m.normalized()) : Vec3::Zero();
      b.mx[e][k] = static_cast<float>(mu.x()), b.my[e][k] = static_cast<float>(mu.y()), b.mz[e][k] = static_cast<float>(mu.z());
      const Vec3 mf(b.mx[e][k], b.my[e][k], b.mz[e][k]);
      double k_max = -std::numeric_limits<double>::infinity();
      for (const auto& v : t) k_max = std::max(k_max, mf.dot(v - origin - cf));
      b.k[e][k] = round_up(k_max + 1e-12 * std::abs(k_max) + pad);
    }
  }
  return b;
}

}  // namespace

DistanceTree build_distance_tree(const std::vector<std::array<Vec3, 3>>& tri, void* device, double pad,
                                 const Vec3& origin) {
  const std::size_t nf = tri.size();
  if (nf >= (std::size_t{1} << 28)) throw Error("closest-point hierarchy: more than 2^28 faces are not supported");
  BinaryTree bin;
  bin.nodes.resize(1);
  bin.order.reserve(nf);
  std::vector<RTCBuildPrimitive> prims(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    Vec3 lo = tri[f][0].cwiseMin(tri[f][1]).cwiseMin(tri[f][2]);
    Vec3 hi = tri[f][0].cwiseMax(tri[f][1]).cwiseMax(tri[f][2]);
    auto& p = prims[f];
    p.lower_x = static_cast<float>(lo.x()), p.lower_y = static_cast<float>(lo.y()), p.lower_z = static_cast<float>(lo.z());
    p.upper_x = static_cast<float>(hi.x()), p.upper_y = static_cast<float>(hi.y()), p.upper_z = static_cast<float>(hi.z());
    p.geomID = 0;
    p.primID = static_cast<unsigned>(f);
  }
  if (nf <= kMaxLeaf) {
    for (std::size_t f = 0; f < nf; ++f) bin.order.push_back(static_cast<int>(f));
    bin.nodes[0].end = static_cast<int>(nf);
  } else {
    RTCBVH bvh = rtcNewBVH(static_cast<RTCDevice>(device));
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
    args.maxBranchingFactor = 2;
    args.maxDepth = 48;
    args.maxLeafSize = kMaxLeaf;
    args.intersectionCost = 0.3f;  // vs traversal cost 1: fuller leaves, fewer wide nodes per query
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = nf;
    args.primitiveArrayCapacity = nf;
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    const auto* root = static_cast<const BuildNode*>(rtcBuildBVH(&args));
    if (!root) {
      rtcReleaseBVH(bvh);
      throw Error("Embree: building the closest-point hierarchy failed (rtcBuildBVH)");
    }
    flatten(root, 0, bin);
    rtcReleaseBVH(bvh);  // frees every node the callbacks allocated
  }
  if (bin.order.size() != nf) throw Error("Embree: the closest-point hierarchy lost faces (rtcBuildBVH)");
  const TreeVertices vertices(tri, bin.order, origin);
  // Children come after their parent in bin.nodes, so one backward sweep merges every inner
  // node's moments from its children's; the leaves' are summed first, in parallel.
  std::vector<Moments> moments(bin.nodes.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bin.nodes.size(), 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (bin.nodes[i].child < 0) moments[i] = moments_of(vertices.of(bin.nodes[i]));
  });
  for (std::size_t i = bin.nodes.size(); i-- > 0;)
    if (const int c = bin.nodes[i].child; c >= 0) moments[i] = merged(moments[c], moments[c + 1]);
  std::vector<NodeFrame> node_frames(bin.nodes.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bin.nodes.size(), 16), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      node_frames[i] = fit_node(vertices.of(bin.nodes[i]), moments[i], pad);
  });
  DistanceTree tree;
  tree.origin = origin;
  tree.order = std::move(bin.order);
  tree.nodes.emplace_back();
  const Fitting fitting{vertices, pad};
  if (bin.nodes[0].child < 0) {  // a single leaf: one lane
    tree.nodes[0].count = 1;
    fill_lanes(tree.nodes[0], kWorld, {fitting.points(bin.nodes[0])}, pad);
    for (int k = 0; k < kLanes; ++k) tree.nodes[0].child[k] = ~(0 << 3 | static_cast<int>(nf));
  } else {
    tree.nodes.reserve(bin.nodes.size() / 2 + 1);
    std::vector<WideLayout> layout(1);  // parallel to tree.nodes
    collapse(bin, node_frames, 0, 0, tree, layout);
    // Fitting the boxes (each candidate frame against every lane's vertices) is most of the
    // build; the nodes are independent.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tree.nodes.size(), 8), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        fit_wide_node(tree.nodes[i], layout[i].lanes, layout[i].binary, bin, node_frames, fitting);
    });
  }
  // Leaf lanes carry first face << 3 | count until here; they now point at their LeafBlock.
  // Every binary leaf becomes one block, and a binary tree of n nodes has (n + 1) / 2 leaves:
  // growing the vector instead moved every block again (~8 % of MeshProjector's build).
  tree.leaves.reserve((bin.nodes.size() + 1) / 2);
  for (auto& n : tree.nodes)
    for (int k = 0; k < n.count; ++k)
      if (n.child[k] < 0) {
        const int code = ~n.child[k];
        tree.leaves.push_back(make_leaf(tri, tree.order, code >> 3, code & 7, pad, origin));
        n.child[k] = ~static_cast<int>(tree.leaves.size() - 1);
        n.first_face[k] = code >> 3;
      }
  return tree;
}

}  // namespace strata::detail
