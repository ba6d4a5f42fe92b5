// strata project / lift end to end: output format, round trips, and every error path.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cli_support.hpp"

namespace strata::test {
namespace {

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

const std::string kMeshDir = STRATA_MESH_DIR;

TEST(CliGeometry, LiftThenProjectRoundTripsOnTheEgg) {
  ScratchDir dir;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.4, 1.4), v(-3.1, 3.1), z(-0.05, 0.8);
  std::ostringstream coords;
  coords << "u v z\n# random coordinates inside the egg's reach\n";
  std::vector<std::array<double, 3>> expected;
  for (int i = 0; i < 50; ++i) {
    expected.push_back({u(rng), v(rng), z(rng)});
    coords.precision(17);
    coords << expected.back()[0] << ", " << expected.back()[1] << "  " << expected.back()[2] << "\n";
  }
  spit(dir.path / "coords.txt", coords.str());
  RunResult lift = run_strata("lift --object egg --coords coords.txt --out lifted.csv", dir.path);
  ASSERT_EQ(lift.status, 0) << lift.err;
  const auto lifted = parse_csv(slurp(dir.path / "lifted.csv"));
  ASSERT_EQ(lifted.size(), expected.size() + 1);
  EXPECT_EQ(lifted[0], (std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz"}));
  // The lift output's first three columns are points: feed them back (header line allowed).
  std::ostringstream points;
  for (const auto& row : lifted) points << row[0] << "," << row[1] << "," << row[2] << "\n";
  spit(dir.path / "points.csv", points.str());
  RunResult proj = run_strata("project --object egg --points points.csv", dir.path);
  ASSERT_EQ(proj.status, 0) << proj.err;
  const auto rows = parse_csv(proj.out);
  ASSERT_EQ(rows.size(), expected.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"u", "v", "z", "cx", "cy", "cz", "nx", "ny", "nz", "face", "chart"}));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), 11u);
    EXPECT_EQ(rows[i + 1][10], "0");  // the egg is an atlas of one chart, id 0
    EXPECT_NEAR(std::stod(rows[i + 1][0]), expected[i][0], 1e-10);
    EXPECT_NEAR(std::remainder(std::stod(rows[i + 1][1]) - expected[i][1], 2 * M_PI), 0.0, 1e-10);
    EXPECT_NEAR(std::stod(rows[i + 1][2]), expected[i][2], 1e-10);
    EXPECT_EQ(rows[i + 1][9], "-1");
  }
}

TEST(CliGeometry, StandardInputAndOutput) {
  ScratchDir dir;
  spit(dir.path / "p.txt", "2 0 0\n");
  RunResult r = run_strata("project --object sphere:1.5 --points - < p.txt", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(std::stod(rows[1][2]), 0.5, 1e-15);  // z = |p| - R
  EXPECT_NEAR(std::stod(rows[1][3]), 1.5, 1e-15);  // foot point x
}

TEST(CliGeometry, GenusThreeMeshProjectsToAnAtlasChartAndLiftsBack) {
  // elephant.off (genus 3) has no single chart: its points get (u, v) in one of an atlas's
  // charts, named in the chart column, and lift with that fourth column returns the foot point.
  ScratchDir dir;
  spit(dir.path / "p.txt", "0 0 0\n0.3 0.1 0.2\n-0.2 0.4 0.1\n");
  const std::string mesh = "'" + kMeshDir + "/elephant.off'";
  RunResult r = run_strata("project --object " + mesh + " --points p.txt", dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 4u);
  std::ostringstream coords, expected;
  coords.precision(17);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 11u);
    ASSERT_NE(rows[i][0], "");
    ASSERT_NE(rows[i][10], "");
    EXPECT_GE(std::stoi(rows[i][10]), 0);
    coords << rows[i][0] << ' ' << rows[i][1] << " 0 " << rows[i][10] << '\n';
  }
  spit(dir.path / "c.txt", coords.str());
  RunResult lift = run_strata("lift --object " + mesh + " --coords c.txt", dir.path);
  ASSERT_EQ(lift.status, 0) << lift.err;
  const auto lifted = parse_csv(lift.out);
  ASSERT_EQ(lifted.size(), 4u);
  for (std::size_t i = 1; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k)  // the foot point (cx, cy, cz), to 1e-9 of elephant's ~1.7 diagonal
      EXPECT_NEAR(std::stod(lifted[i][k]), std::stod(rows[i][3 + k]), 2e-9) << "row " << i;
  // A chart id the atlas does not have is refused in one line.
  spit(dir.path / "bad.txt", "0.5 0.5 0 100000\n");
  RunResult bad = run_strata("lift --object " + mesh + " --coords bad.txt", dir.path);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("chart 100000 does not exist"), std::string::npos) << bad.err;
  EXPECT_EQ(count_lines(bad.err), 1) << bad.err;
}

