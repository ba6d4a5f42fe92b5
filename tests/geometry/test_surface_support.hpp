#pragma once
// Test-only references for the analytic surfaces, written independently of the library's
// search: a dense (u, v) grid plus derivative-free local refinement, using only
// Surface::evaluate (the formula itself).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "strata/geometry/analytic_surfaces.hpp"

namespace strata::test {

inline constexpr double kPi = std::numbers::pi;

/// The four analytic shapes with their names, for parameterised tests.
inline std::vector<std::shared_ptr<Surface>> all_shapes() {
  return {std::make_shared<Egg>(), std::make_shared<Sphere>(1.3), std::make_shared<Ellipsoid>(1.0, 2.0, 3.0),
          std::make_shared<Peanut>()};
}

/// Brute-force closest distance: dense grid, then compass search from the best grid local minima.
class BruteForce {
 public:
  explicit BruteForce(const Surface& s, int nu = 240, int nv = 480) : s_(s), nu_(nu), nv_(nv) {
    pts_.resize(static_cast<std::size_t>((nu + 1) * nv));
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j < nv; ++j) pts_[i * nv + j] = s.evaluate(u_of(i), v_of(j));
  }

  /// Closest distance from p to the surface, to about 1e-15 relative.
  double distance(const Vec3& p) const {
    std::vector<double> d(pts_.size());
    for (std::size_t k = 0; k < pts_.size(); ++k) d[k] = (pts_[k] - p).squaredNorm();
    // Grid local minima (8-neighbourhood, v periodic).
    std::vector<std::pair<double, int>> minima;
    for (int i = 0; i <= nu_; ++i)
      for (int j = 0; j < nv_; ++j) {
        const double x = d[i * nv_ + j];
        bool is_min = true;
        for (int di = -1; di <= 1 && is_min; ++di)
          for (int dj = -1; dj <= 1 && is_min; ++dj) {
            const int ii = i + di, jj = (j + dj + nv_) % nv_;
            if ((di || dj) && ii >= 0 && ii <= nu_ && d[ii * nv_ + jj] < x) is_min = false;
          }
        if (is_min) minima.push_back({x, i * nv_ + j});
      }
    std::sort(minima.begin(), minima.end());
    double best = minima.front().first;
    for (std::size_t m = 0; m < std::min<std::size_t>(minima.size(), 8); ++m) {
      const int i = minima[m].second / nv_, j = minima[m].second % nv_;
      best = std::min(best, refine(p, u_of(i), v_of(j)));
    }
    return std::sqrt(best);
  }

 private:
  double u_of(int i) const { return -kPi / 2 + kPi * i / nu_; }
  double v_of(int j) const { return -kPi + 2 * kPi * j / nv_; }
  double f(const Vec3& p, double u, double v) const {
    // Over a pole, continue on the other side of it (u -> -+pi - u, v -> v + pi).
    if (u > kPi / 2) u = kPi - u, v += kPi;
    if (u < -kPi / 2) u = -kPi - u, v += kPi;
    return (s_.evaluate(u, v) - p).squaredNorm();
  }
  /// Compass search, doubling the step after a success and halving it after a failure:
  /// slow, simple, and shares nothing with the library's Newton.
  double refine(const Vec3& p, double u, double v) const {
    double best = f(p, u, v), step = 2 * kPi / nv_;
    while (step > 1e-13) {
      bool improved = false;
      const double du[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dv[8] = {0, 0, 1, -1, 1, -1, 1, -1};
      for (int k = 0; k < 8; ++k) {
        const double un = u + step * du[k], vn = v + step * dv[k];
        const double val = f(p, un, vn);
        if (val < best) best = val, u = un, v = vn, improved = true;
      }
      step = improved ? std::min(2 * step, 0.1) : 0.5 * step;
    }
    return best;
  }

  const Surface& s_;
  int nu_, nv_;
  std::vector<Vec3> pts_;
};

/// Difference of two angles modulo 2 pi, in [0, pi].
inline double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

}  // namespace strata::test
