// Surface: frames, curvatures, lift, and the one-off precomputation (bounds, reach, search index).
#include "strata/geometry/surface.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "strata/geometry/error.hpp"
#include "surface_search.hpp"

namespace strata {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Coordinate pattern search for a maximum of g over u in [u_lo, u_hi], v periodic.
/// Derivative-free on purpose: it maximises curvatures, whose derivatives we do not have.
void pattern_maximize(const std::function<double(double, double)>& g, double u_lo, double u_hi,
                      double& u, double& v, double& best, double step) {
  while (step > 1e-13) {
    bool improved = false;
    const double du[4] = {step, -step, 0, 0}, dv[4] = {0, 0, step, -step};
    for (int k = 0; k < 4; ++k) {
      const double un = std::clamp(u + du[k], u_lo, u_hi), vn = v + dv[k];
      const double val = g(un, vn);
      if (val > best) {
        best = val;
        u = un;
        v = vn;
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }
  double uu = u;
  detail::wrap_chart(uu, v);
}

}  // namespace

Surface::Surface() = default;
Surface::~Surface() = default;

SurfaceFrame Surface::frame(double u, double v) const {
  const SurfaceDerivatives d = derivatives(u, v);
  SurfaceFrame f{d.c, d.c_u, d.c_v, Vec3::Zero()};
  const Vec3 cross = d.c_v.cross(d.c_u);
  if (cross.norm() > 1e-14 * d.c_u.squaredNorm()) {
    f.n = cross.normalized();
  } else {
    // At a pole c_v vanishes like (u - u_pole) c_uv, so c_v x c_u ~ (u - u_pole) c_uv x c_u.
    const Vec3 limit = d.c_uv.cross(d.c_u);
    f.n = (u > 0 ? -1.0 : 1.0) * limit.normalized();
  }
  return f;
}

PrincipalCurvatures Surface::curvatures(double u, double v) const {
  const SurfaceDerivatives d = derivatives(u, v);
  const Vec3 n = frame(u, v).n;
  // Second fundamental form w.r.t. the outward normal, signed so that convex is positive.
  const double L = -d.c_uu.dot(n), M = -d.c_uv.dot(n), N = -d.c_vv.dot(n);
  // Shape operator in an orthonormal tangent basis (e1 along c_u): a symmetric 2x2 matrix,
  // whose eigenvalues need no H^2 - K (that difference loses half the digits at umbilics).
  const double alpha = d.c_u.norm();
  const Vec3 e1 = d.c_u / alpha, e2 = n.cross(e1);
  const double beta = d.c_v.dot(e1), gamma = d.c_v.dot(e2);
  // II = J^T W J with J = [alpha beta; 0 gamma]  =>  W = J^-T II J^-1.
  const double w11 = L / (alpha * alpha);
  const double w12 = (M - beta * L / alpha) / (alpha * gamma);
  const double w22 = (N - 2 * beta * M / alpha + beta * beta * L / (alpha * alpha)) / (gamma * gamma);
  const double mean = 0.5 * (w11 + w22), half = std::hypot(0.5 * (w11 - w22), w12);
  return {mean + half, mean - half};
}

ChartDomain Surface::domain() const {
  ChartDomain d;
  d.u_min = -kHalfPi;
  d.u_max = kHalfPi;
  d.v_min = -kPi;
  d.v_max = kPi;
  d.v_periodic = true;
  d.u_poles = true;
  return d;
}

Lifted Surface::lift(const SurfaceCoords& coords, ProjectionMode) const {
  check_chart_id(*this, coords.chart);
  const SurfaceCoords c = normalize_coords(domain(), coords);
  const SurfaceFrame f = frame(c.u, c.v);
  Lifted out;
  out.surface_point = f.c;
  out.normal = f.n;
  out.point = f.c + c.z * f.n;
  return out;
}

Box3 Surface::bounds() const { return bounds_; }

Reach Surface::reach(ProjectionMode) const { return reach_; }

void Surface::initialize() {
  // Dense sampling, then pattern-search refinement of each extreme: bounds (coordinates)
  // and reach (largest convex and largest concave principal curvature).
  constexpr int kNu = 96, kNv = 96;
  // Curvatures are sampled up to 1e-9 from the poles, where the chart itself is singular;
  // the curvature is continuous there, so this misses the pole value by O(1e-9).
  const double u_edge = kHalfPi - 1e-9;
  double best_k[2] = {-kInf, -kInf};  // max k_max, max -k_min
  double ku[2] = {0, 0}, kv[2] = {0, 0};
  double best_x[6];
  double xu[6], xv[6];
  std::fill(best_x, best_x + 6, -kInf);
  for (int i = 0; i <= kNu; ++i) {
    const double u = -u_edge + 2 * u_edge * i / kNu;
    for (int j = 0; j < kNv; ++j) {
      const double v = -kPi + 2 * kPi * (j + 0.5) / kNv;
      const PrincipalCurvatures k = curvatures(u, v);
      const double vals[2] = {k.k_max, -k.k_min};
      for (int s = 0; s < 2; ++s)
        if (vals[s] > best_k[s]) best_k[s] = vals[s], ku[s] = u, kv[s] = v;
      const Vec3 c = evaluate(u, v);
      for (int a = 0; a < 6; ++a) {
        const double x = (a < 3 ? 1 : -1) * c[a % 3];
        if (x > best_x[a]) best_x[a] = x, xu[a] = u, xv[a] = v;
      }
    }
  }
  const double step = kPi / kNu;
  for (int a = 0; a < 6; ++a) {
    const int axis = a % 3;
    const double sign = a < 3 ? 1 : -1;
    auto g = [&](double u, double v) { return sign * evaluate(u, v)[axis]; };
    best_x[a] = std::max({best_x[a], g(-kHalfPi, 0), g(kHalfPi, 0)});
    pattern_maximize(g, -kHalfPi, kHalfPi, xu[a], xv[a], best_x[a], step);
  }
  for (int a = 0; a < 3; ++a) {
    bounds_.hi[a] = best_x[a];
    bounds_.lo[a] = -best_x[a + 3];
  }
  for (int s = 0; s < 2; ++s) {
    auto g = [&](double u, double v) {
      const PrincipalCurvatures k = curvatures(u, v);
      return s == 0 ? k.k_max : -k.k_min;
    };
    pattern_maximize(g, -u_edge, u_edge, ku[s], kv[s], best_k[s], step);
    // The pole values themselves, by Richardson extrapolation 2 k(rho) - k(2 rho) (error
    // O(rho^2)): the egg's pole is only C^2, so its curvature is linear in the distance rho.
    constexpr double rho = 1e-7;
    for (int pole = -1; pole <= 1; pole += 2)
      for (int j = 0; j < 8; ++j) {
        const double v = -kPi + 2 * kPi * j / 8;
        const double k1 = g(pole * (kHalfPi - rho), v), k2 = g(pole * (kHalfPi - 2 * rho), v);
        best_k[s] = std::max(best_k[s], 2 * k1 - k2);
      }
  }
  const double scale = bounds_.diagonal();
  // Inside: the largest convex curvature limits how deep a normal segment stays closest;
  // outside: the largest concave one (none on a convex surface: unbounded).
  reach_.inside = best_k[0] > 1e-9 / scale ? 1 / best_k[0] : kInf;
  reach_.outside = best_k[1] > 1e-9 / scale ? 1 / best_k[1] : kInf;
  index_ = detail::build_search_index(*this, scale);
}

}  // namespace strata
