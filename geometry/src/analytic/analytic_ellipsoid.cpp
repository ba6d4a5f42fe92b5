// Axis-aligned ellipsoid with semi-axes a, b, c.
#include <cmath>
#include <sstream>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "surface_jet.hpp"

namespace strata {

Ellipsoid::Ellipsoid(double a, double b, double c) : a_(a), b_(b), c_(c) {
  const char* names[] = {"a", "b", "c"};
  const double values[] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(values[i]) && values[i] > 0)) {
      std::ostringstream msg;
      msg << "ellipsoid semi-axis " << names[i] << " must be a positive finite number, got " << values[i];
      throw Error(msg.str());
    }
  }
  initialize();
}

std::string Ellipsoid::name() const {
  std::ostringstream s;
  s.precision(17);
  s << "ellipsoid (" << a_ << ", " << b_ << ", " << c_ << ")";
  return s.str();
}

template <class T>
std::array<T, 3> Ellipsoid::eval(const T& u, const T& v) const {
  using detail::cos;
  using detail::sin;
  const T cu = cos(u);
  return {a_ * cu * cos(v), b_ * cu * sin(v), c_ * sin(u)};
}

Vec3 Ellipsoid::evaluate(double u, double v) const {
  return detail::plain_value(u, v, [this](double a, double b) { return eval(a, b); });
}

SurfaceDerivatives Ellipsoid::derivatives(double u, double v) const {
  return detail::jet_derivatives(u, v, [this](const detail::Jet& a, const detail::Jet& b) { return eval(a, b); });
}

}  // namespace strata
