#pragma once
// Goodwine's stratified controllability test (paper Theorem 1): if for a nested sequence
// x0 in S_p ⊂ S_{p-1} ⊂ ... ⊂ S_0 the involutive closures of the strata's distributions
// at x0 sum to T_{x0}M, the system is locally stratified controllable from x0.
// This generic form takes one DriftlessSystem per stratum (all on the same R^n); the
// caller vouches for the nesting (see fictitious_system.hpp for a checked version).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "strata/fictitious/distribution.hpp"
#include "strata/fictitious/driftless_system.hpp"

namespace strata {

/// A field that contributes a new direction to the sum of closures.
struct ControllabilityWitness {
  int stratum = 0;            ///< index into the systems passed in
  std::string stratum_name;   ///< that system's name
  VectorField field;          ///< the field or bracket (its name says which)
};

/// Result of the stratified controllability test at x0.
struct StratifiedControllabilityResult {
  int dim = 0;                                   ///< n = dim T_{x0}M
  int rank = 0;                                  ///< rank of the sum of the closures
  bool controllable = false;                     ///< rank == dim
  std::vector<ClosureResult> closures;           ///< per stratum, in the order given
  std::vector<ControllabilityWitness> witnesses; ///< a basis of the sum, greedily in stratum order
  Eigen::MatrixXd basis;                         ///< witness values as columns (n x rank)
};

/// Runs Theorem 1's test: closures of each system to `depth` at x0, then the rank of
/// their sum with the stated rank tolerance (distribution.hpp). Throws strata::Error on an
/// empty list or mismatched dimensions.
StratifiedControllabilityResult stratified_controllability(const std::vector<DriftlessSystem>& strata_systems,
                                                           const Eigen::VectorXd& x0, int depth,
                                                           double tolerance = kRankTolerance);

}  // namespace strata
