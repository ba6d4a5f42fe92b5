#pragma once
// Everyday genus-0 objects for the planner tests (issue 11's "boxes with rounded edges, bottles,
// beans"): closed triangle meshes of parametric surfaces, written as OFF files so that they go
// through the same loading, validation and atlas as a user's mesh. Deterministic; 48 x 96 grid
// in (latitude, longitude), one vertex at each pole.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>

#include "strata/geometry/types.hpp"

namespace strata::test {

/// A point of the surface at latitude th in [-pi/2, pi/2] and longitude ph in [0, 2 pi).
using ShapeFunction = std::function<Vec3(double th, double ph)>;

/// Writes the mesh of `f` to `path` (OFF, outward-facing triangles).
inline void write_shape_off(const std::filesystem::path& path, const ShapeFunction& f, int nu = 48, int nv = 96) {
  std::ofstream out(path);
  const int nvert = 2 + (nu - 1) * nv, nface = 2 * nv * (nu - 1);
  out << "OFF\n" << nvert << ' ' << nface << " 0\n";
  out.precision(17);
  auto put = [&](const Vec3& p) { out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n'; };
  const double pi = std::numbers::pi;
  put(f(-pi / 2, 0));
  for (int i = 1; i < nu; ++i)
    for (int j = 0; j < nv; ++j) put(f(-pi / 2 + pi * i / nu, 2 * pi * j / nv));
  put(f(pi / 2, 0));
  for (int j = 0; j < nv; ++j) out << "3 0 " << 1 + (j + 1) % nv << ' ' << 1 + j << '\n';
  for (int i = 0; i + 2 < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = 1 + i * nv + j, b = 1 + i * nv + (j + 1) % nv, c = a + nv, d = b + nv;
      out << "3 " << a << ' ' << b << ' ' << d << "\n3 " << a << ' ' << d << ' ' << c << '\n';
    }
  const int top = nvert - 1, base = 1 + (nu - 2) * nv;
  for (int j = 0; j < nv; ++j) out << "3 " << top << ' ' << base + j << ' ' << base + (j + 1) % nv << '\n';
}

inline double signed_power(double c, double e) { return std::copysign(std::pow(std::abs(c), e), c); }

/// A box 2.4 x 1.8 x 1.4 with rounded edges: a superellipsoid whose exponent e sets the rounding
/// (e = 1: an ellipsoid; smaller: sharper edges).
inline ShapeFunction rounded_box(double e) {
  return [e](double th, double ph) {
    const double ct = signed_power(std::cos(th), e);
    return Vec3(1.2 * ct * signed_power(std::cos(ph), e), 0.9 * ct * signed_power(std::sin(ph), e),
                0.7 * signed_power(std::sin(th), e));
  };
}

/// A bottle 3.2 tall: a body of radius 0.75, a shoulder, a neck of radius 0.3, rounded ends.
inline ShapeFunction bottle() {
  return [](double th, double ph) {
    const double z = 1.6 * std::sin(th);
    const double r = 0.3 + 0.45 * 0.5 * (1 - std::tanh((z - 0.5) / 0.35));
    const double rr = r * std::pow(std::abs(std::cos(th)), 0.35);
    return Vec3(rr * std::cos(ph), rr * std::sin(ph), z);
  };
}

/// A bean: an ellipsoid 2.6 x 1.5 x 1.2 bent about its short axis, concave on one side.
inline ShapeFunction bean() {
  return [](double th, double ph) {
    const double x = 1.3 * std::cos(th) * std::cos(ph), y = 0.75 * std::cos(th) * std::sin(ph), z = 0.6 * std::sin(th);
    return Vec3(x, y + 0.315 * (1 - (x / 1.3) * (x / 1.3)) - 0.2, z);
  };
}

}  // namespace strata::test
