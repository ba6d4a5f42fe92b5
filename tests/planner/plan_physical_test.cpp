// Physically valid plans (issue 11): no link inside the object, no two fingers touching, lifts
// that really leave the surface, relocations that move their finger, checked by
// physical_checks.hpp independently of the planner's own collision checks.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "physical_checks.hpp"
#include "planner_fixture.hpp"
#include "strata/geometry/error.hpp"
#include "strata/kinematics/ik.hpp"
#include "strata/planner/collision.hpp"

using namespace strata;
using strata::test::task;
using strata::test::test_hand;

namespace {

struct Case {
  std::string name, spec;
  PlanRequest request;
  std::size_t stride;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"default", "egg", PlanRequest{}, 5});
  PlanRequest z90;
  z90.axis = Vec3(0, 0, 1);
  z90.angle = std::numbers::pi / 2;
  c.push_back({"z90", "egg", z90, 3});
  PlanRequest tr;
  tr.axis = Vec3(0, 1, 0.5);
  tr.angle = std::numbers::pi / 2;
  tr.translation = Vec3(0.1, -0.05, 0.08);
  c.push_back({"translate", "egg", tr, 3});
  PlanRequest sph;
  sph.axis = Vec3(1, -1, 0);
  sph.angle = std::numbers::pi;
  c.push_back({"sphere", "sphere", sph, 5});
  PlanRequest pea;  // non-convex: the peanut's waist
  pea.axis = Vec3(0, 0, 1);
  pea.angle = std::numbers::pi / 2;
  c.push_back({"peanut", "peanut", pea, 3});
  // Angles up to 720 degrees, other axes, a translation with them (issue 11, "Reach").
  PlanRequest z720;
  z720.axis = Vec3(0, 0, 1);
  z720.angle = 4 * std::numbers::pi;
  c.push_back({"z720", "egg", z720, 10});
  PlanRequest y720;
  y720.axis = Vec3(0, 1, 0);
  y720.angle = 4 * std::numbers::pi;
  y720.translation = Vec3(0, 0.2, 0);
  c.push_back({"y720_translate", "egg", y720, 10});
  PlanRequest sph720;
  sph720.angle = 4 * std::numbers::pi;  // about [1 1 1]
  c.push_back({"sphere720", "sphere", sph720, 10});
  // The non-convex peanut twice round about x and y: both need the gait search's last resort,
  // a chain of two helpers (docs/planner.md, "Gait search").
  for (const int axis : {0, 1}) {
    PlanRequest p720;
    p720.axis = Vec3::Unit(axis);
    p720.angle = 4 * std::numbers::pi;
    // Long plans (343 s and 167 s of motion): every 50th sample keeps the check under a minute.
    c.push_back({axis == 0 ? "peanut_x720" : "peanut_y720", "peanut", p720, 50});
  }
  return c;
}

class PlanPhysical : public ::testing::TestWithParam<Case> {};

TEST_P(PlanPhysical, RealHandCouldExecuteIt) {
  const Case& c = GetParam();
  const strata::test::Task& t = task("physical-" + c.name, c.spec, c.request);
  const auto m = strata::test::check_physical(t.plan, t.trajectory, *t.object, test_hand(), c.stride);
  std::printf("%s: min link clearance %.3g, peak lift %.3g (h %.3g), leg clearance %.3g, min move %.3g, "
              "finger separation %.3g, relocations %d\n",
              c.name.c_str(), m.min_link_clearance, m.min_peak_lift, t.plan.request.lift_height, m.min_leg_clearance,
              m.min_move, m.min_finger_separation, m.relocations);
}

