// Bad input files and values (issue 10): exit 2, one line "strata: ...", no output file,
// never a crash, a hang or a silently wrong answer.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <random>

#include "cli_support.hpp"

namespace strata::test {
namespace {

struct BadFile {
  std::string name, file, content, args, expect;
};
void PrintTo(const BadFile& c, std::ostream* os) { *os << c.name; }

class CliBadInputs : public ::testing::TestWithParam<BadFile> {};

const char* kTriangle = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

std::string garbage(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

std::string binary_stl_claiming(std::uint32_t triangles) {
  std::string s(84 + 50, '\0');
  std::memcpy(s.data() + 80, &triangles, 4);
  return s;
}

TEST_P(CliBadInputs, OneLineStatusTwoNoOutputFile) {
  const BadFile& c = GetParam();
  ScratchDir dir;
  spit(dir.path / "tri.off", kTriangle);
  spit(dir.path / "points.csv", "0.2 0.2 0.5\n");
  if (!c.file.empty()) std::ofstream(dir.path / c.file, std::ios::binary) << c.content;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_strata_within(60, c.args + " --out out.csv", dir.path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("strata: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "out.csv"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  EXPECT_LT(seconds, 10.0) << "refusing should be immediate";
}

const std::string kProject = "project --points points.csv --object ";

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInputs,
    ::testing::Values(
        BadFile{"mesh_nan", "m.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", kProject + "m.off", "m.off"},
        BadFile{"mesh_inf", "m.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", kProject + "m.obj", "m.obj"},
        // Crashed with a segmentation fault before the coordinate limit.
        BadFile{"mesh_1e308", "m.off", "OFF\n3 1 0\n-1e308 -1e308 -1e308\n1e308 -1e308 0\n0 1e308 1e308\n3 0 1 2\n",
                kProject + "m.off", "above the limit of 1e18"},
        BadFile{"mesh_index_out_of_range", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", kProject + "m.off",
                "m.off"},
        BadFile{"mesh_header_billion_vertices", "m.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                kProject + "m.off", "declares 1000000000 vertices"},
        BadFile{"mesh_header_billion_ply", "m.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                "property float y\nproperty float z\nend_header\n",
                kProject + "m.ply", "declares"},
        BadFile{"mesh_stl_billion_triangles", "m.stl", binary_stl_claiming(1000000000u), kProject + "m.stl",
                "binary STL"},
        BadFile{"mesh_face_billion_corners", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
                kProject + "m.off", "declares 1000000000 corners"},
        BadFile{"mesh_empty_off", "m.off", "", kProject + "m.off", "is empty"},
        BadFile{"mesh_empty_stl", "m.stl", "", kProject + "m.stl", "is empty"},
        BadFile{"mesh_garbage_off", "m.off", garbage(1, 4096), kProject + "m.off", "m.off"},
        BadFile{"mesh_garbage_ply", "m.ply", "ply\n" + garbage(2, 4096), kProject + "m.ply", "m.ply"},
        BadFile{"mesh_garbage_obj", "m.obj", garbage(3, 4096), kProject + "m.obj", "m.obj"},
        BadFile{"mesh_two_corner_face", "m.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n",
                kProject + "m.off", "face 1 (2 corners)"},
        BadFile{"points_nan_first_row", "p.csv", "nan,nan,nan\n", "project --object tri.off --points p.csv",
                "p.csv:1"},
        BadFile{"points_1e300", "p.csv", "0 0 0\n1e300 0 0\n", "project --object tri.off --points p.csv", "p.csv:2"},
        BadFile{"points_garbage", "p.csv", garbage(4, 512),
                "project --object tri.off --points p.csv", "p.csv"}),
    [](const auto& info) { return info.param.name; });

// `strata plan --translate 1e300,0,0` ran for minutes; the request is refused up front.
struct BadPlanValue {
  std::string name, args, expect;
};
void PrintTo(const BadPlanValue& c, std::ostream* os) { *os << c.name; }
class CliPlanLimits : public ::testing::TestWithParam<BadPlanValue> {};

TEST_P(CliPlanLimits, RefusedUpFrontWithTheLimit) {
  const BadPlanValue& c = GetParam();
  ScratchDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_strata_within(60, "plan --out run " + c.args, dir.path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "run"));
  EXPECT_LT(seconds, 10.0);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliPlanLimits,
    ::testing::Values(BadPlanValue{"translate_1e300", "--translate 1e300,0,0", "at most 1e18"},
                      BadPlanValue{"translate_1e10", "--translate 1e10,0,0", "at most 10000"},
                      BadPlanValue{"translate_norm_above_float", "--translate 1e17,1e17,1e17", "at most 10000"},
                      BadPlanValue{"angle_1e9_degrees", "--angle 1e9", "at most 10000"},
                      BadPlanValue{"angle_nan", "--angle nan", "--angle"},
                      // Not a limit, but the same rule: the line says why and what to supply.
                      BadPlanValue{"point_cloud", "--object '" STRATA_MESH_DIR "/b9.ply'",
                                   "a point cloud needs a surface reconstruction"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace strata::test
