// `strata project --object M --points P` on every mesh of CGAL's data set, with seeded points
// near the surface and in the bounding box: exact answers (every row against a brute-force scan
// of all triangles, 1e-12 of the diagonal, as tests/geometry/test_mesh_projector.cpp) or one
// line and exit 2; never a crash, a hang or more than 60 s.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <fstream>
#include <random>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "sweep_support.hpp"

namespace strata::test {
namespace {

// Closest point on a triangle: the plane's foot if it is inside, else the nearest of the three
// clamped edges (a different method from the library's Voronoi-region walk).
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best = std::numeric_limits<double>::infinity();
  const Vec3 n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0) {
    const Vec3 q = p - n * (n.dot(p - a) / n.squaredNorm());
    if (n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 && n.dot((a - c).cross(q - c)) >= 0)
      best = (p - q).norm();
  }
  const Vec3* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 &s = *v[k], &e = *v[(k + 1) % 3];
    const double len2 = (e - s).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - s).dot(e - s) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (s + t * (e - s))).norm());
  }
  return best;
}

double brute_force_distance(const TriangleMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : m.faces)
    best = std::min(best, distance_to_triangle(p, m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]));
  return best;
}

// 200 points off random faces (up to 2 % of the diagonal either side) and 50 in the box grown by 10 %.
std::vector<Vec3> sweep_points(const TriangleMesh& m, unsigned seed) {
  Vec3 lo = m.vertices[m.faces[0][0]], hi = lo;
  for (const auto& f : m.faces)
    for (int v : f) lo = lo.cwiseMin(m.vertices[v]), hi = hi.cwiseMax(m.vertices[v]);
  const double diag = (hi - lo).norm();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, m.faces.size() - 1);
  std::uniform_real_distribution<double> U(0, 1), off(-0.02, 0.02);
  std::vector<Vec3> out;
  while (out.size() < 200) {
    const auto& f = m.faces[pick(rng)];
    const Vec3 &A = m.vertices[f[0]], &B = m.vertices[f[1]], &C = m.vertices[f[2]];
    const Vec3 n = (B - A).cross(C - A);
    const Vec3 unit = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();  // degenerate face: on it
    double a = U(rng), b = U(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    out.push_back(A + a * (B - A) + b * (C - A) + off(rng) * diag * unit);
  }
  const Vec3 pad = 0.1 * (hi - lo);
  for (int i = 0; i < 50; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = lo[k] - pad[k] + U(rng) * (hi[k] - lo[k] + 2 * pad[k]);
    out.push_back(p);
  }
  return out;
}

struct LiftCheck {
  int points = 0, without_uv = 0;
  double worst = 0;  // largest |lift(u, v, 0, chart) - foot point|
};

// strata lift with --chart CHART of every foot point's (u, v, 0, chart) in the `strata project`
// table `projected` (in dir, made with the same chart): how far the lifted points are from the feet.
// `projected` empty: strata project is run first on points.csv.
LiftCheck lift_round_trip(const std::string& path, const std::string& chart, const TriangleMesh& mesh,
                          const std::filesystem::path& dir, std::string projected = "") {
  LiftCheck out;
  const std::string object = " --object '" + path + "' --chart " + chart;
  if (projected.empty()) {
    projected = "proj.csv";
    const RunResult p = run_strata_within(60, "project" + object + " --points points.csv --out " + projected, dir);
    EXPECT_EQ(p.status, 0) << path << ": " << p.err;
  }
  std::ifstream in(dir / projected);
  std::string line;
  std::getline(in, line);
  std::ostringstream coords;
  std::vector<Vec3> feet;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    f.resize(11);
    if (f[0].empty()) {
      const auto& t = mesh.faces[std::stoi(f[9])];
      const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      if (n.norm() != 0) ++out.without_uv;
      continue;
    }
    coords << f[0] << ' ' << f[1] << " 0 " << f[10] << '\n';
    feet.emplace_back(std::stod(f[3]), std::stod(f[4]), std::stod(f[5]));
  }
  {
    std::ofstream c(dir / "coords.csv");
    c << coords.str();
  }
  const RunResult l = run_strata_within(60, "lift" + object + " --coords coords.csv --out lifted.csv", dir);
  EXPECT_EQ(l.status, 0) << path << ": " << l.err;
  std::ifstream lifted(dir / "lifted.csv");
  std::getline(lifted, line);
  for (const Vec3& foot : feet) {
    if (!std::getline(lifted, line)) {
      ADD_FAILURE() << path << ": lift wrote fewer rows than it was given";
      break;
    }
    std::stringstream ls(line);
    Vec3 x;
    std::string field;
    for (int k = 0; k < 3; ++k) {
      std::getline(ls, field, ',');
      x[k] = std::stod(field);
    }
    out.worst = std::max(out.worst, (x - foot).norm());
    ++out.points;
  }
  return out;
}

