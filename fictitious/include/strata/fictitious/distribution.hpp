#pragma once
// Distributions at a point: numerical rank and the involutive closure up to a depth.
//
// Rank tolerance (stated once, used everywhere): a set of vectors (matrix columns) has
// numerical rank #{ sigma_i > tolerance * max(1, sigma_max) } where sigma are the singular
// values (Jacobi SVD). The default 1e-9 accepts fields of order one computed in double
// precision; scale your fields near unit size or pass a tolerance.
#include <Eigen/Core>
#include <vector>

#include "strata/fictitious/vector_field.hpp"

namespace strata {

/// Default relative rank tolerance.
inline constexpr double kRankTolerance = 1e-9;

/// Numerical rank of the columns of m (see the file comment); 0 for an empty matrix.
int numerical_rank(const Eigen::MatrixXd& m, double tolerance = kRankTolerance);

/// The involutive closure of span{f_1..f_m} evaluated at one point.
struct ClosureResult {
  int dim = 0;                           ///< dimension n of the state space
  int rank = 0;                          ///< numerical rank of the closure at x
  int depth = 0;                         ///< bracket depth used (0: the fields only)
  std::vector<VectorField> witnesses;    ///< fields/brackets whose values form a basis (greedy, Hall order)
  Eigen::MatrixXd basis;                 ///< witness values at x as columns (n x rank)
  Eigen::VectorXd singular_values;       ///< singular values of the witness matrix
  int candidates = 0;                    ///< brackets considered (structural zeros included)
  /// True when the closure spans R^n at x.
  bool spans() const { return rank == dim; }
};

/// Evaluates the fields and their P. Hall brackets of degree <= depth + 1 at x, keeping a
/// bracket when it raises the numerical rank; stops early once R^n is spanned. depth 0 is
/// the distribution itself, depth 1 adds [f_i, f_j], depth 2 adds [f_i, [f_j, f_k]], ...
/// Throws strata::Error on empty input, dimension mismatch, depth < 0 or depth > kMaxLevel.
ClosureResult involutive_closure(const std::vector<VectorField>& fields, const Eigen::VectorXd& x, int depth,
                                 double tolerance = kRankTolerance);

}  // namespace strata
