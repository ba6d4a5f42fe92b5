#pragma once
// P. Hall basis of the free Lie algebra on m generators up to a degree (the basis the
// Lafferriere-Sussmann steering method expands in; paper section 3). Conventions
// (Murray-Sastry / Lafferriere-Sussmann):
//   1. the generators X_1 < ... < X_m are in H;
//   2. deg H_i < deg H_j implies H_i < H_j (elements are listed by degree; within a degree
//      in generation order, which fixes the total order);
//   3. [H_i, H_j] is in H iff H_i, H_j in H, H_i < H_j, and H_j is a generator or
//      H_j = [H_l, H_r] with H_l <= H_i.
// The number of elements of degree d is Witt's formula (1/d) sum_{k|d} mu(k) m^(d/k).
#include <string>
#include <vector>

#include "strata/fictitious/vector_field.hpp"

namespace strata {

/// One element of a Hall basis: a generator (left = right = -1) or [left, right].
struct HallElement {
  int generator = -1;  ///< generator index (0-based) for degree-1 elements, else -1
  int left = -1;       ///< index of the left factor in the basis, -1 for generators
  int right = -1;      ///< index of the right factor in the basis, -1 for generators
  int degree = 1;      ///< total degree
};

/// The P. Hall basis on `generators` letters up to `max_degree`.
class HallBasis {
 public:
  /// Generates the basis (generators >= 1, max_degree >= 1; throws strata::Error otherwise).
  HallBasis(int generators, int max_degree);

  /// Number of generators m.
  int generators() const { return generators_; }
  /// Largest degree included.
  int max_degree() const { return max_degree_; }
  /// Number of elements.
  int size() const { return static_cast<int>(elements_.size()); }
  /// Element i (0-based, in Hall order).
  const HallElement& operator[](int i) const { return elements_.at(static_cast<std::size_t>(i)); }
  /// All elements in Hall order.
  const std::vector<HallElement>& elements() const { return elements_; }
  /// Number of elements of each degree 1..max_degree (entry d-1 is degree d).
  std::vector<int> count_per_degree() const;
  /// Bracket expression of element i, e.g. "[X1,[X1,X2]]" (names default to X1..Xm).
  std::string to_string(int i, const std::vector<std::string>& names = {}) const;
  /// The basis elements as vector fields built from the given generator fields (shares subtrees).
  std::vector<VectorField> fields(const std::vector<VectorField>& generator_fields) const;

 private:
  int generators_;
  int max_degree_;
  std::vector<HallElement> elements_;
};

/// Witt's formula: dimension of the degree-d part of the free Lie algebra on m generators.
long long witt_dimension(int generators, int degree);

}  // namespace strata
