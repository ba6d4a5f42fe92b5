// Vector fields and Lie brackets against hand-derived closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "strata/fictitious/distribution.hpp"
#include "strata/fictitious/vector_field.hpp"
#include "strata/geometry/error.hpp"

using strata::lie_bracket;
using strata::VectorField;
using Eigen::VectorXd;

namespace {

template <class X>
using VecOf = Eigen::Matrix<typename std::decay_t<X>::Scalar, Eigen::Dynamic, 1>;

VectorXd vec(std::initializer_list<double> v) {
  VectorXd r(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double d : v) r(i++) = d;
  return r;
}

// Unicycle: g1 = (cos th, sin th, 0) (drive), g2 = (0, 0, 1) (turn).
VectorField unicycle_drive() {
  return VectorField::from_function(3, [](const auto& x) {
    using std::cos; using std::sin;
    using S = typename std::decay_t<decltype(x)>::Scalar;
    VecOf<decltype(x)> r(3);
    r << cos(x(2)), sin(x(2)), S(0.0);
    return r;
  }, "g1");
}

}  // namespace

TEST(VectorField, JacobianIsExact) {
  // f = (sin(x0 x1), x0 exp(x2), x1^3); Df by hand.
  const VectorField f = VectorField::from_function(3, [](const auto& x) {
    using std::exp; using std::sin;
    VecOf<decltype(x)> r(3);
    r << sin(x(0) * x(1)), x(0) * exp(x(2)), x(1) * x(1) * x(1);
    return r;
  }, "f");
  const VectorXd x = vec({0.3, -1.2, 0.7});
  Eigen::MatrixXd ref(3, 3);
  const double c = std::cos(x(0) * x(1));
  ref << x(1) * c, x(0) * c, 0.0,
         std::exp(x(2)), 0.0, x(0) * std::exp(x(2)),
         0.0, 3 * x(1) * x(1), 0.0;
  EXPECT_LT((f.jacobian(x) - ref).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_FALSE(f.is_constant());
  const VectorXd d = vec({0.5, 2.0, -1.0});
  EXPECT_LT((f.derivative(x, d) - ref * d).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VectorField, ConstantFieldsAreCheapAndExact) {
  const VectorField e0 = VectorField::unit(4, 0);
  const VectorField e2 = VectorField::unit(4, 2);
  EXPECT_TRUE(e0.is_constant());
  EXPECT_TRUE(e0.jacobian(VectorXd::Random(4)).isZero(0.0));
  const VectorField b = lie_bracket(e0, e2);
  EXPECT_TRUE(b.is_zero());  // structural: no evaluation needed
  EXPECT_EQ(b.name(), "[e0,e2]");
  EXPECT_TRUE(b(VectorXd::Random(4)).isZero(0.0));
  // Two separately built copies of one field are distinct nodes: zero by computation only.
  const VectorField copy_bracket = lie_bracket(unicycle_drive(), unicycle_drive());
  EXPECT_FALSE(copy_bracket.is_zero());
  EXPECT_LT(copy_bracket(VectorXd::Random(3)).cwiseAbs().maxCoeff(), 1e-15);
  const VectorField g = unicycle_drive();
  EXPECT_TRUE(lie_bracket(g, g).is_zero());  // same node
}

TEST(VectorField, UnicycleBracketClosedForm) {
  const VectorField g1 = unicycle_drive();
  const VectorField g2 = VectorField::unit(3, 2, "g2");
  const VectorField b = lie_bracket(g1, g2);
  // [g1,g2] = Dg2 g1 - Dg1 g2 = -(d g1 / d th) = (sin th, -cos th, 0).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    const VectorXd x = vec({uni(rng), uni(rng), uni(rng)});
    const VectorXd ref = vec({std::sin(x(2)), -std::cos(x(2)), 0.0});
    EXPECT_LT((b(x) - ref).cwiseAbs().maxCoeff(), 1e-15);
  }
  const VectorXd x0 = vec({0.1, 0.2, 0.3});
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x0, 0).rank, 2);
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x0, 1).rank, 3);
}

