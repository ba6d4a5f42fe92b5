// Built projectors kept between runs (next to the chart cache): a projector read back gives the same
// report and the same answers as one built, bit for bit, and a damaged, truncated, foreign or
// other-build file is never used: the projector is built again and the file written anew. Whether a
// run used the file or wrote it is told by its modification time, set back a day before each run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/mesh_projector.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;

struct Answers {
  MeshReport report;
  std::vector<MeshPoint> closest;
  std::vector<double> winding;
};

// Points near the surface and in a box three times the mesh's, the same for every projector.
std::vector<Vec3> query_points(const TriangleMesh& mesh) {
  Box3 box;
  for (const Vec3& p : mesh.vertices) box.lo = box.lo.cwiseMin(p), box.hi = box.hi.cwiseMax(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(mesh.vertices.size()) - 1);
  std::vector<Vec3> out;
  for (int i = 0; i < 400; ++i)
    out.push_back(mesh.vertices[vertex(rng)] + 0.02 * box.diagonal() * Vec3(U(rng), U(rng), U(rng)));
  for (int i = 0; i < 100; ++i)
    out.push_back(box.center() + 1.5 * Vec3(U(rng), U(rng), U(rng)).cwiseProduct(box.hi - box.lo));
  return out;
}

Answers answers(const TriangleMesh& mesh, const std::string& cache) {
  MeshObjectOptions o;
  o.chart = ChartSource::none;  // the projector only: no chart file beside it
  o.chart_cache = cache;
  const MeshObject object(mesh, "mesh", o);
  Answers a{object.report(), {}, {}};
  EXPECT_EQ(&object.report(), &object.projector().report());
  for (const Vec3& p : query_points(mesh)) {
    a.closest.push_back(object.projector().closest(p));
    a.winding.push_back(object.projector().winding_number(p));
  }
  a.closest.push_back(object.projector().closest_near(a.closest[0].point, a.closest[1]));
  return a;
}

void expect_same(const Answers& a, const Answers& b) {
  EXPECT_EQ(a.report.summary(), b.report.summary());
  EXPECT_EQ(a.report.self_intersecting_faces, b.report.self_intersecting_faces);
  EXPECT_EQ(a.report.genus, b.report.genus);
  EXPECT_EQ(a.report.components, b.report.components);
  ASSERT_EQ(a.closest.size(), b.closest.size());
  for (std::size_t i = 0; i < a.closest.size(); ++i) {
    const MeshPoint &x = a.closest[i], &y = b.closest[i];
    EXPECT_TRUE(x.point == y.point && x.normal == y.normal && x.signed_distance == y.signed_distance &&
                x.face == y.face && x.barycentric == y.barycentric && x.ties == y.ties)
        << "query " << i;
  }
  EXPECT_EQ(a.winding, b.winding);
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& file, const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; }

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  return out;
}

class ProjectorCache : public ::testing::TestWithParam<const char*> {};

TEST_P(ProjectorCache, AStoredProjectorAnswersAsABuiltOneAndADamagedFileIsRebuilt) {
  const fs::path dir = fs::temp_directory_path() / ("strata-projector-cache-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const TriangleMesh mesh = load_mesh(std::string(STRATA_MESH_DIR) + "/" + GetParam());
  const Answers built = answers(mesh, "");

  expect_same(answers(mesh, dir.string()), built);  // built, then stored
  const std::vector<fs::path> files = files_in(dir);
  ASSERT_EQ(files.size(), 1u);
  const fs::path file = files[0];
  const std::string good = slurp(file);

  // Read back: the same answers, and the file is not written again (its time stays where it was set).
  const auto old_time = fs::file_time_type::clock::now() - std::chrono::hours(24);
  fs::last_write_time(file, old_time);
  expect_same(answers(mesh, dir.string()), built);
  EXPECT_EQ(fs::last_write_time(file), old_time) << "the stored projector was not used";

  // Every kind of damage is a miss: the projector is built again and the file rewritten, whole.
  auto damaged = [&](const std::string& what, const std::string& bytes) {
    SCOPED_TRACE(what);
    spit(file, bytes);
    fs::last_write_time(file, old_time);
    expect_same(answers(mesh, dir.string()), built);
    EXPECT_NE(fs::last_write_time(file), old_time) << "the damaged file was not replaced";
    EXPECT_EQ(slurp(file).size(), good.size());
    fs::last_write_time(file, old_time);  // and what replaced it is used by the next run
    expect_same(answers(mesh, dir.string()), built);
    EXPECT_EQ(fs::last_write_time(file), old_time);
  };
  for (const double at : {0.3, 0.6, 0.95}) {  // one bit of the vertices, the sign data, the tree
    std::string bytes = good;
    bytes[static_cast<std::size_t>(at * static_cast<double>(bytes.size()))] ^= 0x10;
    damaged("a flipped bit at " + std::to_string(at), bytes);
  }
  damaged("a truncated file", good.substr(0, good.size() / 2));
  damaged("a byte more", good + "x");
  damaged("an empty file", "");
  {
    std::string bytes = good;
    bytes[20] ^= 1;  // the fingerprint of the build that wrote it
    damaged("another build of strata", bytes);
  }
  {
    std::string bytes = good;
    bytes[3] = 'X';  // the magic
    damaged("another format", bytes);
  }

  // A file of another mesh under this mesh's name (a copy, a hash collision) is a miss as well.
  TriangleMesh moved = mesh;
  moved.vertices[mesh.faces[0][0]].x() += 1e-9;
  const Answers moved_built = answers(moved, "");
  expect_same(answers(moved, dir.string()), moved_built);
  ASSERT_EQ(files_in(dir).size(), 2u);
  fs::path moved_file;
  for (const fs::path& f : files_in(dir))
    if (f != file) moved_file = f;
  spit(moved_file, good);
  expect_same(answers(moved, dir.string()), moved_built);
  EXPECT_NE(slurp(moved_file), good) << "the other mesh's file was not replaced";
  fs::remove_all(dir);
}

// cow: closed and self-intersecting (winding-number rule, side labels); armadillo: clean
// (pseudo-normals); lion: open, five borders. (Meshes below 4096 faces are not stored.)
INSTANTIATE_TEST_SUITE_P(Meshes, ProjectorCache, ::testing::Values("cow.off", "armadillo.off", "lion.off"));

TEST(ProjectorCacheSmall, MeshesBelow4096FacesAreNotStored) {
  const fs::path dir = fs::temp_directory_path() / ("strata-projector-cache-small-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const TriangleMesh head = load_mesh(STRATA_MESH_DIR "/head.off");  // 2918 faces
  ASSERT_LT(head.faces.size(), 4096u);
  expect_same(answers(head, dir.string()), answers(head, ""));
  EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace strata
