// Sphere of radius R about the origin.
#include <cmath>
#include <sstream>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "surface_jet.hpp"

namespace strata {

Sphere::Sphere(double radius) : radius_(radius) {
  if (!(std::isfinite(radius) && radius > 0)) {
    std::ostringstream msg;
    msg << "sphere radius must be a positive finite number, got " << radius;
    throw Error(msg.str());
  }
  initialize();
}

std::string Sphere::name() const {
  std::ostringstream s;
  s.precision(17);
  s << "sphere (radius " << radius_ << ")";
  return s.str();
}

template <class T>
std::array<T, 3> Sphere::eval(const T& u, const T& v) const {
  using detail::cos;
  using detail::sin;
  const T r = radius_ * cos(u);
  return {r * cos(v), r * sin(v), radius_ * sin(u)};
}

Vec3 Sphere::evaluate(double u, double v) const {
  return detail::plain_value(u, v, [this](double a, double b) { return eval(a, b); });
}

SurfaceDerivatives Sphere::derivatives(double u, double v) const {
  return detail::jet_derivatives(u, v, [this](const detail::Jet& a, const detail::Jet& b) { return eval(a, b); });
}

}  // namespace strata