class SweepProject : public ::testing::TestWithParam<std::string> {};

TEST_P(SweepProject, AnswersExactlyOrRefusesInOneLine) {
  const std::string file = GetParam();
  const std::string path = std::string(STRATA_MESH_DIR) + "/" + file;
  ScratchDir dir;
  TriangleMesh mesh;
  std::string load_error;
  try {
    mesh = load_mesh(path);
  } catch (const Error& e) {
    load_error = e.what();
  }
  const std::vector<Vec3> points = load_error.empty() ? sweep_points(mesh, 1234) : std::vector<Vec3>{Vec3::Zero()};
  {
    std::ofstream out(dir.path / "points.csv");
    out.precision(17);
    for (const Vec3& p : points) out << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_strata_within(60, "project --object '" + path + "' --points points.csv --out out.csv", dir.path);
  const double seconds = seconds_since(t0);
  ASSERT_NE(r.status, 124) << file << ": took more than 60 s";
  EXPECT_LT(seconds, 60) << file;
  if (r.status != 0) {
    expect_one_line_refusal(r, file);
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.csv")) << file << ": partial output";
    if (!load_error.empty()) EXPECT_NE(r.err.find(load_error), std::string::npos) << r.err;
    std::cout << "sweep: project " << file << " refused in " << seconds << " s: " << r.err;
    return;
  }
  ASSERT_TRUE(load_error.empty()) << file << ": the command line answered but load_mesh refused: " << load_error;
  std::ifstream in(dir.path / "out.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "u,v,z,cx,cy,cz,nx,ny,nz,face,chart");
  Vec3 lo = mesh.vertices[mesh.faces[0][0]], hi = lo;
  for (const auto& f : mesh.faces)
    for (int v : f) lo = lo.cwiseMin(mesh.vertices[v]), hi = hi.cwiseMax(mesh.vertices[v]);
  const double tol = 1e-12 * (hi - lo).norm();
  std::size_t row = 0;
  double worst = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(row, points.size()) << file << ": more rows than points";
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    // getline drops the trailing empty field of a row without chart ("...,face,").
    ASSERT_TRUE(f.size() == 11u || (f.size() == 10u && line.back() == ',')) << file << ": row " << row << ": " << line;
    const Vec3& p = points[row];
    const double z = std::stod(f[2]);
    const Vec3 c(std::stod(f[3]), std::stod(f[4]), std::stod(f[5]));
    const double d = brute_force_distance(mesh, p);
    worst = std::max({worst, std::abs(std::abs(z) - d), std::abs((p - c).norm() - d)});
    ASSERT_NEAR(std::abs(z), d, tol) << file << ": row " << row;
    ASSERT_NEAR((p - c).norm(), d, tol) << file << ": row " << row;
    ++row;
  }
  ASSERT_EQ(row, points.size()) << file;
  std::cout << "sweep: project " << file << " answered " << row << " points (" << mesh.faces.size()
            << " triangles, " << mesh.triangulated_polygons << " polygons triangulated) in " << seconds
            << " s, worst error " << worst / (hi - lo).norm() << " of the diagonal\n";

  // Every foot point on a face of non-zero area has (chart, u, v), and `strata lift` of
  // (u, v, 0, chart) returns it to 1e-9 of the diagonal (#12: every loadable mesh has charts).
  // A one-chart disk map that squeezes part of the mesh into tiny uv triangles cannot: there the
  // same must hold with --chart atlas, and the disk map's own error is reported (and bounded).
  const double diag = (hi - lo).norm();
  const LiftCheck automatic = lift_round_trip(path, "auto", mesh, dir.path, "out.csv");  // the table checked above
  EXPECT_EQ(automatic.without_uv, 0) << file << ": foot points on non-degenerate faces without (u, v)";
  if (automatic.worst > 1e-9 * diag) {
    const LiftCheck atlas = lift_round_trip(path, "atlas", mesh, dir.path);
    EXPECT_EQ(atlas.without_uv, 0) << file;
    EXPECT_LE(atlas.worst, 1e-9 * diag) << file << " with --chart atlas";
    EXPECT_LE(automatic.worst, 1e-5 * diag) << file;
    std::cout << "sweep: lift " << file << ": the default chart returns foot points to " << automatic.worst / diag
              << " of the diagonal (a squeezing disk map), the atlas to " << atlas.worst / diag << "\n";
    return;
  }
  std::cout << "sweep: lift " << file << " returned " << automatic.points << " foot points, worst "
            << automatic.worst / diag << " of the diagonal\n";
}

INSTANTIATE_TEST_SUITE_P(DataSet, SweepProject, ::testing::ValuesIn(data_set_meshes()),
                         [](const auto& info) { return test_name(info.param); });

}  // namespace
}  // namespace strata::test