TEST(CliGeometry, ChartNoneSkipsTheChartAndKeepsEverythingElse) {
  // cow.off gets a disk parameterisation by default; --chart none leaves u, v empty and must not
  // change the closest point, z, normal or face.
  ScratchDir dir;
  spit(dir.path / "p.txt", "0 0 0\n0.3 0.1 0.2\n-0.4 0.2 0.05\n");
  const std::string mesh = "'" + kMeshDir + "/cow.off'";
  RunResult with = run_strata("project --object " + mesh + " --points p.txt", dir.path);
  RunResult without = run_strata("project --object " + mesh + " --points p.txt --chart none", dir.path);
  ASSERT_EQ(with.status, 0) << with.err;
  ASSERT_EQ(without.status, 0) << without.err;
  const auto a = parse_csv(with.out), b = parse_csv(without.out);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 1; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), 11u);
    ASSERT_EQ(b[i].size(), 11u);
    EXPECT_NE(a[i][0], "");
    EXPECT_EQ(a[i][10], "0");
    EXPECT_EQ(b[i][0], "");
    EXPECT_EQ(b[i][1], "");
    EXPECT_EQ(b[i][10], "");  // no chart, no chart id
    for (std::size_t k = 2; k < 10; ++k) EXPECT_EQ(a[i][k], b[i][k]) << "row " << i << " column " << k;
  }
  spit(dir.path / "c.txt", "0.5 0.5 0\n");
  RunResult lift = run_strata("lift --object " + mesh + " --coords c.txt --chart none", dir.path);
  EXPECT_EQ(lift.status, 2);
  EXPECT_NE(lift.err.find("chart was turned off"), std::string::npos) << lift.err;
}

struct BadCase {
  std::string name, input, args, expect_in_message;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class CliErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliErrors, OneLineStatusTwoAndNoPartialOutput) {
  const BadCase& c = GetParam();
  ScratchDir dir;
  spit(dir.path / "in.txt", c.input);
  spit(dir.path / "keep.csv", "previous contents\n");
  RunResult r = run_strata(c.args + " --out keep.csv", dir.path);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("strata: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(c.expect_in_message), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir.path / "keep.csv"), "previous contents\n");  // untouched
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))  // no temporary left behind
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliErrors,
    ::testing::Values(
        BadCase{"missing_points", "", "project --object egg --points nowhere.txt", "nowhere.txt"},
        BadCase{"unknown_spec", "1 2 3\n", "project --object teapot:3 --points in.txt", "teapot"},
        BadCase{"bad_number", "x y z\n1 2 3\n4 5 six\n", "project --object egg --points in.txt", "in.txt:3"},
        BadCase{"non_finite", "1 2 3\n1 nan 3\n", "project --object egg --points in.txt", "in.txt:2"},
        BadCase{"overflow", "1 2 1e999\n", "project --object egg --points in.txt", "1e999"},
        BadCase{"two_numbers", "1 2\n", "project --object egg --points in.txt", "expected 3 numbers"},
        BadCase{"bad_mode", "1 2 3\n", "project --object egg --points in.txt --mode fancy", "--mode"},
        BadCase{"unknown_chart", "0 0 0.1 1\n", "lift --object egg --coords in.txt", "chart 1 does not exist"},
        BadCase{"fractional_chart", "0 0 0.1 0.5\n", "lift --object egg --coords in.txt", "not a chart id"},
        BadCase{"outside_chart", "0 0 0\n2.0 0 0\n", "lift --object egg --coords in.txt", "row 2"},
        BadCase{"bad_sphere_radius", "1 2 3\n", "project --object sphere:-1 --points in.txt", "sphere"},
        BadCase{"missing_mesh", "1 2 3\n", "project --object missing.off --points in.txt", "missing.off"},
        BadCase{"not_a_mesh", "1 2 3\n", "project --object in.txt --points in.txt", "in.txt"},
        BadCase{"bad_chart", "1 2 3\n", "project --object egg --points in.txt --chart fancy", "chart source 'fancy'"},
        BadCase{"chart_on_analytic", "1 2 3\n", "project --object egg --points in.txt --chart none",
                "applies to meshes only"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace strata::test