TEST(VectorField, KinematicCarBracketsClosedForm) {
  // x = (x, y, th, phi); g1 = (cos th, sin th, tan(phi)/l, 0), g2 = e_phi.
  const double l = 1.7;
  const VectorField g1 = VectorField::from_function(4, [l](const auto& x) {
    using std::cos; using std::sin; using std::tan;
    using S = typename std::decay_t<decltype(x)>::Scalar;
    VecOf<decltype(x)> r(4);
    r << cos(x(2)), sin(x(2)), tan(x(3)) / S(l), S(0.0);
    return r;
  }, "drive");
  const VectorField g2 = VectorField::unit(4, 3, "steer");
  const VectorField g3 = lie_bracket(g1, g2);
  const VectorField g4 = lie_bracket(g1, g3);
  const VectorXd x = vec({0.4, -0.3, 0.9, 0.35});
  const double sec2 = 1.0 / (std::cos(x(3)) * std::cos(x(3)));
  // [g1,g2] = -Dg1 e4 = (0, 0, -sec^2(phi)/l, 0).
  EXPECT_LT((g3(x) - vec({0, 0, -sec2 / l, 0})).cwiseAbs().maxCoeff(), 1e-15);
  // [g1,[g1,g2]] = D g3 g1 - Dg1 g3 = 0 - (-sin th, cos th, 0, 0) * (-sec^2/l)
  //             = (-sin th sec^2 / l, cos th sec^2 / l, 0, 0).
  EXPECT_LT((g4(x) - vec({-std::sin(x(2)) * sec2 / l, std::cos(x(2)) * sec2 / l, 0, 0})).cwiseAbs().maxCoeff(),
            1e-14);
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x, 1).rank, 3);
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x, 2).rank, 4);
}

TEST(VectorField, BrockettIntegratorNeedsDepthOne) {
  // g1 = (1, 0, -x2), g2 = (0, 1, x1): [g1, g2] = (0, 0, 2).
  const VectorField g1 = VectorField::from_function(3, [](const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    VecOf<decltype(x)> r(3);
    r << S(1.0), S(0.0), -x(1);
    return r;
  }, "g1");
  const VectorField g2 = VectorField::from_function(3, [](const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    VecOf<decltype(x)> r(3);
    r << S(0.0), S(1.0), x(0);
    return r;
  }, "g2");
  const VectorXd x = vec({0.5, -2.0, 1.0});
  EXPECT_LT((lie_bracket(g1, g2)(x) - vec({0, 0, 2})).cwiseAbs().maxCoeff(), 1e-15);
  const auto c0 = strata::involutive_closure({g1, g2}, x, 0);
  const auto c1 = strata::involutive_closure({g1, g2}, x, 1);
  EXPECT_EQ(c0.rank, 2);
  EXPECT_FALSE(c0.spans());
  EXPECT_EQ(c1.rank, 3);
  EXPECT_TRUE(c1.spans());
  ASSERT_EQ(c1.witnesses.size(), 3u);
  EXPECT_EQ(c1.witnesses[2].name(), "[g1,g2]");
}

TEST(VectorField, ChainedFormNeedsDepthTwo) {
  // x1' = u1, x2' = u2, x3' = x2 u1, x4' = x3 u1: g1 = (1, 0, x2, x3), g2 = e2.
  // [g1,g2] = (0, 0, -1, 0), [g1,[g1,g2]] = (0, 0, 0, 1).
  const VectorField g1 = VectorField::from_function(4, [](const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    VecOf<decltype(x)> r(4);
    r << S(1.0), S(0.0), x(1), x(2);
    return r;
  }, "g1");
  const VectorField g2 = VectorField::unit(4, 1, "g2");
  const VectorXd x = vec({0.3, 0.1, -0.4, 2.0});
  EXPECT_LT((lie_bracket(g1, g2)(x) - vec({0, 0, -1, 0})).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((lie_bracket(g1, lie_bracket(g1, g2))(x) - vec({0, 0, 0, 1})).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x, 0).rank, 2);
  EXPECT_EQ(strata::involutive_closure({g1, g2}, x, 1).rank, 3);
  const auto c2 = strata::involutive_closure({g1, g2}, x, 2);
  EXPECT_EQ(c2.rank, 4);
  EXPECT_EQ(c2.witnesses.back().name(), "[g1,[g1,g2]]");
}

