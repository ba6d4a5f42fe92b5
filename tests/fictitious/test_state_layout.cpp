// State layout: indices, names (1-based fingers), parsing, bottom-stratum maps.
#include <gtest/gtest.h>

#include "strata/fictitious/state_layout.hpp"
#include "strata/geometry/error.hpp"

using strata::Coordinate;
using strata::StateLayout;

TEST(StateLayout, RejectsFewerThanThreeFingers) {
  EXPECT_THROW(StateLayout(2), strata::Error);
  EXPECT_THROW(StateLayout(0), strata::Error);
  EXPECT_THROW(StateLayout(-1), strata::Error);
  EXPECT_NO_THROW(StateLayout(3));
}

TEST(StateLayout, DimensionsMatchThePaper) {
  const StateLayout l(4);
  EXPECT_EQ(l.dim(), 18);
  EXPECT_EQ(l.bottom_dim(), 14);  // paper: 3 + 3 + 4 x 2
  EXPECT_EQ(StateLayout(3).dim(), 15);
  EXPECT_EQ(StateLayout(5).bottom_dim(), 16);
}

TEST(StateLayout, IndicesFollowConventions) {
  const StateLayout l(4);
  EXPECT_EQ(StateLayout::p(0), 0);
  EXPECT_EQ(StateLayout::p(2), 2);
  EXPECT_EQ(StateLayout::phi(0), 3);
  EXPECT_EQ(StateLayout::phi(2), 5);
  EXPECT_EQ(l.u(0), 6);
  EXPECT_EQ(l.v(0), 7);
  EXPECT_EQ(l.z(0), 8);
  EXPECT_EQ(l.u(3), 15);
  EXPECT_EQ(l.z(3), 17);
  EXPECT_EQ(l.bottom_u(0), 6);
  EXPECT_EQ(l.bottom_v(3), 13);
  EXPECT_THROW(l.u(4), strata::Error);
  EXPECT_THROW(l.z(-1), strata::Error);
  EXPECT_THROW(StateLayout::p(3), strata::Error);
  EXPECT_EQ(l.coordinate(2), Coordinate::Position);
  EXPECT_EQ(l.coordinate(4), Coordinate::Orientation);
  EXPECT_EQ(l.coordinate(9), Coordinate::U);
  EXPECT_EQ(l.coordinate(13), Coordinate::V);
  EXPECT_EQ(l.coordinate(17), Coordinate::Z);
  EXPECT_EQ(l.finger_of(5), -1);
  EXPECT_EQ(l.finger_of(11), 1);
}

TEST(StateLayout, NamesAreOneBasedAndParseBack) {
  const StateLayout l(4);
  const std::vector<std::string> expected = {"p_x", "p_y", "p_z", "phi_x", "phi_y", "phi_z", "u_1", "v_1", "z_1",
                                             "u_2", "v_2", "z_2", "u_3", "v_3", "z_3", "u_4", "v_4", "z_4"};
  EXPECT_EQ(l.names(), expected);
  for (int i = 0; i < l.dim(); ++i) EXPECT_EQ(l.index(l.name(i)), i);
  EXPECT_EQ(l.index("z_4"), 17);
  EXPECT_EQ(l.index("u_2"), 9);
  const StateLayout big(12);
  EXPECT_EQ(big.name(big.v(10)), "v_11");
  EXPECT_EQ(big.index("v_11"), big.v(10));
}

TEST(StateLayout, BadNamesThrow) {
  const StateLayout l(4);
  for (const char* bad : {"", "p_w", "u_0", "u_5", "u_", "u_01", "u_-1", "u_1x", "w_1", "phi", "z1", "P_x"})
    EXPECT_THROW(l.index(bad), strata::Error) << bad;
}

TEST(StateLayout, BottomMapsDropAndRestoreZ) {
  const StateLayout l(4);
  Eigen::VectorXd x(18);
  for (int i = 0; i < 18; ++i) x(i) = 10.0 + i;
  const Eigen::VectorXd xb = l.to_bottom(x);
  ASSERT_EQ(xb.size(), 14);
  // Independent reference: keep every index that is not 8, 11, 14, 17 (the z's).
  std::vector<double> ref;
  for (int i = 0; i < 18; ++i)
    if (i < 6 || (i - 6) % 3 != 2) ref.push_back(x(i));
  for (int b = 0; b < 14; ++b) EXPECT_EQ(xb(b), ref[static_cast<std::size_t>(b)]);
  const Eigen::VectorXd back = l.from_bottom(xb);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(back(i), (i >= 6 && (i - 6) % 3 == 2) ? 0.0 : x(i));
  const Eigen::MatrixXd e = l.bottom_embedding();
  EXPECT_TRUE((e * xb - back).isZero(0.0));
  EXPECT_TRUE((e.transpose() * x - xb).isZero(0.0));
  EXPECT_EQ(l.bottom_names()[13], "v_4");
  EXPECT_EQ(l.bottom_index("u_3"), 10);
  EXPECT_THROW(l.bottom_index("z_1"), strata::Error);
  EXPECT_EQ(l.full_to_bottom(l.z(2)), -1);
  EXPECT_THROW(l.to_bottom(Eigen::VectorXd::Zero(14)), strata::Error);
  EXPECT_THROW(l.from_bottom(Eigen::VectorXd::Zero(18)), strata::Error);
}
