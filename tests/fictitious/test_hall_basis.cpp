// P. Hall basis: sizes against Witt's formula, Hall's rule, and independence of its fields.
#include <gtest/gtest.h>

#include <random>

#include "strata/fictitious/distribution.hpp"
#include "strata/fictitious/hall_basis.hpp"

using strata::HallBasis;

namespace {
// Independent Witt formula: Möbius by trial division over all divisors.
long long witt_reference(int m, int d) {
  auto mu = [](int k) {
    int primes = 0;
    for (int p = 2; p <= k; ++p) {
      if (k % p) continue;
      int e = 0;
      while (k % p == 0) { k /= p; ++e; }
      if (e > 1) return 0;
      ++primes;
    }
    return primes % 2 ? -1 : 1;
  };
  long long s = 0;
  for (int k = 1; k <= d; ++k)
    if (d % k == 0) {
      long long p = 1;
      for (int i = 0; i < d / k; ++i) p *= m;
      s += mu(k) * p;
    }
  return s / d;
}
}  // namespace

TEST(HallBasis, TwoGeneratorsMatchKnownCounts) {
  const HallBasis h(2, 8);
  EXPECT_EQ(h.count_per_degree(), (std::vector<int>{2, 1, 2, 3, 6, 9, 18, 30}));
  EXPECT_EQ(h.to_string(2), "[X1,X2]");
  EXPECT_EQ(h.to_string(3), "[X1,[X1,X2]]");
  EXPECT_EQ(h.to_string(4), "[X2,[X1,X2]]");
  EXPECT_EQ(h.to_string(2, {"f", "g"}), "[f,g]");
}

TEST(HallBasis, SizesMatchWittFormula) {
  for (int m = 1; m <= 4; ++m) {
    const int max_degree = m <= 2 ? 9 : 6;
    const HallBasis h(m, max_degree);
    const auto counts = h.count_per_degree();
    for (int d = 1; d <= max_degree; ++d) {
      EXPECT_EQ(counts[static_cast<std::size_t>(d) - 1], witt_reference(m, d)) << "m=" << m << " d=" << d;
      EXPECT_EQ(strata::witt_dimension(m, d), witt_reference(m, d));
    }
  }
}

TEST(HallBasis, ElementsSatisfyHallsRule) {
  const HallBasis h(3, 6);
  for (int i = 0; i < h.size(); ++i) {
    const auto& e = h[i];
    if (e.generator >= 0) continue;
    EXPECT_LT(e.left, e.right);
    EXPECT_LT(e.right, i);
    EXPECT_EQ(e.degree, h[e.left].degree + h[e.right].degree);
    const auto& r = h[e.right];
    if (r.generator < 0) EXPECT_LE(r.left, e.left);
    if (i > 0) EXPECT_LE(h[i - 1].degree, e.degree);
  }
}

TEST(HallBasis, FieldsOfGenericLinearSystemAreIndependent) {
  // Random linear fields A x, B x on R^10 generate a Lie algebra that is free up to low
  // degree, so the 2+1+2+3 = 8 Hall elements of degree <= 4 must be independent at a
  // generic point — a Hall basis with a redundant or missing element would fail.
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const int n = 10;
  std::vector<strata::VectorField> gens;
  for (int k = 0; k < 2; ++k) {
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = normal(rng) / std::sqrt(double(n));
    gens.push_back(strata::VectorField::from_function(n, [a](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      Eigen::Matrix<S, Eigen::Dynamic, 1> r(a.rows());
      for (Eigen::Index i = 0; i < a.rows(); ++i) {
        r(i) = S(0.0);
        for (Eigen::Index j = 0; j < a.cols(); ++j) r(i) += S(a(i, j)) * x(j);
      }
      return r;
    }, k == 0 ? "A" : "B"));
  }
  const HallBasis h(2, 4);
  const auto fields = h.fields(gens);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = normal(rng);
  Eigen::MatrixXd m(n, h.size());
  for (int i = 0; i < h.size(); ++i) m.col(i) = fields[static_cast<std::size_t>(i)](x);
  EXPECT_EQ(strata::numerical_rank(m), 8);
  // A non-Hall bracket, [B,[A,B]] vs Hall's [X2,[X1,X2]], and [[A,B],A] = -[A,[A,B]] add nothing.
  Eigen::MatrixXd extra(n, h.size() + 1);
  extra << m, strata::lie_bracket(strata::lie_bracket(gens[0], gens[1]), gens[0])(x);
  EXPECT_EQ(strata::numerical_rank(extra), 8);
}

TEST(HallBasis, RejectsBadArguments) {
  EXPECT_THROW(HallBasis(0, 3), strata::Error);
  EXPECT_THROW(HallBasis(2, 0), strata::Error);
}

TEST(NumericalRank, ToleranceIsRelative) {
  Eigen::MatrixXd m(3, 3);
  m << 1, 0, 0, 0, 1, 0, 0, 0, 1e-12;
  EXPECT_EQ(strata::numerical_rank(m), 2);
  EXPECT_EQ(strata::numerical_rank(m, 1e-13), 3);
  EXPECT_EQ(strata::numerical_rank(1e6 * m), 2);  // relative to sigma_max when it exceeds 1
  EXPECT_EQ(strata::numerical_rank(Eigen::MatrixXd(3, 0)), 0);
}
