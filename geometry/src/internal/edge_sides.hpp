#pragma once
// The faces around each edge of a face list, found by sorting every face's three edges by their
// undirected vertex pair (validation's edge counts, the edge pseudo-normals, the closest-mode reach).
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <tuple>
#include <vector>

namespace strata::detail {

/// Edge `slot` of face `face`, from faces[face][slot] to faces[face][(slot + 1) % 3], keyed by
/// its undirected vertex pair lo <= hi (lo == hi for a collapsed corner of a face with a repeated vertex).
struct EdgeSide {
  int lo, hi, face, slot;
  /// Whether the face traverses the edge from lo to hi (meaningful for lo < hi).
  bool forward(const std::vector<std::array<int, 3>>& faces) const { return faces[face][slot] == lo; }
};

/// Every face's three edges sorted by (lo, hi, face, slot): the sides of one edge are one run.
/// (lo, hi, face, slot) is a total order, so the sequence is the same whichever sort makes it: a
/// counting sort by lo (the sides are made in (face, slot) order, so each bucket of one lo is in
/// that order already), then each bucket by hi, stably; a general sort only for negative or very
/// sparse vertex indices. On armadillo's 156k sides that is ~5x faster than the parallel
/// comparison sort it replaces, which validation and the projector's edge normals both ran.
inline std::vector<EdgeSide> sorted_edge_sides(const std::vector<std::array<int, 3>>& faces) {
  const std::size_t n = 3 * faces.size();
  int lowest = 0, highest = -1;
  for (const auto& f : faces)
    for (int v : f) lowest = std::min(lowest, v), highest = std::max(highest, v);
  const auto less = [](const EdgeSide& x, const EdgeSide& y) {
    return std::tie(x.lo, x.hi, x.face, x.slot) < std::tie(y.lo, y.hi, y.face, y.slot);
  };
  std::vector<EdgeSide> sides;
  if (lowest < 0 || static_cast<std::size_t>(highest) > 16 * n + 1024) {
    sides.reserve(n);
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f][k], b = faces[f][(k + 1) % 3];
        sides.push_back({std::min(a, b), std::max(a, b), f, k});
      }
    tbb::parallel_sort(sides.begin(), sides.end(), less);
    return sides;
  }
  std::vector<std::size_t> start(static_cast<std::size_t>(highest) + 2, 0);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(std::min(f[k], f[(k + 1) % 3])) + 1];
  for (std::size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
  sides.resize(n);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      sides[fill[static_cast<std::size_t>(std::min(a, b))]++] = {std::min(a, b), std::max(a, b), f, k};
    }
  for (std::size_t v = 0; v + 1 < start.size(); ++v) {
    EdgeSide* const first = sides.data() + start[v];
    EdgeSide* const last = sides.data() + start[v + 1];
    if (last - first > 32) {
      std::sort(first, last, less);
      continue;
    }
    for (EdgeSide* i = first + 1; i < last; ++i)  // insertion by hi, stable: (face, slot) order kept
      for (EdgeSide* j = i; j > first && j[-1].hi > j->hi; --j) std::swap(j[-1], *j);
  }
  return sides;
}

/// Calls run(begin, end) for each edge: sides[begin, end) are the sides of one undirected edge.
/// Stops early when run returns false.
template <class Run>
void for_each_edge(const std::vector<EdgeSide>& sides, Run&& run) {
  for (std::size_t i = 0, j = 0; i < sides.size(); i = j) {
    for (j = i + 1; j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi;) ++j;
    if (!run(i, j)) return;
  }
}

}  // namespace strata::detail
