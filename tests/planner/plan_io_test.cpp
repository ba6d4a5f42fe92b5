// plan.json, trajectory.csv and the data and script of states.png.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "planner_fixture.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/plan_io.hpp"
#include "strata/planner/space_chart.hpp"

using namespace strata;

namespace {

const strata::test::Task& small_task() {
  PlanRequest r;
  r.axis = Vec3(0, 0, 1);
  r.angle = std::numbers::pi / 2;
  return strata::test::task("z90", "egg", r);
}

}  // namespace

TEST(PlanIo, JsonHasInputsSegmentsSummary) {
  const auto& t = small_task();
  std::ostringstream out;
  write_plan_json(out, t.plan, &t.trajectory);
  const auto j = nlohmann::json::parse(out.str());
  ASSERT_TRUE(j.contains("inputs") && j.contains("segments") && j.contains("summary"));
  EXPECT_EQ(j["segments"].size(), t.plan.segments.size());
  for (std::size_t k = 0; k < t.plan.segments.size(); ++k) {
    const auto& s = j["segments"][k];
    EXPECT_EQ(s["t0"].get<double>(), t.plan.segments[k].t0);
    EXPECT_EQ(s["delta"].get<double>(), t.plan.segments[k].delta);
    EXPECT_EQ(s["input"].get<std::string>(), coordinate_name(t.plan.segments[k].coordinate, 4));
    for (const auto& c : s["contacts"]) EXPECT_TRUE(c.get<int>() >= 1 && c.get<int>() <= 4);  // 1-based
  }
  for (const char* key : {"relocations", "duration", "final_position_error", "final_orientation_error",
                          "min_epsilon", "min_joint_margin", "planning_time"})
    EXPECT_TRUE(j["summary"].contains(key)) << key;
  EXPECT_EQ(j["inputs"]["axis"][2].get<double>(), 1.0);
}

// A one-chart object whose plan moves a finger through the space chart (id -1) writes the chart
// labels, as an atlas does: they say which rows' u, v, z are a position in space.
TEST(PlanIo, SpaceChartLabelsAreWrittenOnOneChartObjects) {
  const auto& t = small_task();
  ASSERT_EQ(t.plan.chart_count, 1);
  ASSERT_FALSE(uses_space_chart(t.plan));
  std::ostringstream plain;
  write_plan_json(plain, t.plan, &t.trajectory);
  EXPECT_FALSE(nlohmann::json::parse(plain.str())["segments"][0].contains("charts"));
  Plan p = t.plan;
  ASSERT_FALSE(p.segments.empty());
  p.segments.back().charts[0] = kSpaceChart;
  ASSERT_TRUE(uses_space_chart(p));
  std::ostringstream out;
  write_plan_json(out, p, nullptr);
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["segments"].back()["charts"][0].get<int>(), kSpaceChart);
  EXPECT_EQ(j["segments"][0]["charts"][0].get<int>(), 0);
  Trajectory tr = t.trajectory;
  tr.samples.back().fingers[0].chart = kSpaceChart;
  std::ostringstream csv;
  write_trajectory_csv(csv, tr);
  std::istringstream in(csv.str());
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_NE(header.find(",chart_1,chart_2,chart_3,chart_4"), std::string::npos) << header;
  while (std::getline(in, line)) last = line;
  EXPECT_EQ(last.substr(last.size() - 9), ",-1,0,0,0");
  // A copy writes the same file (the chart columns included).
  std::ostringstream copied;
  write_trajectory_csv(copied, Trajectory(tr));
  EXPECT_EQ(copied.str(), csv.str());
  // states.png leaves finger 1's u, v, z out while it is in the space chart (the last row here).
  const auto dir = std::filesystem::path(STRATA_BINARY_DIR) / "planner-plot-space-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_states_gnuplot(tr, dir.string(), "fig4.png", 10);
  std::ifstream dat(dir / "states.dat");
  std::string row, previous;
  while (std::getline(dat, row)) previous.swap(row);
  EXPECT_NE(previous.find(" NaN NaN NaN "), std::string::npos) << previous;
}

TEST(PlanIo, CoordinateNames) {
  EXPECT_EQ(coordinate_name(0, 4), "p_x");
  EXPECT_EQ(coordinate_name(5, 4), "phi_z");
  EXPECT_EQ(coordinate_name(6, 4), "u_1");
  EXPECT_EQ(coordinate_name(17, 4), "z_4");
  for (int k = 0; k < 18; ++k) EXPECT_EQ(coordinate_index(coordinate_name(k, 4), 4), k);
  EXPECT_THROW(coordinate_name(18, 4), Error);
  EXPECT_THROW(coordinate_index("w_1", 4), Error);
  EXPECT_THROW(coordinate_index("u_5", 4), Error);
}

TEST(PlanIo, CsvHeaderRowsAndExactNumbers) {
  const auto& t = small_task();
  std::ostringstream out;
  write_trajectory_csv(out, t.trajectory);
  std::istringstream in(out.str());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,p_x,p_y,p_z,phi_x,phi_y,phi_z,r11,r12,r13,r21,r22,r23,r31,r32,r33,u_1,v_1,z_1,contact_1,"
                         "tip_1_x,tip_1_y,tip_1_z,q_1_1,q_1_2,q_1_3,u_2",
                         0),
            0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 16 + 10 * 4 - 1);
  std::string line;
  std::size_t rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 16 + 10 * 4 - 1);
    last = line;
  }
  EXPECT_EQ(rows, t.trajectory.samples.size());
  // %.17g round trip: the last row's r11 reads back to the same double.
  std::istringstream cells(last);
  std::string cell;
  for (int k = 0; k < 8; ++k) std::getline(cells, cell, ',');
  EXPECT_EQ(std::strtod(cell.c_str(), nullptr), t.trajectory.samples.back().R(0, 0));
}

TEST(PlanIo, StatesPlotDataAndScript) {
  // The library writes what gnuplot needs; the command line runs gnuplot (tests/cli).
  const auto& t = small_task();
  const auto dir = std::filesystem::path(STRATA_BINARY_DIR) / "planner-plot-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_states_gnuplot(t.trajectory, dir.string(), "fig4.png", 10);
  std::ifstream dat(dir / "states.dat");
  std::string line;
  std::size_t rows = 0;
  std::getline(dat, line);
  EXPECT_EQ(line.rfind("# t phi_x", 0), 0u) << line;
  while (std::getline(dat, line)) {
    ++rows;
    std::istringstream cells(line);
    int columns = 0;
    for (std::string cell; cells >> cell;) ++columns;
    EXPECT_EQ(columns, 10 + 4) << line;  // t, phi, p, u_1, v_1, z_1, then 4 contacts
  }
  EXPECT_EQ(rows, (t.trajectory.samples.size() - 1) / 10 + 1 + ((t.trajectory.samples.size() - 1) % 10 != 0));
  const std::string gp = [&] {
    std::ifstream in(dir / "states.gp");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  EXPECT_NE(gp.find("set output 'fig4.png'"), std::string::npos);
  EXPECT_NE(gp.find("'states.dat'"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "fig4.png"));  // drawing is the caller's
  EXPECT_THROW(write_states_gnuplot(t.trajectory, (dir / "missing").string()), Error);
}
