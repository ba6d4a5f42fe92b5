#pragma once
// The data-set sweeps (issue 10): every mesh file of CGAL's data set, run through the command
// line as a user would. A file either answers or is refused with one line "strata: ..."; each
// test prints one "sweep:" line (answered / refused and why, seconds) for docs/mesh-projection.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "../cli/cli_support.hpp"

namespace strata::test {

/// The data set's mesh files (OFF, OBJ, PLY, STL), sorted by name.
inline std::vector<std::string> data_set_meshes() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(STRATA_MESH_DIR, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// A gtest-safe name for a file: letters and digits only.
inline std::string test_name(const std::string& file) {
  std::string s;
  for (char c : file) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return s;
}

/// Checks the shape of a refusal: status 2 and exactly one line starting "strata: ".
inline void expect_one_line_refusal(const RunResult& r, const std::string& file) {
  EXPECT_EQ(r.status, 2) << file << ": " << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << file << ": " << r.err;
  EXPECT_EQ(r.err.rfind("strata: ", 0), 0u) << file << ": " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << file << ": " << r.err;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace strata::test
