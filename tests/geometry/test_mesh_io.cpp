// load_mesh: formats, OBJ texture coordinates, and the errors a user gets for bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace fs = std::filesystem;
using namespace strata;

namespace {

fs::path temp_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("strata_mesh_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// Error message of load_mesh(path), or "" if it did not throw.
std::string load_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kTetraOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

}  // namespace

TEST(MeshIo, ReadsTheSameTetrahedronFromEveryFormat) {
  const std::string off = write_file("tetra.off", kTetraOff);
  const std::string obj = write_file("tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string ply = write_file("tetra.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                     "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                                     "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  std::string stl = "solid t\n";
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k : t) stl += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  const std::string stl_path = write_file("tetra.stl", stl);
  for (const auto& path : {off, obj, ply, stl_path}) {
    SCOPED_TRACE(path);
    const TriangleMesh m = load_mesh(path);
    ASSERT_EQ(m.faces.size(), 4u);
    EXPECT_FALSE(m.has_uv());
    const MeshReport r = validate_mesh(m);
    EXPECT_EQ(r.vertices, 4u);  // STL corners are merged into shared vertices
    EXPECT_TRUE(r.closed());
    EXPECT_TRUE(r.manifold());
    EXPECT_EQ(r.genus, 0);
    EXPECT_TRUE(r.clean()) << r.summary();
  }
}

TEST(MeshIo, ObjTextureCoordinatesRoundTrip) {
  // Random (u, v) per corner, written with %.17g, read back exactly; a seam vertex has two (u, v).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 3.0);
  std::vector<Vec2> vt(6);
  for (auto& t : vt) t = Vec2(U(rng), U(rng));
  std::ostringstream s;
  s.precision(17);
  s << "# tetra with texture\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  for (const auto& t : vt) s << "vt " << t.x() << " " << t.y() << "\n";
  const int faces[4][3] = {{1, 3, 2}, {1, 2, 4}, {1, 4, 3}, {2, 3, 4}};
  const int tex[4][3] = {{1, 2, 3}, {4, 5, 6}, {1, 6, 2}, {3, 2, -1}};  // -1: relative (the last vt)
  for (int f = 0; f < 4; ++f) {
    s << "f";
    for (int k = 0; k < 3; ++k) s << " " << faces[f][k] << "/" << tex[f][k] << (f == 1 ? "/1" : "");
    s << "\n";
  }
  const TriangleMesh m = load_mesh(write_file("tex.obj", s.str()));
  ASSERT_TRUE(m.has_uv());
  ASSERT_EQ(m.corner_uv.size(), 4u);
  Vec2 lo = Vec2::Constant(1e300), hi = -lo;
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.faces[f][k], faces[f][k] - 1);
      const int t = tex[f][k] > 0 ? tex[f][k] - 1 : 6 + tex[f][k];
      EXPECT_EQ(m.corner_uv[f][k], vt[t]) << "face " << f << " corner " << k;
      lo = lo.cwiseMin(vt[t]), hi = hi.cwiseMax(vt[t]);
    }
  ASSERT_TRUE(m.uv_domain.has_value());
  EXPECT_EQ(m.uv_domain->u_min, lo.x());
  EXPECT_EQ(m.uv_domain->u_max, hi.x());
  EXPECT_EQ(m.uv_domain->v_min, lo.y());
  EXPECT_EQ(m.uv_domain->v_max, hi.y());
  EXPECT_FALSE(m.uv_domain->v_periodic);
}

TEST(MeshIo, ObjWithTextureOnSomeFacesOnlyIsAnError) {
  const std::string p = write_file("partial.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                                  "f 1/1 3/3 2/2\nf 1 2 4\nf 1/1 4/2 3/3\nf 2/1 3/2 4/3\n");
  EXPECT_NE(load_error(p).find("1 faces do not reference them"), std::string::npos) << load_error(p);
}

TEST(MeshIo, ErrorsSayWhatIsWrong) {
  const std::string missing = (temp_dir() / "does_not_exist.off").string();
  EXPECT_NE(load_error(missing).find("does not exist"), std::string::npos) << load_error(missing);

  const std::string ext = write_file("tetra.xyz", kTetraOff);
  EXPECT_NE(load_error(ext).find("unknown extension '.xyz'"), std::string::npos) << load_error(ext);

  const std::string quads = write_file("quads.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                                                    "4 0 1 2 3\n3 0 1 4\n4 1 2 4 0\n");
  // Quads are no longer an error: they are triangulated on load (test_mesh_io_triangulate.cpp).
  const TriangleMesh q = load_mesh(quads);
  EXPECT_EQ(q.faces.size(), 5u);
  EXPECT_EQ(q.triangulated_polygons, 2u);

  const std::string garbage = write_file("garbage.off", "OFF\n4 4 0\n0 0 zero\nhello world\n");
  EXPECT_NE(load_error(garbage).find("could not be parsed"), std::string::npos) << load_error(garbage);

  const std::string garbage_obj = write_file("garbage.obj", "v 0 0 0\nthis is not obj\n");
  EXPECT_NE(load_error(garbage_obj).find("could not be parsed"), std::string::npos) << load_error(garbage_obj);

  const std::string nan = write_file("nan.off", "OFF\n4 4 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string n = load_error(nan);
  EXPECT_TRUE(n.find("non-finite") != std::string::npos || n.find("could not be parsed") != std::string::npos) << n;
  EXPECT_NE(n, "");

  const std::string nan_obj = write_file("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n");
  const std::string no = load_error(nan_obj);
  EXPECT_TRUE(no.find("non-finite") != std::string::npos || no.find("could not be parsed") != std::string::npos) << no;

  const std::string empty = write_file("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_NE(load_error(empty).find("no faces"), std::string::npos) << load_error(empty);

  // CGAL's OFF and OBJ readers reject an out-of-range index themselves (parse failure); its PLY reader
  // does not, so strata's own check is what reports it there.
  const std::string range = write_file("range.ply",
                                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_NE(load_error(range).find("references vertex 7 but there are 3 vertices (index out of range)"), std::string::npos)
      << load_error(range);
  const std::string range_obj = write_file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  EXPECT_NE(load_error(range_obj), "");
}
