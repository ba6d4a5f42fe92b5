// Hand files: the default hand (loads, reaches its home contacts on the egg with margin,
// bounded workspace) and JSON errors with messages naming file, path and expectation.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "strata/geometry/error.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/kinematics/ik.hpp"
#include "test_support.hpp"

namespace strata {
namespace {

using test::kPi;
constexpr double kDeg = kPi / 180;

// The paper's egg, eq. (1), written out here so the test does not depend on geometry/.
Eigen::Vector3d egg(double u, double v) {
  const double r = (1 + u / kPi) * std::cos(u);
  return {r * std::cos(v), r * std::sin(v), 1.5 * std::sin(u)};
}

std::string default_path() { return std::string(STRATA_SOURCE_DIR) + "/data/hands/default.json"; }

TEST(DefaultHand, LoadsWithFourFingers) {
  const Hand h = load_hand(default_path());
  ASSERT_EQ(h.size(), 4);
  EXPECT_EQ(h.source, default_path());
  validate_hand(h);
  for (const Finger& f : h.fingers) {
    EXPECT_GT(f.l1, 0);
    EXPECT_TRUE(within_limits(f, f.q_home));
  }
  // default_hand_path() finds a file with the same content (source tree or installed copy).
  const Hand d = default_hand();
  ASSERT_EQ(d.size(), 4);
  EXPECT_LT((d.fingers[2].base_position - h.fingers[2].base_position).norm(), 1e-15);
}

TEST(DefaultHand, HomeFingertipsTouchTheEggAndAreReachableWithMargin) {
  const Hand h = load_hand(default_path());
  const std::vector<Eigen::Vector3d> tips = home_fingertips(h);
  for (int i = 0; i < h.size(); ++i) {
    const Finger& f = h.fingers[i];
    const double lon = (45 + 90 * i) * kDeg;
    // Home tip is the equator point at the finger's longitude (JSON home angles have 3 decimals).
    EXPECT_LT((tips[i] - egg(0, lon)).norm(), 1e-4) << "finger " << i + 1;
    // Nearest egg point by dense scan, then IK with margin.
    double best = 1e9;
    Eigen::Vector3d foot;
    for (int a = 0; a <= 400; ++a)
      for (int b = 0; b < 800; ++b) {
        const Eigen::Vector3d p = egg(-kPi / 2 + kPi * a / 400, -kPi + 2 * kPi * b / 800);
        if ((p - tips[i]).norm() < best) best = (p - tips[i]).norm(), foot = p;
      }
    EXPECT_LT(best, 1e-4);
    const JointVec q = ik(f, foot);
    EXPECT_LT((fingertip(f, q) - foot).norm(), 1e-12);
    EXPECT_GT(joint_margin(f, q), 40 * kDeg) << "finger " << i + 1;
  }
}

TEST(DefaultHand, PatchAroundHomeReachableWithMargin) {
  // Every contact of a home-like grasp: latitude within +-30 deg, longitude within +-40 deg
  // of home, reachable with 20 deg joint margin.
  const Hand h = load_hand(default_path());
  for (int i = 0; i < h.size(); ++i) {
    const Finger& f = h.fingers[i];
    double worst = 1e9;
    for (int a = -30; a <= 30; ++a)
      for (int b = -40; b <= 40; ++b) {
        const auto q = try_ik(f, egg(a * kDeg, (45 + 90 * i + b) * kDeg), f.q_home);
        ASSERT_TRUE(q.has_value()) << "finger " << i + 1 << " at u = " << a << ", dv = " << b;
        worst = std::min(worst, joint_margin(f, *q));
      }
    EXPECT_GT(worst, 20 * kDeg) << "finger " << i + 1;
  }
}

// Outward unit normal of the egg: c_v x c_u normalised (docs/conventions.md).
Eigen::Vector3d egg_normal(double u, double v) {
  const double r = (1 + u / kPi) * std::cos(u), dr = std::cos(u) / kPi - (1 + u / kPi) * std::sin(u);
  const Eigen::Vector3d cu(dr * std::cos(v), dr * std::sin(v), 1.5 * std::cos(u));
  const Eigen::Vector3d cv(-r * std::sin(v), r * std::cos(v), 0);
  return cv.cross(cu).normalized();
}

TEST(DefaultHand, LiftedPatchReachableWithMargin) {
  // Relocating fingers travel at height h above the surface (the planner's default h = 0.2):
  // the same patch lifted by h must be reachable too.
  const Hand h = load_hand(default_path());
  for (double height : {0.1, 0.2, 0.3}) {
    for (int i = 0; i < h.size(); ++i) {
      const Finger& f = h.fingers[i];
      double worst = 1e9;
      for (int a = -30; a <= 30; a += 2)
        for (int b = -40; b <= 40; b += 2) {
          const double u = a * kDeg, v = (45 + 90 * i + b) * kDeg;
          EXPECT_GT(egg_normal(u, v).dot(egg(u, v)), 0) << "normal must point outward";
          const auto q = try_ik(f, egg(u, v) + height * egg_normal(u, v), f.q_home);
          ASSERT_TRUE(q.has_value()) << "finger " << i + 1 << " at u = " << a << ", dv = " << b << ", h = " << height;
          worst = std::min(worst, joint_margin(f, *q));
        }
      EXPECT_GT(worst, 10 * kDeg) << "finger " << i + 1 << ", h = " << height;
    }
  }
}

TEST(DefaultHand, WorkspaceIsBoundedSoAFullTurnNeedsRelocation) {
  // Rotating the object about [1 1 1] from the home grasp, the grasp cannot follow a full turn:
  // most fingers lose their contact (out of reach or within 3 deg of a limit) for a large arc.
  const Hand h = load_hand(default_path());
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 1).normalized();
  int grasp_ok = 0, fingers_losing = 0;
  std::vector<int> lost(h.size(), 0);
  for (int a = 0; a < 360; ++a) {
    bool all = true;
    for (int i = 0; i < h.size(); ++i) {
      const Finger& f = h.fingers[i];
      const auto q = try_ik(f, Eigen::AngleAxisd(a * kDeg, axis) * egg(0, (45 + 90 * i) * kDeg), f.q_home);
      const bool ok = q && joint_margin(f, *q) > 3 * kDeg;
      lost[i] += !ok;
      all = all && ok;
    }
    grasp_ok += all;
  }
  for (int i = 0; i < h.size(); ++i) fingers_losing += lost[i] > 90;
  EXPECT_GE(fingers_losing, 3) << "lost arcs (deg): " << lost[0] << " " << lost[1] << " " << lost[2] << " " << lost[3];
  EXPECT_LT(grasp_ok, 180) << "the home grasp follows the object over " << grasp_ok << " deg";
  // And the back branch never helps: abduction limits exclude q1 + pi.
  for (const Finger& f : h.fingers) EXPECT_LT(f.q_max[0] - f.q_min[0], kPi);
  // The workspace is bounded: nothing beyond l0 + l1 + l2 from the base is reachable.
  for (const Finger& f : h.fingers) {
    const double r = f.l0 + f.l1 + f.l2 + 1e-6;
    for (const Eigen::Vector3d d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-0.6, 0.8, 0)})
      EXPECT_FALSE(try_ik(f, f.base_position + r * d, f.q_home).has_value());
  }
}

