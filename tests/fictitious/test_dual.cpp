// Nested forward mode: second and third derivatives of every elementary function the
// dual types provide, against hand-derived closed forms. [e0, f] = df/dx0 (constant e0),
// so its Jacobian holds d2f/dx0 dxj (level 2) and [e0,[e0,f]]'s holds third derivatives.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/fictitious/vector_field.hpp"

using strata::VectorField;

TEST(Dual, SecondAndThirdDerivativesOfElementaryFunctions) {
  const VectorField f = VectorField::from_function(8, [](const auto& x) {
    using std::abs; using std::atan; using std::atan2; using std::cos; using std::cosh; using std::exp;
    using std::log; using std::pow; using std::sinh; using std::sqrt; using std::tan; using std::tanh;
    Eigen::Matrix<typename std::decay_t<decltype(x)>::Scalar, Eigen::Dynamic, 1> r(8);
    r << tan(x(0)), sqrt(x(1)) * x(0), exp(x(0)) * log(x(1)), atan2(x(0), x(1)), pow(x(0), 2.5),
        tanh(x(0)) + cosh(x(1)) * sinh(x(0)), x(0) / x(1) - 1.0 / x(0) + atan(x(0)), cos(x(0)) * abs(x(1));
    return r;
  }, "f");
  const double a = 0.7, b = 1.3;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
  x(0) = a;
  x(1) = b;
  const VectorField e0 = VectorField::unit(8, 0, "e0");
  const VectorField d1 = strata::lie_bracket(e0, f);  // df/dx0
  const double t = std::tan(a), th = std::tanh(a), r2 = a * a + b * b;
  Eigen::VectorXd df(8), d00(8), d01(8);
  df << 1 + t * t, std::sqrt(b), std::exp(a) * std::log(b), b / r2, 2.5 * std::pow(a, 1.5),
      1 - th * th + std::cosh(b) * std::cosh(a), 1 / b + 1 / (a * a) + 1 / (1 + a * a), -std::sin(a) * b;
  d00 << 2 * t * (1 + t * t), 0, std::exp(a) * std::log(b), -2 * a * b / (r2 * r2), 3.75 * std::sqrt(a),
      -2 * th * (1 - th * th) + std::cosh(b) * std::sinh(a), -2 / (a * a * a) - 2 * a / ((1 + a * a) * (1 + a * a)),
      -std::cos(a) * b;
  d01 << 0, 0.5 / std::sqrt(b), std::exp(a) / b, (a * a - b * b) / (r2 * r2), 0, std::sinh(b) * std::cosh(a),
      -1 / (b * b), -std::sin(a);
  EXPECT_LT((d1(x) - df).cwiseAbs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd j = d1.jacobian(x);
  EXPECT_LT((j.col(0) - d00).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((j.col(1) - d01).cwiseAbs().maxCoeff(), 1e-13);
  // Third derivatives d3/dx0^3 of tan and x^2.5 (level 3).
  const Eigen::MatrixXd j3 = strata::lie_bracket(e0, d1).jacobian(x);
  EXPECT_NEAR(j3(0, 0), (1 + t * t) * (2 + 6 * t * t), 1e-12);
  EXPECT_NEAR(j3(4, 0), 1.875 / std::sqrt(a), 1e-12);
}
