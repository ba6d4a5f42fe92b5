// sorted_edge_sides (validation's edge counts, the projector's edge normals, the atlas) against a
// plain std::sort of the same sides by (lo, hi, face, slot): the counting sort must give the very
// same sequence, on meshes, on faces with repeated vertices, on a vertex of high valence, and on
// the negative and sparse indices that take the general sort.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "../../geometry/src/internal/edge_sides.hpp"
#include "strata/geometry/mesh_io.hpp"

using strata::detail::EdgeSide;

namespace {

std::vector<EdgeSide> reference(const std::vector<std::array<int, 3>>& faces) {
  std::vector<EdgeSide> s;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      s.push_back({std::min(a, b), std::max(a, b), f, k});
    }
  std::sort(s.begin(), s.end(), [](const EdgeSide& x, const EdgeSide& y) {
    return std::tie(x.lo, x.hi, x.face, x.slot) < std::tie(y.lo, y.hi, y.face, y.slot);
  });
  return s;
}

void expect_same(const std::vector<std::array<int, 3>>& faces) {
  const auto got = strata::detail::sorted_edge_sides(faces);
  const auto want = reference(faces);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(std::tie(got[i].lo, got[i].hi, got[i].face, got[i].slot),
              std::tie(want[i].lo, want[i].hi, want[i].face, want[i].slot))
        << "side " << i;
  }
}

}  // namespace

TEST(EdgeSides, CountingSortEqualsComparisonSort) {
  expect_same({});
  expect_same(strata::load_mesh(std::string(STRATA_MESH_DIR) + "/cow.off").faces);
  expect_same(strata::load_mesh(std::string(STRATA_MESH_DIR) + "/armadillo.off").faces);
  std::mt19937 rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    const int nv = 1 + trial * 7;
    std::uniform_int_distribution<int> V(0, nv - 1);
    std::vector<std::array<int, 3>> faces(1 + trial * 13);
    for (auto& f : faces) f = {V(rng), V(rng), V(rng)};  // repeated vertices and duplicate faces included
    if (trial % 4 == 0)
      for (std::size_t i = 0; i < faces.size(); ++i) faces[i][0] = 0;  // one vertex in every face (> 32 sides)
    expect_same(faces);
  }
  expect_same({{-3, 1, 2}, {2, 1, -3}, {0, -1, 5}});             // negative: the general sort
  expect_same({{0, 1, 2000000}, {2000000, 1, 3}, {3, 0, 1}});    // sparse: the general sort
}
