// Replays the fuzzers' seed corpus (tests/fuzz/corpus/<target>/) and every input a fuzzer
// found a problem with (tests/fuzz/regressions/<target>/) through the same code as the
// fuzz targets: each must end normally or with strata::Error (fuzz_targets.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <vector>

#include "fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;
using Target = std::function<void(const std::uint8_t*, std::size_t)>;

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(STRATA_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void replay(const std::string& target, const Target& run) {
  const std::vector<fs::path> files = inputs(target);
  ASSERT_FALSE(files.empty()) << "no seed inputs for " << target << " under tests/fuzz/corpus";
  for (const fs::path& p : files) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())) << p;
  }
}

TEST(FuzzRegressions, MeshOff) { replay("mesh_off", [](auto d, auto n) { strata::fuzz::mesh_file(d, n, ".off"); }); }
TEST(FuzzRegressions, MeshObj) { replay("mesh_obj", [](auto d, auto n) { strata::fuzz::mesh_file(d, n, ".obj"); }); }
TEST(FuzzRegressions, MeshPly) { replay("mesh_ply", [](auto d, auto n) { strata::fuzz::mesh_file(d, n, ".ply"); }); }
TEST(FuzzRegressions, MeshStl) { replay("mesh_stl", [](auto d, auto n) { strata::fuzz::mesh_file(d, n, ".stl"); }); }
TEST(FuzzRegressions, PointCsv) { replay("point_csv", strata::fuzz::point_csv); }
TEST(FuzzRegressions, HandJson) { replay("hand_json", strata::fuzz::hand_json); }
TEST(FuzzRegressions, CliValues) { replay("cli_values", strata::fuzz::cli_values); }

}  // namespace
