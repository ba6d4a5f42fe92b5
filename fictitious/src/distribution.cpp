// Numerical rank (SVD) and involutive closure at a point via the P. Hall basis.
#include "strata/fictitious/distribution.hpp"

#include <Eigen/SVD>
#include <algorithm>

#include "strata/fictitious/hall_basis.hpp"

namespace strata {

int numerical_rank(const Eigen::MatrixXd& m, double tolerance) {
  if (m.rows() == 0 || m.cols() == 0) return 0;
  require(m.allFinite(), "numerical_rank: matrix has NaN or infinite entries");
  require(tolerance > 0.0, "numerical_rank: tolerance must be positive");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd s = svd.singularValues();
  const double threshold = tolerance * std::max(1.0, s.size() > 0 ? s(0) : 0.0);
  return static_cast<int>((s.array() > threshold).count());
}

ClosureResult involutive_closure(const std::vector<VectorField>& fields, const Eigen::VectorXd& x, int depth,
                                 double tolerance) {
  require(!fields.empty(), "involutive_closure: no fields given");
  require(depth >= 0 && depth <= detail::kMaxLevel,
          "involutive_closure: depth " + std::to_string(depth) + " outside 0.." + std::to_string(detail::kMaxLevel));
  const int n = fields.front().dim();
  for (const auto& f : fields)
    require(f.dim() == n, "involutive_closure: field '" + f.name() + "' has dimension " + std::to_string(f.dim()) +
                              ", expected " + std::to_string(n));
  require(x.size() == n, "involutive_closure: point has dimension " + std::to_string(x.size()) + ", expected " +
                             std::to_string(n));
  ClosureResult r;
  r.dim = n;
  r.depth = depth;
  r.basis.resize(n, 0);
  // The Hall basis spans the free Lie algebra to this degree, so its image spans the
  // closure to this depth without the redundant brackets (antisymmetry, Jacobi).
  // Bracket fields are built lazily in Hall order, so a distribution that already spans
  // (the constant systems of Σ_f) never builds the thousands of higher brackets.
  const HallBasis hall(static_cast<int>(fields.size()), depth + 1);
  std::vector<VectorField> built;
  built.reserve(static_cast<std::size_t>(hall.size()));
  for (const HallElement& e : hall.elements()) {
    if (r.rank == n) break;
    if (e.generator >= 0) built.push_back(fields[static_cast<std::size_t>(e.generator)]);
    else built.push_back(lie_bracket(built[static_cast<std::size_t>(e.left)], built[static_cast<std::size_t>(e.right)]));
    const VectorField& c = built.back();
    ++r.candidates;
    if (c.is_zero()) continue;
    const Eigen::VectorXd value = c(x);
    Eigen::MatrixXd trial(n, r.basis.cols() + 1);
    trial << r.basis, value;
    if (numerical_rank(trial, tolerance) > r.rank) {
      r.basis = trial;
      r.rank = static_cast<int>(trial.cols());
      r.witnesses.push_back(c);
    }
  }
  if (r.basis.cols() > 0) r.singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(r.basis).singularValues();
  return r;
}

}  // namespace strata