TEST(VectorField, LinearFieldsNestToMatrixCommutators) {
  // Independent reference to the maximum depth: for f = A x, g = B x,
  // [f, g](x) = (B A - A B) x, so a nested bracket is a nested matrix commutator.
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  const int n = 5;
  auto random_matrix = [&]() {
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = normal(rng) / std::sqrt(double(n));
    return m;
  };
  auto linear = [](const Eigen::MatrixXd& a, const std::string& name) {
    return VectorField::from_function(static_cast<int>(a.rows()), [a](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      VecOf<decltype(x)> r(a.rows());
      for (Eigen::Index i = 0; i < a.rows(); ++i) {
        r(i) = S(0.0);
        for (Eigen::Index j = 0; j < a.cols(); ++j) r(i) += S(a(i, j)) * x(j);
      }
      return r;
    }, name);
  };
  const Eigen::MatrixXd a = random_matrix(), b = random_matrix();
  VectorField f = linear(a, "A"), g = linear(b, "B");
  // Left-normed [f,[f,...[f,g]]] of degree d: matrix M_{d} = M_{d-1} A - A M_{d-1}, M_1 = B.
  Eigen::MatrixXd m = b;
  VectorField field = g;
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = normal(rng);
  for (int degree = 2; degree <= strata::detail::kMaxLevel + 1; ++degree) {
    field = lie_bracket(f, field);
    m = m * a - a * m;
    const double err = (field(x) - m * x).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 1e-12 * std::max(1.0, (m * x).cwiseAbs().maxCoeff())) << "degree " << degree;
    if (degree <= strata::detail::kMaxLevel) {
      EXPECT_LT((field.jacobian(x) - m).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff()))
          << "degree " << degree;
    }
  }
  // One degree further has no nesting level left: a clear error, not garbage.
  EXPECT_THROW(lie_bracket(f, field)(x), strata::Error);
}

