#pragma once
// Private: a 2-D bounding-volume hierarchy over uv triangles (used by MeshChart for
// locate() and the overlap check). A BVH, not a uniform grid, because disk
// parameterisations squeeze protrusions into tiny triangles.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata::detail {

struct Box2 {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());
  void add(const Vec2& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  void add(const Box2& b) { lo = lo.cwiseMin(b.lo); hi = hi.cwiseMax(b.hi); }
  bool contains(const Vec2& p, double eps) const {
    return p.x() >= lo.x() - eps && p.x() <= hi.x() + eps && p.y() >= lo.y() - eps && p.y() <= hi.y() + eps;
  }
  bool overlaps(const Box2& b) const {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y();
  }
  /// Distance from p to the box (0 inside).
  double distance(const Vec2& p) const {
    const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
    const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
    return std::hypot(dx, dy);
  }
};

class UvBvh {
 public:
  void build(const std::vector<std::array<Vec2, 3>>& tris) {
    boxes_.resize(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (const Vec2& p : tris[i]) boxes_[i].add(p);
    order_.resize(tris.size());
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.clear();
    nodes_.reserve(2 * tris.size() / kLeaf + 2);
    if (!tris.empty()) {
      nodes_.emplace_back();
      fill(0, 0, static_cast<int>(tris.size()));
    }
  }

  /// Calls f(triangle) for every triangle whose box contains p (within eps).
  template <class F>
  void for_each_containing(const Vec2& p, double eps, F&& f) const {
    if (nodes_.empty()) return;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.box.contains(p, eps)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (boxes_[order_[i]].contains(p, eps)) f(order_[i]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

  /// Calls f(triangle) for every triangle whose box overlaps b.
  template <class F>
  void for_each_overlapping(const Box2& b, F&& f) const {
    if (nodes_.empty()) return;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.box.overlaps(b)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (boxes_[order_[i]].overlaps(b)) f(order_[i]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

  /// Branch and bound: calls dist(triangle) -> distance for triangles that may be nearer than the best so far.
  template <class F>
  void nearest(const Vec2& p, F&& dist) const {
    if (nodes_.empty()) return;
    double best = std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, int>> stack;
    stack.emplace_back(nodes_[0].box.distance(p), 0);
    while (!stack.empty()) {
      auto [d, index] = stack.back();
      stack.pop_back();
      if (d > best) continue;
      const Node& n = nodes_[index];
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (boxes_[order_[i]].distance(p) <= best) best = std::min(best, dist(order_[i]));
      } else {
        const double d0 = nodes_[n.first].box.distance(p), d1 = nodes_[n.first + 1].box.distance(p);
        // Push the farther child first so the nearer one is searched first.
        if (d0 < d1) {
          stack.emplace_back(d1, n.first + 1);
          stack.emplace_back(d0, n.first);
        } else {
          stack.emplace_back(d0, n.first);
          stack.emplace_back(d1, n.first + 1);
        }
      }
    }
  }

  const Box2& box(int triangle) const { return boxes_[triangle]; }
  Box2 bounds() const { return nodes_.empty() ? Box2{} : nodes_[0].box; }

 private:
  static constexpr int kLeaf = 4;
  struct Node {
    Box2 box;
    int first = 0;  ///< leaf: first index into order_; inner: index of the left child (right = first + 1)
    int count = 0;  ///< leaf: number of triangles; inner: 0
  };

  void fill(int index, int begin, int end) {
    Box2 box, centres;
    for (int i = begin; i < end; ++i) {
      box.add(boxes_[order_[i]]);
      centres.add(0.5 * (boxes_[order_[i]].lo + boxes_[order_[i]].hi));
    }
    nodes_[index].box = box;
    if (end - begin <= kLeaf) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      return;
    }
    const int axis = (centres.hi - centres.lo).x() >= (centres.hi - centres.lo).y() ? 0 : 1;
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
      return boxes_[a].lo[axis] + boxes_[a].hi[axis] < boxes_[b].lo[axis] + boxes_[b].hi[axis];
    });
    // Children are allocated as a consecutive pair so that an inner node needs one index.
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    fill(left, begin, mid);
    fill(left + 1, mid, end);
    nodes_[index].first = left;
    nodes_[index].count = 0;
  }

  std::vector<Box2> boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace strata::detail
