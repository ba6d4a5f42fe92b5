#pragma once
// The closed-form objects of strata, all on the latitude/longitude chart of surface.hpp.
// Formulas, curvatures and reach: docs/analytic-surfaces.md.
#include <array>
#include <string>

#include "strata/geometry/surface.hpp"

namespace strata {

/// The paper's egg (eq. 1): c(u, v) = ((1 + u/pi) cos u cos v, (1 + u/pi) cos u sin v, 1.5 sin u).
class Egg final : public Surface {
 public:
  Egg();
  std::string name() const override { return "egg"; }
  /// Convex: the meridian (r, z) = ((1 + u/pi) cos u, 1.5 sin u) has curvature >= 0.32 on
  /// [-pi/2, pi/2] and r >= 0 (tests/geometry: convexity_test).
  bool convex() const override { return true; }
  Vec3 evaluate(double u, double v) const override;
  SurfaceDerivatives derivatives(double u, double v) const override;

 private:
  template <class T> std::array<T, 3> eval(const T& u, const T& v) const;  // the formula, for double and jets
};

/// Sphere of the given radius about the origin: c = R (cos u cos v, cos u sin v, sin u).
class Sphere final : public Surface {
 public:
  /// Throws strata::Error unless radius is positive and finite.
  explicit Sphere(double radius = 1);
  std::string name() const override;
  double radius() const { return radius_; }
  bool convex() const override { return true; }
  Vec3 evaluate(double u, double v) const override;
  SurfaceDerivatives derivatives(double u, double v) const override;

 private:
  template <class T> std::array<T, 3> eval(const T& u, const T& v) const;
  double radius_;
};

/// Axis-aligned ellipsoid: c = (a cos u cos v, b cos u sin v, c sin u).
class Ellipsoid final : public Surface {
 public:
  /// Throws strata::Error unless all semi-axes are positive and finite.
  Ellipsoid(double a, double b, double c);
  std::string name() const override;
  bool convex() const override { return true; }
  Vec3 evaluate(double u, double v) const override;
  SurfaceDerivatives derivatives(double u, double v) const override;

 private:
  template <class T> std::array<T, 3> eval(const T& u, const T& v) const;
  double a_, b_, c_;
};

/// Non-convex bilobed surface of revolution about z:
/// r(u) = cos u (w + (1 - w) sin^2 u), c = (r cos v, r sin v, L sin u), waist radius w at u = 0.
/// Its waist gives the closest-point problem several local minima and a finite outside reach.
class Peanut final : public Surface {
 public:
  /// Throws strata::Error unless 0 < waist < 2/3 (below 2/3 the waist is concave) and half_length > 0, finite.
  explicit Peanut(double waist = 0.3, double half_length = 1.0);
  std::string name() const override;
  double waist() const { return w_; }
  double half_length() const { return l_; }
  Vec3 evaluate(double u, double v) const override;
  SurfaceDerivatives derivatives(double u, double v) const override;

 private:
  template <class T> std::array<T, 3> eval(const T& u, const T& v) const;
  double w_, l_;
};

}  // namespace strata
