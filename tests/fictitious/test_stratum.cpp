// Strata: contact sets, admissibility, stratum of a state, nesting and labels.
#include <gtest/gtest.h>

#include "strata/fictitious/stratum.hpp"
#include "strata/geometry/error.hpp"

using strata::StateLayout;
using strata::Stratum;

TEST(Stratum, BottomAndOneFree) {
  const Stratum b = Stratum::bottom(4);
  EXPECT_TRUE(b.is_bottom());
  EXPECT_EQ(b.label(), "S_1234");
  EXPECT_EQ(b.contact_count(), 4);
  const Stratum s = Stratum::without(4, 3);
  EXPECT_EQ(s.label(), "S_123");
  EXPECT_EQ(s.free_fingers(), std::vector<int>{3});
  EXPECT_EQ(s.contacts(), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(s.admissible());
  EXPECT_TRUE(b.is_subset_of(s));
  EXPECT_FALSE(s.is_subset_of(b));
  EXPECT_EQ(Stratum::from_contacts(4, {2, 0, 1}), s);
  EXPECT_THROW(Stratum::from_contacts(4, {0, 0, 1}), strata::Error);
  EXPECT_THROW(Stratum::from_contacts(4, {4}), strata::Error);
  EXPECT_THROW(Stratum(3, 0b1000), strata::Error);
  EXPECT_EQ(Stratum(4, 0).label(), "S_0");
  EXPECT_EQ(Stratum::bottom(11).label(), "S_{1,2,3,4,5,6,7,8,9,10,11}");
}

TEST(Stratum, AdmissibleCountsAreBinomialSums) {
  // Independent reference: sum_{k>=3} C(N, k).
  auto binom = [](int n, int k) {
    long long r = 1;
    for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
    return r;
  };
  for (int n = 3; n <= 8; ++n) {
    long long expected = 0;
    for (int k = 3; k <= n; ++k) expected += binom(n, k);
    const auto all = strata::admissible_strata(n);
    EXPECT_EQ(static_cast<long long>(all.size()), expected) << n;
    EXPECT_TRUE(all.front().is_bottom());
    for (const auto& s : all) EXPECT_GE(s.contact_count(), 3);
  }
  // N = 4: the paper's strata S_1234, S_234, S_134, S_124, S_123.
  const auto four = strata::admissible_strata(4);
  ASSERT_EQ(four.size(), 5u);
  EXPECT_EQ(four[1].label(), "S_234");
  EXPECT_EQ(four[4].label(), "S_123");
  EXPECT_EQ(strata::one_free_strata(4).size(), 4u);
}

TEST(Stratum, OfStateUsesTolerance) {
  const StateLayout l(4);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(18);
  x(l.z(1)) = 0.2;
  x(l.z(2)) = 1e-12;
  EXPECT_EQ(Stratum::of_state(l, x).label(), "S_134");
  EXPECT_EQ(Stratum::of_state(l, x, 0.0).label(), "S_14");
  EXPECT_FALSE(Stratum::of_state(l, x, 0.0).admissible());
  x(l.z(3)) = std::nan("");
  EXPECT_THROW(Stratum::of_state(l, x), strata::Error);
}

TEST(Stratum, NestedChains) {
  const auto admissible = strata::nested_chain(5);
  ASSERT_EQ(admissible.size(), 3u);
  EXPECT_EQ(admissible[0].label(), "S_12345");
  EXPECT_EQ(admissible[1].label(), "S_2345");
  EXPECT_EQ(admissible[2].label(), "S_345");
  const auto full = strata::nested_chain(4, 0);
  ASSERT_EQ(full.size(), 5u);
  EXPECT_EQ(full.back().label(), "S_0");
  for (std::size_t k = 1; k < full.size(); ++k) EXPECT_TRUE(full[k - 1].is_subset_of(full[k]));
}