INSTANTIATE_TEST_SUITE_P(Cases, PlanPhysical, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The check is not vacuous: a distal link pushed 1 % of the diagonal into the object is found.
TEST(PlanPhysicalChecks, PlantedLinkInsideTheObjectFails) {
  const strata::test::Task& t = task("physical-z90", "egg", [] {
    PlanRequest r;
    r.axis = Vec3(0, 0, 1);
    r.angle = std::numbers::pi / 2;
    return r;
  }());
  Trajectory bad = t.trajectory;
  const Hand& hand = test_hand();
  const double diag = t.object->bounds().diagonal();
  // Sample 0, finger 1: move its fingertip 1 % of the diagonal into the egg along the normal.
  TrajectorySample& s = bad.samples[0];
  FingerSample& f = s.fingers[0];
  const Vec3 local = s.R.transpose() * (f.tip - s.p);
  const Projection pr = t.object->project(local);
  const Vec3 deeper = s.p + s.R * (local - 0.01 * diag * pr.normal);
  f.q = ik(hand.fingers[0], deeper, f.q);
  f.tip = fingertip(hand.fingers[0], f.q);
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD,
                                                         &failures);
    const auto m = strata::test::check_physical(t.plan, bad, *t.object, hand, 1000);
    EXPECT_LT(m.min_link_clearance, -0.005 * diag);
  }
  bool found = false;
  for (int k = 0; k < failures.size(); ++k)
    found |= std::string(failures.GetTestPartResult(k).message()).find("inside the object") != std::string::npos;
  EXPECT_TRUE(found) << "the planted violation was not reported";
}

// The planner's certified segment test against a dense sample of the same segment.
TEST(SegmentClearance, AgreesWithADenseSample) {
  const auto egg = make_object("egg");
  const double tol = 1e-4;
  int agree = 0, total = 0;
  for (int k = 0; k < 200; ++k) {
    // Seeded, deterministic segments through and around the egg.
    const double a = 0.7 * k, b = 1.3 * k;
    const Vec3 p(2.2 * std::cos(a), 2.2 * std::sin(a), 1.8 * std::sin(0.37 * k));
    const Vec3 q(0.9 * std::cos(b), 0.9 * std::sin(b), 1.4 * std::cos(0.23 * k));
    const SegmentClearance c = segment_clearance(*egg, p, q, 0.0, tol);
    double dense = std::numeric_limits<double>::infinity();
    for (int j = 0; j <= 4000; ++j) dense = std::min(dense, egg->project(p + (q - p) * (j / 4000.0)).coords.z);
    ++total;
    if (c.clear) {
      EXPECT_GE(dense, -2 * tol) << k;
      agree += dense >= -2 * tol;
    } else {
      EXPECT_LT(c.distance, -tol) << k;
      EXPECT_LT(dense, 0) << k;
      agree += dense < 0;
    }
  }
  EXPECT_EQ(agree, total);
}

TEST(SegmentClearance, SegmentDistanceMatchesBruteForce) {
  for (int k = 0; k < 100; ++k) {
    const Vec3 a0(std::sin(k), std::cos(2 * k), 0.3 * k / 100), a1(std::cos(3 * k), 0.5, std::sin(k));
    const Vec3 b0(0.2, std::sin(5 * k), std::cos(k)), b1(std::sin(7 * k), std::cos(11 * k), 0.1);
    double brute = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 400; ++j) brute = std::min(brute, ((a0 + (a1 - a0) * (i / 400.0)) - (b0 + (b1 - b0) * (j / 400.0))).norm());
    const double d = segment_distance(a0, a1, b0, b1);
    EXPECT_LE(d, brute + 1e-12) << k;
    EXPECT_GE(d, brute - 0.01) << k;
  }
}

// Algorithm 1 step 3 before any search: a 3-finger hand is told it cannot relocate.
TEST(PlanPhysicalChecks, ThreeFingerHandIsToldItCannotRelocate) {
  Hand three = test_hand();
  three.fingers.pop_back();
  three.name = "three";
  const auto egg = make_object("egg");
  try {
    (void)plan_manipulation(*egg, three, PlanRequest{});
    FAIL() << "a full turn with 3 fingers needs relocations";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot relocate"), std::string::npos) << m;
    EXPECT_NE(m.find("S_12"), std::string::npos) << m;
    EXPECT_NE(m.find("stratified controllability"), std::string::npos) << m;
  }
}

}  // namespace
