// Disk parameterisations kept between runs: the chart read back is the chart computed, bit for
// bit, and a damaged or foreign cache file is never used as it is.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>

#include <filesystem>
#include <fstream>

#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_object.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;

std::vector<std::array<Vec2, 3>> chart_of(const TriangleMesh& mesh, const std::string& cache) {
  MeshObjectOptions o;
  o.chart_cache = cache;
  const MeshObject object(mesh, "cow.off", o);
  EXPECT_EQ(object.chart_source(), ChartSource::parameterization);
  return object.chart()->corner_uv();
}

std::vector<fs::path> uv_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".uv") out.push_back(e.path());
  return out;
}

void expect_same_bits(const std::vector<std::array<Vec2, 3>>& a, const std::vector<std::array<Vec2, 3>>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]), 0);
}

TEST(ChartCache, AStoredParameterizationIsReadBackAsComputed) {
  const fs::path dir = fs::temp_directory_path() / ("strata-chart-cache-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const TriangleMesh cow = load_mesh(STRATA_MESH_DIR "/cow.off");
  const auto computed = chart_of(cow, "");
  expect_same_bits(chart_of(cow, dir.string()), computed);  // computed, then stored
  ASSERT_EQ(uv_files(dir).size(), 1u);  // beside the projector's file (test_projector_cache.cpp)
  const fs::path file = uv_files(dir)[0];
  expect_same_bits(chart_of(cow, dir.string()), computed);  // read back

  // A file whose corners were changed (the checksum, and here the bijectivity check, tell): recomputed.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40 + 48 * 10);  // header, then face 10's corners: all at one point (degenerate)
    const double zero[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    f.write(reinterpret_cast<const char*>(zero), sizeof zero);
  }
  expect_same_bits(chart_of(cow, dir.string()), computed);
  // A changed corner that keeps the chart bijective: only the checksum tells.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40 + 48 * 20);
    const double moved = computed[20][0].x() + 1e-12;
    f.write(reinterpret_cast<const char*>(&moved), sizeof moved);
  }
  expect_same_bits(chart_of(cow, dir.string()), computed);
  // A truncated file, or one of another mesh (the same name by copy), is a miss.
  fs::resize_file(file, fs::file_size(file) / 2);
  expect_same_bits(chart_of(cow, dir.string()), computed);
  TriangleMesh moved = cow;
  moved.vertices[0].x() += 1e-9;  // another mesh: another file
  chart_of(moved, dir.string());
  EXPECT_EQ(uv_files(dir).size(), 2u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace strata
