// Latitude/longitude tessellation of an analytic surface that keeps its (u, v).
#include "strata/geometry/tessellate.hpp"

#include <numbers>
#include <sstream>

#include "strata/geometry/error.hpp"

namespace strata {

TriangleMesh tessellate(const Surface& s, int n_u, int n_v) {
  if (n_u < 2 || n_v < 3) {
    std::ostringstream msg;
    msg << "tessellate needs n_u >= 2 bands and n_v >= 3 sectors, got n_u = " << n_u << ", n_v = " << n_v;
    throw Error(msg.str());
  }
  constexpr double kPi = std::numbers::pi;
  auto u_of = [&](int i) { return -kPi / 2 + kPi * i / n_u; };     // i = 0 .. n_u (poles at the ends)
  auto v_of = [&](int j) { return -kPi + 2 * kPi * j / n_v; };     // j = 0 .. n_v; j = n_v is the seam, unwrapped
  TriangleMesh m;
  // Vertex 0: south pole; rings 1 .. n_u - 1 of n_v vertices; last: north pole.
  m.vertices.push_back(s.evaluate(-kPi / 2, 0));
  for (int i = 1; i < n_u; ++i)
    for (int j = 0; j < n_v; ++j) m.vertices.push_back(s.evaluate(u_of(i), v_of(j)));
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.push_back(s.evaluate(kPi / 2, 0));
  auto ring = [&](int i, int j) { return 1 + (i - 1) * n_v + (j % n_v); };
  auto add = [&](std::array<int, 3> f, std::array<Vec2, 3> uv) {
    m.faces.push_back(f);
    m.corner_uv.push_back(uv);
  };
  // c_v x c_u is outward, so (u, v) -> (u, v + dv) -> (u + du, v) is counter-clockwise from outside.
  for (int j = 0; j < n_v; ++j) {
    const double v0 = v_of(j), v1 = v_of(j + 1), vm = 0.5 * (v0 + v1);
    add({0, ring(1, j + 1), ring(1, j)}, {Vec2(-kPi / 2, vm), Vec2(u_of(1), v1), Vec2(u_of(1), v0)});
    for (int i = 1; i + 1 < n_u; ++i) {
      const double ua = u_of(i), ub = u_of(i + 1);
      add({ring(i, j), ring(i, j + 1), ring(i + 1, j)}, {Vec2(ua, v0), Vec2(ua, v1), Vec2(ub, v0)});
      add({ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)}, {Vec2(ua, v1), Vec2(ub, v1), Vec2(ub, v0)});
    }
    add({ring(n_u - 1, j), ring(n_u - 1, j + 1), north},
        {Vec2(u_of(n_u - 1), v0), Vec2(u_of(n_u - 1), v1), Vec2(kPi / 2, vm)});
  }
  m.uv_domain = s.domain();
  return m;
}

}  // namespace strata