TEST(DefaultHand, DataDirEnvironmentVariableWins) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(STRATA_BINARY_DIR) / "kinematics_data_dir_test";
  fs::create_directories(dir / "hands");
  fs::copy_file(default_path(), dir / "hands" / "default.json", fs::copy_options::overwrite_existing);
  ::setenv("STRATA_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(default_hand_path(), (dir / "hands" / "default.json").string());
  // A directory without a hand file is skipped in favour of the installed or source copy.
  ::setenv("STRATA_DATA_DIR", (dir / "nothing-here").c_str(), 1);
  EXPECT_NE(default_hand_path(), (dir / "nothing-here" / "hands" / "default.json").string());
  EXPECT_EQ(load_hand(default_hand_path()).size(), 4);
  ::unsetenv("STRATA_DATA_DIR");
}

// ---- JSON errors -------------------------------------------------------------------------

const char* kGoodFinger = R"({"name": "a", "base": {"position": [1, 0, 0], "rotation": {"rpy_deg": [0, 0, 180]}},
  "links": {"l1": 0.9, "l2": 0.8}, "limits_deg": [[-40, 40], [-75, 60], [0, 140]], "home_deg": [0, -30, 100]})";

std::string hand_with(const std::string& third) {
  return std::string(R"({"name": "t", "fingers": [)") + kGoodFinger + "," + kGoodFinger + "," + third + "]}";
}

