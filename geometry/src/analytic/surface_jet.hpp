#pragma once
// Private: second-order forward-mode jets in two variables (u, v). Evaluating a surface
// formula on jets gives c and its exact first and second partial derivatives — no finite
// differences, and one formula per shape serves both evaluate() and derivatives().
#include <array>
#include <cmath>

#include "strata/geometry/surface.hpp"

namespace strata::detail {

/// f(u, v) with gradient (du, dv) and Hessian (uu, uv, vv).
struct Jet {
  double f = 0, du = 0, dv = 0, uu = 0, uv = 0, vv = 0;
  Jet() = default;
  Jet(double value) : f(value) {}  // NOLINT: constants promote implicitly
  Jet(double f_, double du_, double dv_, double uu_, double uv_, double vv_)
      : f(f_), du(du_), dv(dv_), uu(uu_), uv(uv_), vv(vv_) {}
};

inline Jet operator+(const Jet& a, const Jet& b) {
  return {a.f + b.f, a.du + b.du, a.dv + b.dv, a.uu + b.uu, a.uv + b.uv, a.vv + b.vv};
}
inline Jet operator-(const Jet& a, const Jet& b) {
  return {a.f - b.f, a.du - b.du, a.dv - b.dv, a.uu - b.uu, a.uv - b.uv, a.vv - b.vv};
}
inline Jet operator-(const Jet& a) { return {-a.f, -a.du, -a.dv, -a.uu, -a.uv, -a.vv}; }
inline Jet operator*(const Jet& a, const Jet& b) {
  return {a.f * b.f,
          a.du * b.f + a.f * b.du,
          a.dv * b.f + a.f * b.dv,
          a.uu * b.f + 2 * a.du * b.du + a.f * b.uu,
          a.uv * b.f + a.du * b.dv + a.dv * b.du + a.f * b.uv,
          a.vv * b.f + 2 * a.dv * b.dv + a.f * b.vv};
}
inline Jet operator*(double s, const Jet& a) { return {s * a.f, s * a.du, s * a.dv, s * a.uu, s * a.uv, s * a.vv}; }
inline Jet operator*(const Jet& a, double s) { return s * a; }
inline Jet operator+(const Jet& a, double s) { return {a.f + s, a.du, a.dv, a.uu, a.uv, a.vv}; }
inline Jet operator+(double s, const Jet& a) { return a + s; }
inline Jet operator-(double s, const Jet& a) { return s + (-a); }
inline Jet operator-(const Jet& a, double s) { return a + (-s); }
inline Jet operator/(const Jet& a, double s) { return (1 / s) * a; }

/// Chain rule for a scalar function g with g(a), g'(a), g''(a).
inline Jet chain(const Jet& a, double g0, double g1, double g2) {
  return {g0,
          g1 * a.du,
          g1 * a.dv,
          g2 * a.du * a.du + g1 * a.uu,
          g2 * a.du * a.dv + g1 * a.uv,
          g2 * a.dv * a.dv + g1 * a.vv};
}
inline Jet sin(const Jet& a) {
  const double s = std::sin(a.f), c = std::cos(a.f);
  return chain(a, s, c, -s);
}
inline Jet cos(const Jet& a) {
  const double s = std::sin(a.f), c = std::cos(a.f);
  return chain(a, c, -s, -c);
}
using std::cos;
using std::sin;

/// The independent variables u and v as jets.
inline Jet jet_u(double u) { return {u, 1, 0, 0, 0, 0}; }
inline Jet jet_v(double v) { return {v, 0, 1, 0, 0, 0}; }

/// Derivatives of a formula f(T u, T v) -> std::array<T, 3>.
template <class F>
SurfaceDerivatives jet_derivatives(double u, double v, const F& formula) {
  const std::array<Jet, 3> x = formula(jet_u(u), jet_v(v));
  SurfaceDerivatives d;
  for (int i = 0; i < 3; ++i) {
    d.c[i] = x[i].f;
    d.c_u[i] = x[i].du;
    d.c_v[i] = x[i].dv;
    d.c_uu[i] = x[i].uu;
    d.c_uv[i] = x[i].uv;
    d.c_vv[i] = x[i].vv;
  }
  return d;
}

/// Value of a formula at doubles.
template <class F>
Vec3 plain_value(double u, double v, const F& formula) {
  const std::array<double, 3> x = formula(u, v);
  return {x[0], x[1], x[2]};
}

}  // namespace strata::detail
