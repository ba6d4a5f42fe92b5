#pragma once
// The fictitious stratified system Σ_f (paper Definition 7, eq. 2-6).
//   S_{1..N} (bottom):  x' = e_{p,phi} u^1          (6 fields: p_x..phi_z), eq. 2
//   stratum with free fingers F: x' = [e_{p,phi}, e_{u_i}, e_{v_i}, e_{z_i} for i in F] u^2, eq. 3
// Every field is a constant unit vector e_k of R^{6+3N} (eq. 5); inputs are named after
// the coordinate they drive ("p_x", "phi_y", "u_2", "z_2"), the names plan.json uses.
// The paper defines only admissible strata (>= 3 contacts); stratum_system() accepts any
// stratum with the same rule (free fingers move in u, v, z) so that chains down to S_0 = M
// can be examined, and says so via Stratum::admissible().
#include <Eigen/Core>
#include <vector>

#include "strata/fictitious/driftless_system.hpp"
#include "strata/fictitious/state_layout.hpp"
#include "strata/fictitious/stratified_controllability.hpp"
#include "strata/fictitious/stratum.hpp"

namespace strata {

/// Definition 5/6: a moving-off field can change the contact set, a moving-on one cannot.
enum class FieldRole { MovingOn, MovingOff };

/// Classifies a field at x by computation: moving off iff it has a nonzero (> tolerance)
/// component along some z_i, i.e. its flow changes a finger's distance to the object and
/// so can make or break a contact; otherwise it stays in the stratum (moving on).
FieldRole classify_field(const VectorField& field, const StateLayout& layout, const Eigen::VectorXd& x,
                         double tolerance = 1e-12);

/// One stratum's driftless system x' = F u with its constant input matrix and field roles.
struct StratumSystem {
  Stratum stratum;                 ///< the contact set
  DriftlessSystem system;          ///< fields on R^{6+3N}, named after the coordinates they drive
  std::vector<int> coordinates;    ///< full-state index driven by each input (field i = e_{coordinates[i]})
  std::vector<FieldRole> roles;    ///< computed with classify_field at a point of the stratum
  Eigen::MatrixXd input_matrix;    ///< F: (6+3N) x inputs, constant (columns e_k)
  /// Indices of moving-on inputs.
  std::vector<int> moving_on() const;
  /// Indices of moving-off inputs (the z_i^d of free fingers).
  std::vector<int> moving_off() const;
};

/// Σ_f for N >= 3 fingers.
class FictitiousSystem {
 public:
  /// Σ_f for `fingers` fingers; throws strata::Error unless 3 <= fingers <= 62.
  explicit FictitiousSystem(int fingers);

  /// The state layout.
  const StateLayout& layout() const { return layout_; }
  /// Number of fingers.
  int fingers() const { return layout_.fingers(); }

  /// The system of a stratum (eq. 2 for the bottom, eq. 3 for higher strata); inputs are
  /// p_x..phi_z then u_i, v_i, z_i of each free finger in increasing order. Throws if the
  /// stratum has another finger count.
  StratumSystem stratum_system(const Stratum& stratum) const;
  /// Systems of all admissible strata, bottom first.
  std::vector<StratumSystem> admissible_systems() const;

  /// The bottom stratified fictitious system (eq. 6) on R^{6+2N}: the unit fields of
  /// p_x..phi_z, u_1, v_1, ..., u_N, v_N (moving-on fields of all strata, restricted).
  DriftlessSystem bottom_system() const;
  /// The same fields embedded in R^{6+3N} (z components zero).
  DriftlessSystem bottom_system_embedded() const;

  /// Goodwine's test (Theorem 1) on the given strata at x0 (full state). With
  /// require_nested the strata must form a chain bottom-first (each a subset of the next)
  /// and x0 must lie in the first; otherwise any family is summed (documented deviation:
  /// the paper's admissible strata do not contain a chain long enough to span R^{6+3N}).
  StratifiedControllabilityResult controllability(const std::vector<Stratum>& strata, const Eigen::VectorXd& x0,
                                                  bool require_nested = true, int depth = 2,
                                                  double tolerance = kRankTolerance) const;

 private:
  StateLayout layout_;
};

}  // namespace strata
