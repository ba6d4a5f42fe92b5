#pragma once
// Seeded random samples shared by the geometry tests.
#include <random>

#include "strata/geometry/types.hpp"

namespace strata::test {

/// Uniform random barycentric coordinates in a triangle (sum 1).
inline Vec3 random_barycentric(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  double a = U(rng), b = U(rng);
  if (a + b > 1) {
    a = 1 - a;
    b = 1 - b;
  }
  return Vec3(1 - a - b, a, b);
}

}  // namespace strata::test
