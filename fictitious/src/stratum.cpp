// Strata as contact bitmasks: construction, queries, labels and enumeration.
#include "strata/fictitious/stratum.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "strata/geometry/error.hpp"

namespace strata {
namespace {
std::uint64_t all_mask(int fingers) { return (std::uint64_t{1} << fingers) - 1; }
}  // namespace

Stratum::Stratum(int fingers, std::uint64_t contact_mask) : fingers_(fingers), mask_(contact_mask) {
  require(fingers >= 1 && fingers <= 62, "Stratum: finger count " + std::to_string(fingers) + " outside 1..62");
  require((contact_mask & ~all_mask(fingers)) == 0,
          "Stratum: contact mask names a finger beyond the " + std::to_string(fingers) + " fingers of the hand");
}

Stratum Stratum::bottom(int fingers) {
  require(fingers >= 1 && fingers <= 62, "Stratum: finger count " + std::to_string(fingers) + " outside 1..62");
  return Stratum(fingers, all_mask(fingers));
}

Stratum Stratum::from_contacts(int fingers, const std::vector<int>& contacts) {
  require(fingers >= 1 && fingers <= 62, "Stratum: finger count " + std::to_string(fingers) + " outside 1..62");
  std::uint64_t m = 0;
  for (int c : contacts) {
    require(c >= 0 && c < fingers, "Stratum::from_contacts: finger " + std::to_string(c) + " outside 0.." +
                                       std::to_string(fingers - 1) + " (0-based)");
    require((m >> c & 1U) == 0, "Stratum::from_contacts: finger " + std::to_string(c) + " listed twice");
    m |= std::uint64_t{1} << c;
  }
  return Stratum(fingers, m);
}

Stratum Stratum::without(int fingers, int free_finger) {
  require(free_finger >= 0 && free_finger < fingers, "Stratum::without: finger " + std::to_string(free_finger) +
                                                         " outside 0.." + std::to_string(fingers - 1));
  return Stratum(fingers, all_mask(fingers) & ~(std::uint64_t{1} << free_finger));
}

Stratum Stratum::of_state(const StateLayout& layout, const Eigen::VectorXd& x, double tolerance) {
  layout.check_full(x, "Stratum::of_state");
  require(tolerance >= 0.0, "Stratum::of_state: tolerance must be >= 0");
  std::uint64_t m = 0;
  for (int i = 0; i < layout.fingers(); ++i) {
    const double z = x(layout.z(i));
    require(std::isfinite(z), "Stratum::of_state: z_" + std::to_string(i + 1) + " is not finite");
    if (std::abs(z) <= tolerance) m |= std::uint64_t{1} << i;
  }
  return Stratum(layout.fingers(), m);
}

bool Stratum::in_contact(int finger) const {
  require(finger >= 0 && finger < fingers_, "Stratum::in_contact: finger " + std::to_string(finger) +
                                                " outside 0.." + std::to_string(fingers_ - 1));
  return (mask_ >> finger & 1U) != 0;
}

std::vector<int> Stratum::contacts() const {
  std::vector<int> c;
  for (int i = 0; i < fingers_; ++i)
    if (mask_ >> i & 1U) c.push_back(i);
  return c;
}

std::vector<int> Stratum::free_fingers() const {
  std::vector<int> c;
  for (int i = 0; i < fingers_; ++i)
    if (!(mask_ >> i & 1U)) c.push_back(i);
  return c;
}

int Stratum::contact_count() const { return std::popcount(mask_); }
bool Stratum::is_bottom() const { return mask_ == all_mask(fingers_); }
bool Stratum::admissible(int min_contacts) const { return contact_count() >= min_contacts; }

bool Stratum::is_subset_of(const Stratum& higher) const {
  require(fingers_ == higher.fingers_, "Stratum::is_subset_of: strata of hands with " + std::to_string(fingers_) +
                                           " and " + std::to_string(higher.fingers_) + " fingers");
  return (mask_ & higher.mask_) == higher.mask_;
}

std::string Stratum::label() const {
  if (mask_ == 0) return "S_0";
  std::string s = "S_";
  if (fingers_ < 10) {
    for (int c : contacts()) s += std::to_string(c + 1);
    return s;
  }
  s += "{";
  bool first = true;
  for (int c : contacts()) {
    if (!first) s += ",";
    s += std::to_string(c + 1);
    first = false;
  }
  return s + "}";
}

std::vector<Stratum> admissible_strata(int fingers, int min_contacts) {
  require(fingers >= 1 && fingers <= 20, "admissible_strata: enumerating 2^N strata needs N in 1..20, got " +
                                             std::to_string(fingers));
  std::vector<Stratum> out;
  for (std::uint64_t m = 0; m <= all_mask(fingers); ++m)
    if (std::popcount(m) >= min_contacts) out.emplace_back(fingers, m);
  std::stable_sort(out.begin(), out.end(), [](const Stratum& a, const Stratum& b) {
    if (a.contact_count() != b.contact_count()) return a.contact_count() > b.contact_count();
    return a.mask() > b.mask();  // S_234 (finger 1 free) before S_134, ...
  });
  return out;
}

std::vector<Stratum> one_free_strata(int fingers) {
  std::vector<Stratum> out;
  for (int i = 0; i < fingers; ++i) out.push_back(Stratum::without(fingers, i));
  return out;
}

std::vector<Stratum> nested_chain(int fingers, int min_contacts) {
  std::vector<Stratum> out{Stratum::bottom(fingers)};
  std::uint64_t m = all_mask(fingers);
  for (int i = 0; i < fingers; ++i) {
    m &= ~(std::uint64_t{1} << i);
    if (std::popcount(m) < min_contacts) break;
    out.emplace_back(fingers, m);
  }
  return out;
}

}  // namespace strata
