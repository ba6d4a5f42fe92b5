// Bad mesh and point input is refused with strata::Error, before any large allocation and
// never with a crash: non-finite or huge coordinates, indices out of range, headers that
// promise more than the file holds, empty files, binary garbage.
#include <gtest/gtest.h>

#include <cstdint>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/point_io.hpp"

using namespace strata;

namespace {

struct TempFile {
  std::string path;
  TempFile(const std::string& name, const std::string& bytes) {
    path = (std::filesystem::temp_directory_path() / ("strata-limits-" + std::to_string(::getpid()) + "-" + name)).string();
    std::ofstream(path, std::ios::binary) << bytes;
  }
  ~TempFile() { std::filesystem::remove(path); }
};

// load_mesh must throw strata::Error whose message contains `expected`.
void expect_refused(const std::string& name, const std::string& bytes, const std::string& expected) {
  const TempFile f(name, bytes);
  try {
    load_mesh(f.path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << name << ": " << e.what();
  }
}

TEST(MeshLimits, NonFiniteCoordinatesAreRefused) {
  expect_refused("nan.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "mesh file");
  expect_refused("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "mesh file");
  expect_refused("overflow.off", "OFF\n3 1 0\n1e400 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "mesh file");
}

TEST(MeshLimits, HugeCoordinatesAreRefusedWithTheLimit) {
  // This file crashed `strata project` (Embree's build on infinite float boxes).
  expect_refused("huge.off", "OFF\n3 1 0\n-1e308 -1e308 -1e308\n1e308 -1e308 0\n0 1e308 1e308\n3 0 1 2\n",
                 "above the limit of 1e18");
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1e300, 0, 0), Vec3(0, 1, 0)};
  m.faces = {{0, 1, 2}};
  EXPECT_THROW(MeshProjector{m}, Error);
  m.vertices[1] = Vec3(1, 0, 0);
  const MeshProjector ok(m);
  EXPECT_THROW(ok.closest(Vec3(1e300, 0, 0)), Error);
  EXPECT_NO_THROW(ok.closest(Vec3(1e17, 0, 0)));
}

TEST(MeshLimits, FaceIndexOutOfRangeIsRefused) {
  expect_refused("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "mesh file");
  expect_refused("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "mesh file");
  expect_refused("index-quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 3 4\n", "mesh file");
}

TEST(MeshLimits, HeaderThatPromisesMoreThanTheFileHoldsIsRefusedBeforeAllocating) {
  // 10^9 vertices in a ~60-byte file: refused from the header, not after allocating 24 GB.
  expect_refused("billion.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "declares 1000000000 vertices");
  expect_refused("billion-faces.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "declares");
  expect_refused("billion.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                 "declares 1000000000 'vertex' elements");
  std::string stl(84, '\0');
  const std::uint32_t n = 1000000000u;
  std::memcpy(stl.data() + 80, &n, 4);
  expect_refused("billion.stl", stl, "1000000000 triangles (binary STL)");
}

TEST(MeshLimits, FaceThatClaimsMoreCornersThanTheFileHoldsIsRefusedBeforeAllocating) {
  // CGAL resizes a polygon to its declared corner count first: 10^9 corners would be 8 GB.
  expect_refused("corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
                 "face 0 declares 1000000000 corners");
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  expect_refused("corners.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n",
                 "list of 4000000000 items");
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header;
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint32_t face[4] = {4000000000u, 0, 1, 2};
  binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz).append(reinterpret_cast<const char*>(face), sizeof face);
  expect_refused("corners-binary.ply", binary, "list of 4000000000 items");
  binary.replace(binary.size() - 16, 4, "\x03\0\0\0", 4);  // the same file with a count of 3 loads
  const TempFile ok("corners-ok.ply", binary);
  EXPECT_EQ(load_mesh(ok.path).faces.size(), 1u);
}

// Found by fuzzing (tests/fuzz/regressions): a face with a repeated vertex made the closest point
// 0 / 0 = NaN on its zero-length edge, no candidate was chosen, and strata project crashed.
TEST(MeshLimits, FaceWithARepeatedVertexProjectsOntoItsSegment) {
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  for (const std::array<int, 3> f : {std::array<int, 3>{1, 1, 2}, {1, 2, 2}, {2, 1, 1}, {1, 2, 1}}) {
    m.faces = {f};
    const MeshProjector proj(m);
    const MeshPoint r = proj.closest(Vec3(0.1, 0.2, 0.3));
    EXPECT_NEAR((r.point - Vec3(0.45, 0.55, 0)).norm(), 0, 1e-15) << f[0] << f[1] << f[2];  // on segment 1-2
    EXPECT_NEAR(std::abs(r.signed_distance), std::sqrt(0.335), 1e-15);
  }
}

TEST(MeshLimits, MeshOfOnePointIsRefused) {
  // Found by fuzzing: every face collapsed to one vertex gave 0 / 0 grid cells (UB, then a hang risk).
  TriangleMesh m;
  m.vertices = {Vec3(1, 2, 3), Vec3(5, 5, 5)};
  m.faces = {{0, 0, 0}};
  try {
    MeshProjector{m};
    ADD_FAILURE() << "a one-point mesh was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zero extent"), std::string::npos) << e.what();
  }
}

TEST(MeshLimits, CoffVertexWithTwoOrMissingColourValuesIsRefused) {
  // CGAL 5.5 reads three colour values past the end of such a line (heap overflow, found by fuzzing).
  expect_refused("colour2.off", "COFF\n3 1 0\n0 0 0 255 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertex 0 has 2 colour values");
  expect_refused("colour-short.off", "COFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "vertex 1 has 2 numbers");
  const TempFile ok("colours.off", "COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0.5 0.5 0.5 1\n0 1 0 7\n3 0 1 2\n");
  EXPECT_EQ(load_mesh(ok.path).faces.size(), 1u);
}

TEST(MeshLimits, PlyPropertyBeforeAnyElementIsRefused) {
  // CGAL 5.5's PLY reader calls back() on its empty element list for this header (found by fuzzing).
  expect_refused("property-first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "before any 'element'");
}

TEST(MeshLimits, EmptyFilesAreRefused) {
  for (const char* name : {"empty.off", "empty.obj", "empty.ply", "empty.stl"}) expect_refused(name, "", "is empty");
  expect_refused("blank.obj", "\n\n# nothing\n", "blank.obj");
  expect_refused("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces");
}

TEST(MeshLimits, BinaryGarbageIsRefusedNotCrashedOn) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (const char* ext : {".off", ".obj", ".ply", ".stl"})
    for (int trial = 0; trial < 20; ++trial) {
      std::string bytes(64 + 97 * trial, '\0');
      for (char& c : bytes) c = static_cast<char>(byte(rng));
      if (trial % 4 == 1) bytes.replace(0, 4, "OFF\n");
      if (trial % 4 == 2) bytes.replace(0, 4, "ply\n");
      if (trial % 4 == 3) bytes.replace(0, 6, "solid ");
      const TempFile f("garbage" + std::to_string(trial) + ext, bytes);
      try {
        const TriangleMesh m = load_mesh(f.path);
        // Garbage that happens to parse must at least be a valid mesh.
        EXPECT_NO_THROW(validate_mesh(m)) << f.path;
      } catch (const Error&) {
        SUCCEED();
      }
    }
}

TEST(PointLimits, NonFiniteAndHugePointsAreRefusedNotSkipped) {
  for (const char* text : {"1e300,0,0\n", "nan,nan,nan\n", "0,0,inf\n", "1e400 0 0\n", "x,y,z\n1e19,0,0\n"}) {
    std::istringstream in(text);
    try {
      read_triples(in, "points.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("at most 1e18"), std::string::npos) << e.what();
    }
  }
  std::istringstream ok("x,y,z\n1e17,0,-1e17\n");
  EXPECT_EQ(read_triples(ok, "points.csv").size(), 1u);
}

}  // namespace
