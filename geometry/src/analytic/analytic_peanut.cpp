// Bilobed "peanut": a non-convex surface of revolution with a concave waist at u = 0.
// r(u) = cos u (w + (1 - w) sin^2 u) is cos u times a function of sin^2 u, so the surface
// is smooth (analytic) through the poles; near u = 0, r = w + (1 - 3w/2) u^2 + O(u^4),
// which is concave along the meridian exactly when w < 2/3.
#include <cmath>
#include <sstream>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "surface_jet.hpp"

namespace strata {

Peanut::Peanut(double waist, double half_length) : w_(waist), l_(half_length) {
  if (!(std::isfinite(waist) && waist > 0 && waist < 2.0 / 3.0)) {
    std::ostringstream msg;
    msg << "peanut waist must be in (0, 2/3) so that the waist is concave, got " << waist;
    throw Error(msg.str());
  }
  if (!(std::isfinite(half_length) && half_length > 0)) {
    std::ostringstream msg;
    msg << "peanut half-length must be a positive finite number, got " << half_length;
    throw Error(msg.str());
  }
  initialize();
}

std::string Peanut::name() const {
  std::ostringstream s;
  s.precision(17);
  s << "peanut (waist " << w_ << ", half-length " << l_ << ")";
  return s.str();
}

template <class T>
std::array<T, 3> Peanut::eval(const T& u, const T& v) const {
  using detail::cos;
  using detail::sin;
  const T su = sin(u);
  const T r = cos(u) * (w_ + (1 - w_) * (su * su));
  return {r * cos(v), r * sin(v), l_ * su};
}

Vec3 Peanut::evaluate(double u, double v) const {
  return detail::plain_value(u, v, [this](double a, double b) { return eval(a, b); });
}

SurfaceDerivatives Peanut::derivatives(double u, double v) const {
  return detail::jet_derivatives(u, v, [this](const detail::Jet& a, const detail::Jet& b) { return eval(a, b); });
}

}  // namespace strata
