// Projects one point onto the egg through the installed package and checks the round trip.
#include <cmath>
#include <cstdio>

#include "strata/geometry/object.hpp"

int main() {
  auto egg = strata::make_object("egg");
  const strata::Lifted lifted = egg->lift({0.3, 1.0, 0.2});
  const strata::Projection back = egg->project(lifted.point);
  const double err = std::abs(back.coords.u - 0.3) + std::abs(back.coords.v - 1.0) + std::abs(back.coords.z - 0.2);
  std::printf("consumer: %s round trip error %.3g\n", egg->name().c_str(), err);
  return err < 1e-9 ? 0 : 1;
}
