#pragma once
// Strata of Σ_f: a stratum is the set of fingers in contact (z_i = 0). S_{1..N} (all in
// contact) is the bottom stratum; the paper's higher strata S_{j1 j2 j3} have one finger
// free. A stratum is admissible (the object is held) with >= 3 contacts. S_I ⊂ S_J as
// point sets iff I ⊇ J (more contacts = lower stratum).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "strata/fictitious/state_layout.hpp"

namespace strata {

/// Minimum number of contacts for an admissible stratum (the object stays held).
inline constexpr int kMinContacts = 3;

/// A set of fingers in contact, as a bitmask over N fingers (bit i = finger i, 0-based).
class Stratum {
 public:
  /// The stratum with the given contact mask; throws if N is outside 1..62 or mask has bits >= N.
  Stratum(int fingers, std::uint64_t contact_mask);
  /// The bottom stratum S_{1..N}.
  static Stratum bottom(int fingers);
  /// The stratum whose contacts are the listed fingers (0-based, any order, no repeats).
  static Stratum from_contacts(int fingers, const std::vector<int>& contacts);
  /// The paper's higher stratum: every finger but `free_finger` (0-based) in contact.
  static Stratum without(int fingers, int free_finger);
  /// The stratum of a full state: finger i in contact iff |z_i| <= tolerance.
  static Stratum of_state(const StateLayout& layout, const Eigen::VectorXd& x, double tolerance = 1e-9);

  /// Number of fingers N.
  int fingers() const { return fingers_; }
  /// Contact bitmask.
  std::uint64_t mask() const { return mask_; }
  /// True if finger (0-based) is in contact.
  bool in_contact(int finger) const;
  /// Fingers in contact (0-based, increasing).
  std::vector<int> contacts() const;
  /// Free fingers (0-based, increasing).
  std::vector<int> free_fingers() const;
  /// Number of contacts.
  int contact_count() const;
  /// True for S_{1..N}.
  bool is_bottom() const;
  /// True if at least min_contacts fingers touch (the object is held).
  bool admissible(int min_contacts = kMinContacts) const;
  /// True if this stratum is a subset of `higher` (this has every contact of higher).
  bool is_subset_of(const Stratum& higher) const;
  /// Paper-style label with 1-based fingers: "S_1234", "S_0" for no contact, "S_{1,2,10}" for N >= 10.
  std::string label() const;

  friend bool operator==(const Stratum& a, const Stratum& b) { return a.fingers_ == b.fingers_ && a.mask_ == b.mask_; }
  friend bool operator!=(const Stratum& a, const Stratum& b) { return !(a == b); }

 private:
  int fingers_;
  std::uint64_t mask_;
};

/// All admissible strata (>= min_contacts contacts), bottom first, then by decreasing contacts, then mask.
std::vector<Stratum> admissible_strata(int fingers, int min_contacts = kMinContacts);
/// The paper's higher strata S_{j1..j_{N-1}}: exactly one finger free, finger 0 free first.
std::vector<Stratum> one_free_strata(int fingers);
/// The nested chain S_{1..N} ⊂ S_{2..N} ⊂ S_{3..N} ⊂ ... freeing fingers 1, 2, ... in order,
/// stopping once fewer than min_contacts would remain (min_contacts = 0 goes down to S_0 = M).
std::vector<Stratum> nested_chain(int fingers, int min_contacts = kMinContacts);

}  // namespace strata
