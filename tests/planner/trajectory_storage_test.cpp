// Trajectory storage: every sample's fingers view one contiguous array; copies re-point the
// views at their own storage, moves keep them valid.
#include <gtest/gtest.h>

#include <utility>

#include "strata/planner/trajectory.hpp"

namespace strata {
namespace {

Trajectory filled(std::size_t count, int n) {
  Trajectory t;
  t.allocate(count, n);
  for (std::size_t k = 0; k < count; ++k) {
    t.samples[k].t = static_cast<double>(k);
    for (int i = 0; i < n; ++i) t.samples[k].fingers[static_cast<std::size_t>(i)].u = 10.0 * k + i;
  }
  return t;
}

// Every view lies in t's own storage, row k at offset k * n, with the values filled() wrote.
void expect_own_views(const Trajectory& t, std::size_t count, int n) {
  ASSERT_EQ(t.samples.size(), count);
  ASSERT_EQ(t.finger_samples.size(), count * static_cast<std::size_t>(n));
  EXPECT_EQ(t.fingers, n);
  for (std::size_t k = 0; k < count; ++k) {
    ASSERT_EQ(t.samples[k].fingers.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(t.samples[k].fingers.data(), t.finger_samples.data() + k * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) EXPECT_EQ(t.samples[k].fingers[static_cast<std::size_t>(i)].u, 10.0 * k + i);
  }
}

TEST(TrajectoryStorage, ContiguousViewsSurviveCopyAndMove) {
  const Trajectory a = filled(5, 4);
  expect_own_views(a, 5, 4);
  Trajectory b(a);  // copy construction
  expect_own_views(b, 5, 4);
  b.samples[2].fingers[1].u = -1;  // the copy is independent
  EXPECT_EQ(a.samples[2].fingers[1].u, 21.0);
  Trajectory c;
  c = a;  // copy assignment
  expect_own_views(c, 5, 4);
  Trajectory d(std::move(c));  // move construction
  expect_own_views(d, 5, 4);
  Trajectory e = filled(2, 3);
  e = std::move(d);  // move assignment
  expect_own_views(e, 5, 4);
  Trajectory big = filled(20000, 4);  // above the huge-page advice threshold
  expect_own_views(big, 20000, 4);
}

}  // namespace
}  // namespace strata
