// Goodwine's Theorem 1 test: rank of the sum of the strata's involutive closures at x0.
#include "strata/fictitious/stratified_controllability.hpp"

namespace strata {

StratifiedControllabilityResult stratified_controllability(const std::vector<DriftlessSystem>& strata_systems,
                                                           const Eigen::VectorXd& x0, int depth, double tolerance) {
  require(!strata_systems.empty(), "stratified_controllability: no strata given");
  const int n = strata_systems.front().dim();
  StratifiedControllabilityResult r;
  r.dim = n;
  r.basis.resize(n, 0);
  for (std::size_t s = 0; s < strata_systems.size(); ++s) {
    const DriftlessSystem& sys = strata_systems[s];
    require(sys.dim() == n, "stratified_controllability: stratum '" + sys.name() + "' has dimension " +
                                std::to_string(sys.dim()) + ", the first has " + std::to_string(n));
    if (sys.inputs() == 0) {  // a stratum without fields contributes the zero distribution
      r.closures.push_back(ClosureResult{n, 0, depth, {}, Eigen::MatrixXd(n, 0), Eigen::VectorXd(), 0});
      continue;
    }
    r.closures.push_back(involutive_closure(sys.fields(), x0, depth, tolerance));
    // Sum of distributions: keep each closure witness that adds a new direction.
    for (const auto& w : r.closures.back().witnesses) {
      if (r.rank == n) break;
      Eigen::MatrixXd trial(n, r.basis.cols() + 1);
      trial << r.basis, w(x0);
      if (numerical_rank(trial, tolerance) > r.rank) {
        r.basis = trial;
        r.rank = static_cast<int>(trial.cols());
        r.witnesses.push_back(ControllabilityWitness{static_cast<int>(s), sys.name(), w});
      }
    }
  }
  r.controllable = r.rank == n;
  return r;
}

}  // namespace strata