TEST(VectorField, AntisymmetryAndJacobiOnRandomFields) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> normal;
  const int n = 4;
  // f_k(x)_i = sum_j a_ij sin(b_ij x_j + c_i) + d_i x_i^2 : smooth, genuinely nonlinear.
  auto random_field = [&](const std::string& name) {
    Eigen::MatrixXd a(n, n), b(n, n);
    VectorXd c(n), d(n);
    for (int i = 0; i < n; ++i) {
      c(i) = normal(rng);
      d(i) = normal(rng);
      for (int j = 0; j < n; ++j) {
        a(i, j) = normal(rng);
        b(i, j) = normal(rng);
      }
    }
    return VectorField::from_function(n, [a, b, c, d](const auto& x) {
      using std::sin;
      using S = typename std::decay_t<decltype(x)>::Scalar;
      VecOf<decltype(x)> r(a.rows());
      for (Eigen::Index i = 0; i < a.rows(); ++i) {
        r(i) = S(d(i)) * x(i) * x(i);
        for (Eigen::Index j = 0; j < a.cols(); ++j) r(i) += S(a(i, j)) * sin(S(b(i, j)) * x(j) + S(c(i)));
      }
      return r;
    }, name);
  };
  const VectorField f = random_field("f"), g = random_field("g"), h = random_field("h");
  for (int trial = 0; trial < 10; ++trial) {
    VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = normal(rng);
    const VectorXd fg = lie_bracket(f, g)(x), gf = lie_bracket(g, f)(x);
    EXPECT_GT(fg.norm(), 1e-3);  // the test is not vacuous
    EXPECT_LT((fg + gf).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + fg.norm()));
    const VectorXd j1 = lie_bracket(f, lie_bracket(g, h))(x);
    const VectorXd j2 = lie_bracket(g, lie_bracket(h, f))(x);
    const VectorXd j3 = lie_bracket(h, lie_bracket(f, g))(x);
    const double scale = j1.norm() + j2.norm() + j3.norm();
    EXPECT_GT(scale, 1e-2);
    EXPECT_LT((j1 + j2 + j3).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

TEST(VectorField, BracketAgreesWithFiniteDifferenceOfClosedForm) {
  // An independent check of the bracket rule itself with a central difference of the
  // closed-form fields (tolerance reflects the O(h^2) difference error, not our result).
  const VectorField g1 = unicycle_drive();
  const VectorField g2 = VectorField::from_function(3, [](const auto& x) {
    using std::cos;
    VecOf<decltype(x)> r(3);
    r << x(1) * x(1), cos(x(0)), x(0) * x(1);
    return r;
  }, "g2");
  const VectorXd x = vec({0.2, -0.5, 1.1});
  auto fd_jac = [](const VectorField& f, const VectorXd& p) {
    const double h = 1e-6;
    Eigen::MatrixXd j(3, 3);
    for (int c = 0; c < 3; ++c) {
      VectorXd a = p, b = p;
      a(c) += h;
      b(c) -= h;
      j.col(c) = (f(a) - f(b)) / (2 * h);
    }
    return j;
  };
  const VectorXd ref = fd_jac(g2, x) * g1(x) - fd_jac(g1, x) * g2(x);
  EXPECT_LT((lie_bracket(g1, g2)(x) - ref).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(VectorField, LinearCombinationsAndFlow) {
  const VectorField g1 = unicycle_drive();
  const VectorField g2 = VectorField::unit(3, 2, "g2");
  const VectorXd x = vec({0.0, 0.0, 0.4});
  EXPECT_LT(((g1 + g2)(x) - (g1(x) + g2(x))).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(((2.5 * g1 - g2)(x) - (2.5 * g1(x) - g2(x))).cwiseAbs().maxCoeff(), 1e-15);
  // Combination of constants stays constant: brackets with it are structural zeros.
  EXPECT_TRUE(lie_bracket(VectorField::unit(3, 0) + VectorField::unit(3, 1), g2).is_zero());
  // Unicycle drive flow: straight line along heading; turn flow: th += t (exact).
  const VectorXd drive = strata::flow(g1, x, 2.0, 50);
  EXPECT_LT((drive - vec({2.0 * std::cos(0.4), 2.0 * std::sin(0.4), 0.4})).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((strata::flow(g2, x, -1.0) - vec({0, 0, -0.6})).cwiseAbs().maxCoeff(), 1e-15);
  // Turning while driving (g1 + g2): a circle of radius 1, closed form.
  const VectorXd arc = strata::flow(g1 + g2, x, 1.0, 200);
  const VectorXd arc_ref = vec({std::sin(1.4) - std::sin(0.4), -std::cos(1.4) + std::cos(0.4), 1.4});
  EXPECT_LT((arc - arc_ref).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(VectorField, ErrorsAreClear) {
  const VectorField g1 = unicycle_drive();
  EXPECT_THROW(g1(VectorXd::Zero(2)), strata::Error);
  EXPECT_THROW(lie_bracket(g1, VectorField::unit(4, 0)), strata::Error);
  EXPECT_THROW(VectorField::unit(3, 3), strata::Error);
  VectorXd bad = VectorXd::Zero(3);
  bad(1) = std::nan("");
  EXPECT_THROW(g1(bad), strata::Error);
  const VectorField wrong = VectorField::from_function(3, [](const auto& x) {
    VecOf<decltype(x)> r(2);
    r << x(0), x(1);
    return r;
  }, "wrong");
  EXPECT_THROW(wrong(VectorXd::Zero(3)), strata::Error);
  const VectorField singular = VectorField::from_function(1, [](const auto& x) {
    using std::log;
    VecOf<decltype(x)> r(1);
    r << log(x(0));
    return r;
  }, "log");
  EXPECT_THROW(singular(VectorXd::Constant(1, -1.0)), strata::Error);  // NaN is never returned
}
