// strata plan end to end: the files it writes, their contracts, and its errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace strata::test {
namespace {

std::string expected_header(int fingers) {
  std::string h = "t,p_x,p_y,p_z,phi_x,phi_y,phi_z,r11,r12,r13,r21,r22,r23,r31,r32,r33";
  for (int i = 1; i <= fingers; ++i) {
    const std::string s = std::to_string(i);
    h += ",u_" + s + ",v_" + s + ",z_" + s + ",contact_" + s + ",tip_" + s + "_x,tip_" + s + "_y,tip_" + s + "_z,q_" +
         s + "_1,q_" + s + "_2,q_" + s + "_3";
  }
  return h;
}

TEST(CliPlan, DefaultTaskWritesPlanTrajectoryAndFigure) {
  ScratchDir dir;
  const RunResult r = run_strata("plan --dt 0.01 --out run", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("relocations"), std::string::npos) << r.out;

  const nlohmann::json plan = nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"));
  ASSERT_TRUE(plan.contains("inputs"));
  ASSERT_TRUE(plan.contains("segments"));
  ASSERT_TRUE(plan.contains("summary"));
  const auto& segments = plan["segments"];
  ASSERT_GT(segments.size(), 10u);
  double t = 0;
  const std::set<std::string> object_inputs = {"p_x", "p_y", "p_z", "phi_x", "phi_y", "phi_z"};
  for (const auto& s : segments) {
    EXPECT_NEAR(s["t0"].get<double>(), t, 1e-12);  // back to back
    t = s["t1"].get<double>();
    EXPECT_GE(s["contacts"].size(), 3u);            // at least three fingers hold the object
    const std::string input = s["input"];
    if (s["contacts"].size() < 4) EXPECT_EQ(object_inputs.count(input), 0u) << "object moved with a finger away";
  }
  const auto& summary = plan["summary"];
  EXPECT_GE(summary["relocations"].get<int>(), 1);
  EXPECT_LT(summary["final_orientation_error"].get<double>(), 1e-9);
  EXPECT_LT(summary["final_position_error"].get<double>(), 1e-9);
  EXPECT_GT(summary["min_epsilon"].get<double>(), 0.0);

  const std::string csv = slurp(dir.path / "run" / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), expected_header(4));
  EXPECT_GT(count_lines(csv), 100);

  const std::string png = slurp(dir.path / "run" / "states.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

// FNV-1a, 64 bits: a digest with no dependency, enough to notice any changed byte.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// The paper's task is the reference every change is held to (issue #12: "the paper's egg, its
// plans and their output are unchanged"): its trajectory.csv, byte for byte, at dt 0.01 (the
// same plan as at the default 1 ms, a tenth of the file; at 1 ms its md5 is
// ba3449771664d435ed4a74fb4142aafb). The digest is of this platform's build (x86-64, GCC 12,
// Debian 12's glibc): another compiler or libm may round a last digit differently. A change
// that alters the egg's plan on purpose updates the digest and says why in its commit message.
TEST(CliPlan, DefaultTaskTrajectoryIsByteForByteUnchanged) {
  ScratchDir dir;
  const RunResult r = run_strata("plan --dt 0.01 --out run --no-pictures", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(dir.path / "run" / "trajectory.csv");
  EXPECT_EQ(csv.size(), 6316036u);
  EXPECT_EQ(fnv1a(csv), 0x750b568d979e7c69ull) << "md5 was 9a2312edf66e26478f3c6622d701f6f3";
}

TEST(CliPlan, RealMeshThroughItsSmoothChart) {
  // CGAL's ellipsoid.off: a radial chart, fitted to the hand, lift height chosen from its shell.
  ScratchDir dir;
  const RunResult r = run_strata("plan --object '" STRATA_MESH_DIR "/ellipsoid.off' --angle 90 --dt 0.01 --out run", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"));
  const auto& summary = plan["summary"];
  EXPECT_LT(summary["final_orientation_error"].get<double>(), 1e-9);
  EXPECT_LT(summary["final_position_error"].get<double>(), 1e-9);
  for (const auto& s : plan["segments"]) EXPECT_GE(s["contacts"].size(), 3u);
  EXPECT_NE(r.out.find("ellipsoid.off"), std::string::npos) << r.out;
}

TEST(CliPlan, GenusThreeMeshPlansOnItsAtlasWithChartColumns) {
  // elephant.off (genus 3) has no single chart: the plan labels every finger's (u, v) with its
  // atlas chart, in plan.json and at the end of each trajectory.csv row (the other columns keep
  // their places).
  ScratchDir dir;
  const RunResult r =
      run_strata("plan --object '" STRATA_MESH_DIR "/elephant.off' --angle 90 --dt 0.01 --no-pictures --out run", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("atlas of"), std::string::npos) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"));
  ASSERT_EQ(plan["inputs"]["initial_charts"].size(), 4u);
  for (const auto& s : plan["segments"]) ASSERT_EQ(s["charts"].size(), 4u);
  for (const auto& rel : plan["relocations"]) {
    EXPECT_TRUE(rel.contains("from_chart"));
    EXPECT_TRUE(rel.contains("to_chart"));
  }
  const std::string csv = slurp(dir.path / "run" / "trajectory.csv");
  std::string header = expected_header(4);
  for (int i = 1; i <= 4; ++i) header += ",chart_" + std::to_string(i);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  // The first row's labels are the initial charts.
  const std::string row = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  std::vector<std::string> cells;
  for (std::size_t a = 0, b; a <= row.size(); a = b + 1) {
    b = row.find(',', a);
    if (b == std::string::npos) b = row.size();
    cells.push_back(row.substr(a, b - a));
  }
  ASSERT_EQ(cells.size(), 16u + 4 * 10 + 4);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(std::stoi(cells[16 + 40 + static_cast<std::size_t>(i)]), plan["inputs"]["initial_charts"][i].get<int>());
}

TEST(CliPlan, MissingGnuplotIsAClearErrorAndNoRunDirectory) {
  ScratchDir dir;
  const RunResult r =
      run_command("STRATA_GNUPLOT=/nonexistent/gnuplot '" STRATA_EXE "' plan --dt 0.05 --no-pictures --out run", dir.path);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("gnuplot ('/nonexistent/gnuplot') was not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gnuplot-nox"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "run"));
}

struct BadPlan {
  std::string name, args, expect;
};
void PrintTo(const BadPlan& c, std::ostream* os) { *os << c.name; }
class CliPlanErrors : public ::testing::TestWithParam<BadPlan> {};

TEST_P(CliPlanErrors, OneLineStatusTwoNoRunDirectory) {
  const BadPlan& c = GetParam();
  ScratchDir dir;
  spit(dir.path / "broken.json", "{ \"name\": \"broken\", \"fingers\": [ }");
  const RunResult r = run_strata("plan --dt 0.05 --out run " + c.args, dir.path);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "run"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliPlanErrors,
    ::testing::Values(BadPlan{"zero_axis", "--axis 0,0,0", "axis"},
                      BadPlan{"axis_not_three", "--axis 1,1", "--axis"},
                      BadPlan{"friction_zero", "--friction 0", "friction"},
                      BadPlan{"friction_negative", "--friction -0.5", "friction"},
                      BadPlan{"hand_does_not_parse", "--hand broken.json", "broken.json"},
                      BadPlan{"hand_missing", "--hand nowhere.json", "nowhere.json"},
                      BadPlan{"object_unknown", "--object teapot", "teapot"},
                      BadPlan{"unreachable_translation", "--translate 50,0,0", "reach"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace strata::test