std::string error_of(const std::string& text) {
  try {
    parse_hand(text, "test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, std::initializer_list<const char*> parts) {
  const std::string m = error_of(text);
  ASSERT_FALSE(m.empty()) << "no error for: " << text;
  EXPECT_NE(m.find("test.json"), std::string::npos) << m;
  for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "expected \"" << p << "\" in: " << m;
}

TEST(HandJson, GoodFileParses) {
  const Hand h = parse_hand(hand_with(kGoodFinger), "test.json");
  ASSERT_EQ(h.size(), 3);
  const Finger& f = h.fingers[0];
  EXPECT_NEAR(f.q_min[1], -75 * kDeg, 1e-15);
  EXPECT_NEAR(f.q_home[2], 100 * kDeg, 1e-15);
  EXPECT_EQ(f.l0, 0);
  EXPECT_LT((f.base_rotation.col(0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
}

TEST(HandJson, RotationFormsAgree) {
  std::string a = kGoodFinger, b = kGoodFinger;
  a.replace(a.find(R"({"rpy_deg": [0, 0, 180]})"), 24, R"({"rpy_deg": [30, -20, 50]})");
  // Same rotation as axis-angle: Rz(50) Ry(-20) Rx(30).
  const Eigen::AngleAxisd aa(Eigen::AngleAxisd(50 * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-20 * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitX()));
  char buf[200];
  std::snprintf(buf, sizeof buf, R"({"axis": [%.17g, %.17g, %.17g], "angle_deg": %.17g})", aa.axis().x(),
                aa.axis().y(), aa.axis().z(), aa.angle() / kDeg);
  b.replace(b.find(R"({"rpy_deg": [0, 0, 180]})"), 24, buf);
  const Hand ha = parse_hand(hand_with(a), "a"), hb = parse_hand(hand_with(b), "b");
  EXPECT_LT((ha.fingers[2].base_rotation - hb.fingers[2].base_rotation).norm(), 1e-14);
  EXPECT_LT((ha.fingers[2].base_rotation - aa.toRotationMatrix()).norm(), 1e-14);
}

TEST(HandJson, MissingFieldNamesPath) {
  std::string f = kGoodFinger;
  f.replace(f.find(R"("links": {"l1": 0.9, "l2": 0.8}, )"), 33, "");
  expect_error(hand_with(f), {"fingers[2]", "missing field \"links\""});
  expect_error(R"({"name": "x"})", {"missing field \"fingers\""});
}

TEST(HandJson, WrongTypeNamesPath) {
  std::string f = kGoodFinger;
  f.replace(f.find(R"("l1": 0.9)"), 9, R"("l1": "long")");
  expect_error(hand_with(f), {"fingers[2].links.l1", "expected a number, got string"});
  std::string g = kGoodFinger;
  g.replace(g.find(R"("position": [1, 0, 0])"), 21, R"("position": [1, 0])");
  expect_error(hand_with(g), {"fingers[2].base.position", "array of 3 numbers"});
  expect_error(R"({"fingers": 3})", {"fingers", "expected an array"});
}

TEST(HandJson, NegativeLengthNamesPath) {
  std::string f = kGoodFinger;
  f.replace(f.find(R"("l2": 0.8)"), 9, R"("l2": -0.5)");
  expect_error(hand_with(f), {"fingers[2].links.l2", "expected a length > 0, got -0.5"});
}

TEST(HandJson, LimitsHomeAndUnknownKeys) {
  std::string f = kGoodFinger;
  f.replace(f.find("[-75, 60]"), 9, "[60, -75]");
  expect_error(hand_with(f), {"fingers[2].limits_deg[1]", "min < max"});
  std::string g = kGoodFinger;
  g.replace(g.find("[0, -30, 100]"), 13, "[0, -30, 150]");
  expect_error(hand_with(g), {"fingers[2].home_deg[2]", "inside limits_deg[2]"});
  std::string k = kGoodFinger;
  k.replace(k.find("\"limits_deg\""), 12, "\"limit_deg\"");
  expect_error(hand_with(k), {"fingers[2].limit_deg", "unknown key"});
  std::string r = kGoodFinger;
  r.replace(r.find(R"({"rpy_deg": [0, 0, 180]})"), 24, R"({"axis": [0, 0, 0], "angle_deg": 10})");
  expect_error(hand_with(r), {"fingers[2].base.rotation.axis", "non-zero"});
}

TEST(HandJson, TooFewFingersBadJsonAndMissingFile) {
  expect_error(std::string(R"({"fingers": [)") + kGoodFinger + "]}", {"at least 3 fingers", "got 1"});
  expect_error("{\"fingers\": [", {"not valid JSON"});
  // A number beyond double's range: nlohmann throws out_of_range, not parse_error (found by fuzzing).
  expect_error("{\"fingers\": [2E7777777777777777888]}", {"not valid JSON", "number overflow"});
  try {
    load_hand("/nonexistent/hand.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.json"), std::string::npos) << e.what();
  }
  // load_hand names the file in parse errors too.
  const std::string path = std::string(STRATA_BINARY_DIR) + "/kinematics_bad_hand.json";
  std::ofstream(path) << R"({"fingers": []})";
  try {
    load_hand(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace strata
