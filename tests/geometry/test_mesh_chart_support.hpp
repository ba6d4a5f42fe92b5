#pragma once
// Helpers for the chart tests: periodic differences, random barycentric coordinates and a
// brute-force locate (every uv triangle, every periodic shift) as independent reference.
#include "test_random.hpp"
#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace strata::test_chart {

inline constexpr double kPi = std::numbers::pi;

inline std::string mesh_path(const std::string& name) { return std::string(STRATA_MESH_DIR) + "/" + name; }

/// The atlas tests' meshes (#12): genus >= 1, several borders, genus 0 with protrusions and
/// sharp features, an open disk, quads.
inline const std::vector<std::string> kAtlasMeshes = {
    "elephant.off", "knot1.off",   "eight.off",  "femur.off",   "elk.off",     "head.off",       "lion.off",     "pig.off",
    "bunny00.off",  "armadillo.off", "cow.off", "fandisk.off", "mushroom.off", "torus_quad.off", "cube_quad.off"};

/// A GoogleTest name for a mesh file parameter ("torus_quad.off" -> "torus_quad_off").
struct MeshFileName {
  template <class Info>
  std::string operator()(const Info& info) const {
    std::string n = info.param;
    for (char& c : n)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
  }
};

/// |a - b| for u or non-periodic v, the distance modulo the period for periodic v.
inline double v_distance(const ChartDomain& d, double a, double b) {
  if (!d.v_periodic) return std::abs(a - b);
  return std::abs(std::remainder(a - b, d.v_max - d.v_min));
}

using strata::test::random_barycentric;

/// A face point in space.
inline Vec3 point_on(const TriangleMesh& m, int f, const Vec3& b) {
  const auto& t = m.faces[f];
  return b[0] * m.vertices[t[0]] + b[1] * m.vertices[t[1]] + b[2] * m.vertices[t[2]];
}

/// Brute force: distance from (u, v) to the union of uv triangles (0 inside), all periodic shifts.
inline double brute_uv_distance(const MeshChart& chart, double u, double v) {
  const ChartDomain& d = chart.domain();
  const double P = d.v_max - d.v_min;
  double best = std::numeric_limits<double>::infinity();
  for (double shift : d.v_periodic ? std::vector<double>{0, -P, P} : std::vector<double>{0}) {
    const Vec2 q(u, v + shift);
    for (const auto& t : chart.corner_uv()) {
      const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0], r = q - t[0];
      const double det = e1.x() * e2.y() - e1.y() * e2.x();
      const double b1 = (r.x() * e2.y() - r.y() * e2.x()) / det, b2 = (e1.x() * r.y() - e1.y() * r.x()) / det;
      if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) return 0;
      for (int k = 0; k < 3; ++k) {
        const Vec2 a = t[k], s = t[(k + 1) % 3] - t[k];
        const double tt = std::clamp((q - a).dot(s) / s.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + tt * s - q).norm());
      }
    }
  }
  return best;
}

}  // namespace strata::test_chart
