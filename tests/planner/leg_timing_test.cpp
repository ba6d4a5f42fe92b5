// Cutting a relocation's chart leg into flows timed by their own stretch (planner/src/leg_timing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../../planner/src/leg_timing.hpp"

namespace strata::detail {
namespace {

const LegTiming kTiming{TimeScaling::quintic, 2.0, 4.0 / 1.1, 0.05};

// Every piece lasts at least what its own largest stretch needs, and the pieces tile (0, 1].
void expect_valid_cut(const std::vector<LegPiece>& pieces, double delta, const std::vector<StretchSample>& profile) {
  ASSERT_FALSE(pieces.empty());
  EXPECT_EQ(pieces.back().t, 1.0);
  double t0 = 0;
  for (const LegPiece& p : pieces) {
    EXPECT_GT(p.t, t0);
    double stretch = 0;
    for (const StretchSample& s : profile)
      if (s.t > t0 && s.t <= p.t) stretch = std::max(stretch, s.stretch);
    // Peak fingertip speed of a quintic rest-to-rest flow: 15/8 |delta| stretch / T.
    EXPECT_LE(15.0 / 8.0 * std::abs(delta) * (p.t - t0) * stretch / p.duration, kTiming.tip_speed * (1 + 1e-12));
    EXPECT_GE(p.duration, kTiming.min_duration);
    t0 = p.t;
  }
}

double total(const std::vector<LegPiece>& pieces) {
  double sum = 0;
  for (const LegPiece& p : pieces) sum += p.duration;
  return sum;
}

TEST(LegTiming, EvenStretchStaysOneFlow) {
  std::vector<StretchSample> profile;
  for (int k = 1; k <= 40; ++k) profile.push_back({k / 40.0, 3.0 + 0.5 * std::sin(k)});
  const std::vector<LegPiece> pieces = cut_leg(kTiming, 0.3, profile);
  ASSERT_EQ(pieces.size(), 1u);
  double largest = 0;
  for (const StretchSample& s : profile) largest = std::max(largest, s.stretch);
  EXPECT_DOUBLE_EQ(pieces[0].duration, 15.0 / 8.0 * 0.3 * largest / kTiming.tip_speed);
  expect_valid_cut(pieces, 0.3, profile);
  // No profile: one flow at the chart speed.
  const std::vector<LegPiece> bare = cut_leg(kTiming, -0.3, {});
  ASSERT_EQ(bare.size(), 1u);
  EXPECT_DOUBLE_EQ(bare[0].duration, 15.0 / 8.0 * 0.3 / 2.0);
}

// A squeezed spot (stretch 1e4 over 1e-3 of the leg, 2 elsewhere): one flow would crawl for its
// sake over the whole leg; cut, only the piece over the spot is slow.
TEST(LegTiming, SqueezedSpotGetsItsOwnFlow) {
  std::vector<StretchSample> profile;
  for (int k = 1; k <= 1000; ++k) profile.push_back({k / 1000.0, k == 500 ? 1e4 : 2.0});
  const double delta = -0.5;
  const std::vector<LegPiece> pieces = cut_leg(kTiming, delta, profile);
  expect_valid_cut(pieces, delta, profile);
  const double whole = leg_flow_duration(kTiming, delta, 1e4);
  EXPECT_NEAR(whole, 15.0 / 8.0 * 0.5 * 1e4 / kTiming.tip_speed, 1e-9);
  // Optimal: the spot alone (1e-3 of the leg), the rest in two flows at stretch 2 (any more
  // cuts would only add stops).
  const double spot = leg_flow_duration(kTiming, delta * 1e-3, 1e4);
  const double rest = leg_flow_duration(kTiming, delta * 0.499, 2.0) + leg_flow_duration(kTiming, delta * 0.5, 2.0);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_NEAR(total(pieces), spot + rest, 1e-12);
  EXPECT_LT(total(pieces), whole / 500);
}

// The cut is the shortest one (each extra flow counted as one more stop of min_duration):
// against every subset of cut points of a small random profile.
TEST(LegTiming, CutIsShortestAgainstBruteForce) {
  std::mt19937 rng(20261219);
  std::lognormal_distribution<double> stretch(1.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<StretchSample> profile;
    const int n = 10;
    for (int k = 1; k <= n; ++k) profile.push_back({double(k) / n, stretch(rng)});
    const double delta = 0.05 + 0.5 * std::uniform_real_distribution<double>(0, 1)(rng);
    double best = 1e300;
    for (unsigned mask = 0; mask < (1u << (n - 1)); ++mask) {  // bit k: a cut after profile[k]
      double sum = 0, t0 = 0, s = 0;
      for (int k = 0; k < n; ++k) {
        s = std::max(s, profile[static_cast<std::size_t>(k)].stretch);
        if (k == n - 1 || (mask >> k & 1u)) {
          sum += leg_flow_duration(kTiming, delta * (profile[static_cast<std::size_t>(k)].t - t0), s) +
                 (k == n - 1 ? 0.0 : kTiming.min_duration);
          t0 = profile[static_cast<std::size_t>(k)].t;
          s = 0;
        }
      }
      best = std::min(best, sum);
    }
    double whole_stretch = 0;
    for (const StretchSample& s : profile) whole_stretch = std::max(whole_stretch, s.stretch);
    const double whole = leg_flow_duration(kTiming, delta, whole_stretch);
    const std::vector<LegPiece> pieces = cut_leg(kTiming, delta, profile);
    expect_valid_cut(pieces, delta, profile);
    // Cut only where it saves a quarter of the leg's time.
    if (best > 0.75 * whole) {
      EXPECT_EQ(pieces.size(), 1u);
      EXPECT_DOUBLE_EQ(total(pieces), whole);
    } else {
      EXPECT_NEAR(total(pieces) + kTiming.min_duration * double(pieces.size() - 1), best, 1e-12 * best);
    }
  }
}

}  // namespace
}  // namespace strata::detail
