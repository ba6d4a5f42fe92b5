// Box BVH for the smooth shell: prisms are not triangles, so Embree's triangle
// BVH does not fit; a small median-split tree over the prism boxes does.
#include <algorithm>
#include <limits>

#include "smooth_shell_detail.hpp"

namespace strata::smooth_detail {
namespace {

constexpr int kLeafSize = 4;

Box3 merge(const Box3& a, const Box3& b) {
  Box3 r;
  r.lo = a.lo.cwiseMin(b.lo);
  r.hi = a.hi.cwiseMax(b.hi);
  return r;
}

bool overlaps(const Box3& a, const Box3& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

double box_distance2(const Box3& b, const Vec3& p) {
  const Vec3 d = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(Vec3::Zero());
  return d.squaredNorm();
}

}  // namespace

int BoxBvh::build_node(std::vector<int>& ids, int begin, int end, const std::vector<Box3>& boxes,
                       const std::vector<Vec3>& centers) {
  Node node;
  for (int i = begin; i < end; ++i) node.box = merge(node.box, boxes[ids[i]]);
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin <= kLeafSize) {
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  Box3 cbox;
  for (int i = begin; i < end; ++i) {
    cbox.lo = cbox.lo.cwiseMin(centers[ids[i]]);
    cbox.hi = cbox.hi.cwiseMax(centers[ids[i]]);
  }
  int axis = 0;
  (cbox.hi - cbox.lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  // Ties broken by index so the tree (and every traversal order) is deterministic.
  std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end, [&](int a, int b) {
    if (centers[a][axis] != centers[b][axis]) return centers[a][axis] < centers[b][axis];
    return a < b;
  });
  const int left = build_node(ids, begin, mid, boxes, centers);
  const int right = build_node(ids, mid, end, boxes, centers);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

void BoxBvh::build(const std::vector<Box3>& boxes) {
  boxes_ = boxes;
  nodes_.clear();
  order_.resize(boxes.size());
  std::vector<Vec3> centers(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    order_[i] = static_cast<int>(i);
    centers[i] = boxes[i].center();
  }
  if (!boxes.empty()) build_node(order_, 0, static_cast<int>(boxes.size()), boxes, centers);
}

void BoxBvh::containing(const Vec3& p, const std::function<void(int)>& visit) const {
  // A box contains p exactly when it overlaps the degenerate box [p, p] (both tests are closed).
  Box3 point;
  point.lo = p;
  point.hi = p;
  overlapping(point, visit);
}

void BoxBvh::overlapping(const Box3& q, const std::function<void(int)>& visit) const {
  if (nodes_.empty()) return;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!overlaps(n.box, q)) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i)
        if (overlaps(boxes_[order_[i]], q)) visit(order_[i]);
      continue;
    }
    stack[top++] = n.right;
    stack[top++] = n.left;
  }
}

double BoxBvh::nearest(const Vec3& p, const std::function<double(int)>& dist) const {
  double best = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_distance2(n.box, p) >= best * best) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) best = std::min(best, dist(order_[i]));
      continue;
    }
    // Visit the nearer child first so the bound tightens early.
    const double dl = box_distance2(nodes_[n.left].box, p);
    const double dr = box_distance2(nodes_[n.right].box, p);
    if (dl < dr) {
      stack[top++] = n.right;
      stack[top++] = n.left;
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return best;
}

}  // namespace strata::smooth_detail
