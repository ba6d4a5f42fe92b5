#pragma once
// Test helpers for the smooth shell: an independent OFF reader, sphere meshes, and an
// independent brute-force inverse (companion-matrix cubic roots over every nearby face).
#include "test_random.hpp"
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/smooth_shell.hpp"

namespace smooth_test {

using strata::TriangleMesh;
using strata::Vec3;

/// Minimal OFF reader (polygons fan-triangulated), independent of the library's IO.
inline TriangleMesh read_off(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> tokens;
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string t;
    while (ls >> t) tokens.push_back(t);
  }
  std::size_t i = 0;
  if (tokens.at(i) == "OFF") ++i;
  const int nv = std::stoi(tokens.at(i++)), nf = std::stoi(tokens.at(i++));
  ++i;  // edges
  TriangleMesh m;
  for (int v = 0; v < nv; ++v, i += 3)
    m.vertices.emplace_back(std::stod(tokens.at(i)), std::stod(tokens.at(i + 1)), std::stod(tokens.at(i + 2)));
  for (int f = 0; f < nf; ++f) {
    const int k = std::stoi(tokens.at(i++));
    std::vector<int> ids(k);
    for (int j = 0; j < k; ++j) ids[j] = std::stoi(tokens.at(i++));
    for (int j = 1; j + 1 < k; ++j) m.faces.push_back({ids[0], ids[j], ids[j + 1]});
  }
  return m;
}

inline std::string mesh_path(const std::string& name) { return std::string(STRATA_MESH_DIR) + "/" + name; }

/// Icosahedron subdivided `levels` times, vertices on the sphere of radius r.
inline TriangleMesh icosphere(int levels, double r = 1.0) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
             {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& v : m.vertices) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      const int id = static_cast<int>(m.vertices.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> faces;
    for (const auto& f : m.faces) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      faces.push_back({f[0], a, c});
      faces.push_back({f[1], b, a});
      faces.push_back({f[2], c, b});
      faces.push_back({a, b, c});
    }
    m.faces = faces;
  }
  for (auto& v : m.vertices) v *= r;
  return m;
}

/// Latitude/longitude sphere: nlat rings between the poles, nlon segments, outward CCW.
inline TriangleMesh uv_sphere(int nlat, int nlon, double r = 1.0) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, r});
  for (int i = 1; i < nlat; ++i) {
    const double th = M_PI * i / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double ph = 2 * M_PI * j / nlon;
      m.vertices.push_back(r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  m.vertices.push_back({0, 0, -r});
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto id = [&](int ring, int j) { return 1 + (ring - 1) * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) m.faces.push_back({0, id(1, j), id(1, j + 1)});
  for (int i = 1; i + 1 < nlat; ++i)
    for (int j = 0; j < nlon; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int j = 0; j < nlon; ++j) m.faces.push_back({south, id(nlat - 1, j + 1), id(nlat - 1, j)});
  return m;
}

inline double bbox_diagonal(const TriangleMesh& m) {
  Vec3 lo = m.vertices[0], hi = m.vertices[0];
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
}

using strata::test::random_barycentric;

inline bool is_degenerate(const TriangleMesh& m, int f) {
  const auto& t = m.faces[f];
  const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
  const double l2 = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  return !((b - a).cross(c - a).norm() > 1e-10 * l2);
}

/// Brute-force distance from p to a triangle by dense-free exact formula: project into
/// the plane, else minimum over the three edges (independent of the library's code).
inline double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0) {
    const Vec3 q = p - n.dot(p - a) / n.squaredNorm() * n;
    const double s0 = (b - a).cross(q - a).dot(n), s1 = (c - b).cross(q - b).dot(n), s2 = (a - c).cross(q - c).dot(n);
    if (s0 >= 0 && s1 >= 0 && s2 >= 0) return (p - q).norm();
  }
  auto seg = [&](const Vec3& x, const Vec3& y) {
    const double l2 = (y - x).squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - x).dot(y - x) / l2, 0.0, 1.0) : 0.0;
    return (p - (x + t * (y - x))).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

inline double brute_distance(const TriangleMesh& m, const Vec3& p) {
  double best = 1e300;
  for (const auto& t : m.faces)
    best = std::min(best, triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
  return best;
}

/// One preimage found by the brute-force reference.
struct RefHit {
  int face;
  Vec3 b;
  double z;
};

/// Every (face, b, z) with p = sum b_k (v_k + z n_k), b >= -tol, |z| <= zmax, over all faces
/// within distance zmax of p. Cubic roots from the companion matrix's eigenvalues.
inline std::vector<RefHit> brute_preimages(const TriangleMesh& m, const std::vector<Vec3>& n, const Vec3& p,
                                           double zmax, double tol = 1e-7) {
  std::vector<RefHit> out;
  for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) {
    const auto& t = m.faces[f];
    if (is_degenerate(m, f)) continue;
    if (triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) > zmax * 1.001) continue;
    // g(z) = det(w1 - w0, w2 - w0, p - w0), sampled at 4 points and interpolated exactly (cubic).
    auto g = [&](double z) {
      Vec3 w[3];
      for (int k = 0; k < 3; ++k) w[k] = m.vertices[t[k]] + z * n[t[k]];
      return (w[1] - w[0]).cross(w[2] - w[0]).dot(p - w[0]);
    };
    Eigen::Matrix4d V;
    Eigen::Vector4d y;
    for (int i = 0; i < 4; ++i) {
      const double z = zmax * (-1 + 2.0 * i / 3);
      V.row(i) << 1, z, z * z, z * z * z;
      y[i] = g(z);
    }
    const Eigen::Vector4d c = V.fullPivLu().solve(y);
    std::vector<double> roots;
    if (std::abs(c[3]) > 1e-12 * c.cwiseAbs().maxCoeff()) {
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      C(1, 0) = 1;
      C(2, 1) = 1;
      C(0, 2) = -c[0] / c[3];
      C(1, 2) = -c[1] / c[3];
      C(2, 2) = -c[2] / c[3];
      const Eigen::Vector3cd ev = C.eigenvalues();
      for (int i = 0; i < 3; ++i)
        if (std::abs(ev[i].imag()) <= 1e-6 * (1 + std::abs(ev[i].real()))) roots.push_back(ev[i].real());
    } else if (std::abs(c[2]) > 1e-12 * c.cwiseAbs().maxCoeff()) {
      const double disc = c[1] * c[1] - 4 * c[2] * c[0];
      if (disc >= 0) {
        roots.push_back((-c[1] + std::sqrt(disc)) / (2 * c[2]));
        roots.push_back((-c[1] - std::sqrt(disc)) / (2 * c[2]));
      }
    } else if (c[1] != 0) {
      roots.push_back(-c[0] / c[1]);
    }
    for (double z : roots) {
      if (std::abs(z) > zmax * (1 + 1e-6)) continue;
      Vec3 w[3];
      for (int k = 0; k < 3; ++k) w[k] = m.vertices[t[k]] + z * n[t[k]];
      Eigen::Matrix<double, 3, 2> A;
      A.col(0) = w[1] - w[0];
      A.col(1) = w[2] - w[0];
      const Eigen::Vector2d uv = A.colPivHouseholderQr().solve(p - w[0]);
      const Vec3 b(1 - uv[0] - uv[1], uv[0], uv[1]);
      if (b.minCoeff() >= -tol) out.push_back({f, b, z});
    }
  }
  return out;
}

}  // namespace smooth_test
