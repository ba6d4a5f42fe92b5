// The paper's egg, eq. (1).
#include <numbers>

#include "strata/geometry/analytic_surfaces.hpp"
#include "surface_jet.hpp"

namespace strata {

Egg::Egg() { initialize(); }

template <class T>
std::array<T, 3> Egg::eval(const T& u, const T& v) const {
  using detail::cos;
  using detail::sin;
  const T r = (1.0 + u * (1 / std::numbers::pi)) * cos(u);
  return {r * cos(v), r * sin(v), 1.5 * sin(u)};
}

Vec3 Egg::evaluate(double u, double v) const {
  return detail::plain_value(u, v, [this](double a, double b) { return eval(a, b); });
}

SurfaceDerivatives Egg::derivatives(double u, double v) const {
  return detail::jet_derivatives(u, v, [this](const detail::Jet& a, const detail::Jet& b) { return eval(a, b); });
}

}  // namespace strata
