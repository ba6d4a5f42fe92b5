// `strata plan --object M --angle 90` on CGAL's data set: a plan whose recorded summary meets
// the invariants (goal reached, grasps held, joints inside their margins), or one line and
// exit 2; never a crash. Each run has a time limit (STRATA_SWEEP_PLAN_TIMEOUT, default 180 s), and
// its search one of STRATA_SWEEP_PLAN_SEARCH s (default 30; `strata plan --time-limit`): since the
// planner plans on atlases, most of the data set's meshes are searched, not refused up front, and
// at the CLI's 120 s the sweep would outlast CI. A search that runs out says so in one line.
// The sweep takes every mesh; STRATA_SWEEP_PLAN_EVERY=k keeps every k-th file (by name) for a
// shorter run (the others are skipped). Labelled sweep_plan (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>

#include "../sweep/sweep_support.hpp"

namespace strata::test {
namespace {

int env_int(const char* name, int fallback) {
  const char* s = std::getenv(name);
  return s && std::atoi(s) > 0 ? std::atoi(s) : fallback;
}

class SweepPlan : public ::testing::TestWithParam<std::string> {};

TEST_P(SweepPlan, PlansOrRefusesInOneLine) {
  const std::string file = GetParam();
  const std::string path = std::string(STRATA_MESH_DIR) + "/" + file;
  const std::vector<std::string> all = data_set_meshes();
  const auto index = std::find(all.begin(), all.end(), file) - all.begin();
  if (index % env_int("STRATA_SWEEP_PLAN_EVERY", 1) != 0) GTEST_SKIP() << "STRATA_SWEEP_PLAN_EVERY leaves it out";
  const int limit = env_int("STRATA_SWEEP_PLAN_TIMEOUT", 180);
  ScratchDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string search = std::to_string(env_int("STRATA_SWEEP_PLAN_SEARCH", 30));
  const RunResult r = run_strata_within(
      limit, "plan --object '" + path + "' --angle 90 --dt 0.01 --no-pictures --time-limit " + search + " --out run",
      dir.path);
  const double seconds = seconds_since(t0);
  ASSERT_NE(r.status, 124) << file << ": took more than " << limit << " s";
  if (r.status != 0) {
    expect_one_line_refusal(r, file);
    EXPECT_FALSE(std::filesystem::exists(dir.path / "run")) << file << ": partial output";
    std::cout << "sweep: plan " << file << " refused in " << seconds << " s: " << r.err;
    return;
  }
  std::ifstream in(dir.path / "run" / "plan.json");
  ASSERT_TRUE(in) << file << ": exit 0 without run/plan.json";
  const nlohmann::json plan = nlohmann::json::parse(in);
  const auto& s = plan.at("summary");
  const auto& inputs = plan.at("inputs");
  EXPECT_GT(s.at("local_steps").get<int>(), 0) << file;
  EXPECT_LT(s.at("final_position_error").get<double>(), 1e-9) << file;
  EXPECT_LT(s.at("final_orientation_error").get<double>(), 1e-9) << file;
  if (s.at("min_epsilon").is_number())
    EXPECT_GE(s.at("min_epsilon").get<double>(), inputs.at("min_epsilon").get<double>()) << file;
  // Loaded fingers keep the request's joint margin, free fingers half of it (docs/planner.md).
  if (s.at("min_joint_margin").is_number())
    EXPECT_GE(s.at("min_joint_margin").get<double>(), 0.5 * inputs.at("joint_margin").get<double>() - 1e-9) << file;
  EXPECT_TRUE(std::filesystem::exists(dir.path / "run" / "trajectory.csv")) << file;
  std::cout << "sweep: plan " << file << " planned in " << seconds << " s: " << s.at("local_steps") << " steps, "
            << s.at("relocations") << " relocations\n";
}

INSTANTIATE_TEST_SUITE_P(DataSet, SweepPlan, ::testing::ValuesIn(data_set_meshes()),
                         [](const auto& info) { return test_name(info.param); });

}  // namespace
}  // namespace strata::test
