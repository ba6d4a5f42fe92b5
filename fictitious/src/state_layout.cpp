// Σ_f state layout: index arithmetic, names ("p_x", "u_2") and the bottom-stratum maps.
#include "strata/fictitious/state_layout.hpp"

#include <charconv>

#include "strata/geometry/error.hpp"

namespace strata {
namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

StateLayout::StateLayout(int fingers) : fingers_(fingers) {
  require(fingers >= 3 && fingers <= 62, "StateLayout: the fictitious system needs 3..62 fingers (three contacts "
                                         "hold the object), got " + std::to_string(fingers));
}

void StateLayout::check_finger(int finger) const {
  require(finger >= 0 && finger < fingers_, "StateLayout: finger index " + std::to_string(finger) +
                                                " outside 0.." + std::to_string(fingers_ - 1) +
                                                " (C++ finger indices are 0-based)");
}

int StateLayout::p(int axis) {
  require(axis >= 0 && axis < 3, "StateLayout::p: axis " + std::to_string(axis) + " outside 0..2");
  return axis;
}

int StateLayout::phi(int axis) {
  require(axis >= 0 && axis < 3, "StateLayout::phi: axis " + std::to_string(axis) + " outside 0..2");
  return 3 + axis;
}

int StateLayout::u(int finger) const { check_finger(finger); return finger_index(finger, 0); }
int StateLayout::v(int finger) const { check_finger(finger); return finger_index(finger, 1); }
int StateLayout::z(int finger) const { check_finger(finger); return finger_index(finger, 2); }
int StateLayout::bottom_u(int finger) const { check_finger(finger); return 6 + 2 * finger; }
int StateLayout::bottom_v(int finger) const { check_finger(finger); return 7 + 2 * finger; }

Coordinate StateLayout::coordinate(int index) const {
  require(index >= 0 && index < dim(), "StateLayout: state index " + std::to_string(index) + " outside 0.." +
                                           std::to_string(dim() - 1));
  if (index < 3) return Coordinate::Position;
  if (index < 6) return Coordinate::Orientation;
  switch ((index - 6) % 3) {
    case 0: return Coordinate::U;
    case 1: return Coordinate::V;
    default: return Coordinate::Z;
  }
}

int StateLayout::finger_of(int index) const {
  coordinate(index);  // range check
  return index < 6 ? -1 : (index - 6) / 3;
}

std::string StateLayout::name(int index) const {
  const Coordinate c = coordinate(index);
  if (c == Coordinate::Position) return std::string("p_") + kAxis[index];
  if (c == Coordinate::Orientation) return std::string("phi_") + kAxis[index - 3];
  const std::string finger = std::to_string(finger_of(index) + 1);
  if (c == Coordinate::U) return "u_" + finger;
  if (c == Coordinate::V) return "v_" + finger;
  return "z_" + finger;
}

int StateLayout::index(std::string_view name) const {
  auto fail = [&]() -> int {
    throw Error("unknown state coordinate '" + std::string(name) + "': expected p_x, p_y, p_z, phi_x, phi_y, phi_z, "
                "or u_<i>, v_<i>, z_<i> with finger i in 1.." + std::to_string(fingers_));
  };
  for (int a = 0; a < 3; ++a) {
    if (name == std::string("p_") + kAxis[a]) return a;
    if (name == std::string("phi_") + kAxis[a]) return 3 + a;
  }
  if (name.size() < 3 || name[1] != '_') return fail();
  const char kind = name[0];
  if (kind != 'u' && kind != 'v' && kind != 'z') return fail();
  const std::string_view digits = name.substr(2);
  if (digits.empty() || digits[0] == '0') return fail();  // no sign, no leading zeros
  int finger = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), finger);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || finger < 1 || finger > fingers_) return fail();
  const int base = 6 + 3 * (finger - 1);
  return kind == 'u' ? base : kind == 'v' ? base + 1 : base + 2;
}

std::vector<std::string> StateLayout::names() const {
  std::vector<std::string> n;
  for (int i = 0; i < dim(); ++i) n.push_back(name(i));
  return n;
}

std::string StateLayout::bottom_name(int bottom_index) const { return name(bottom_to_full(bottom_index)); }

int StateLayout::bottom_index(std::string_view name) const {
  const int full = index(name);
  const int b = full_to_bottom(full);
  require(b >= 0, "state coordinate '" + std::string(name) + "' is not a coordinate of the bottom stratum "
                  "(every z_i is 0 there); expected p_*, phi_*, u_<i> or v_<i>");
  return b;
}

std::vector<std::string> StateLayout::bottom_names() const {
  std::vector<std::string> n;
  for (int i = 0; i < bottom_dim(); ++i) n.push_back(bottom_name(i));
  return n;
}

int StateLayout::full_to_bottom(int index) const {
  const Coordinate c = coordinate(index);
  if (index < 6) return index;
  if (c == Coordinate::Z) return -1;
  const int finger = finger_of(index);
  return 6 + 2 * finger + (c == Coordinate::V ? 1 : 0);
}

int StateLayout::bottom_to_full(int bottom_index) const {
  require(bottom_index >= 0 && bottom_index < bottom_dim(), "StateLayout: bottom-state index " +
                                                                std::to_string(bottom_index) + " outside 0.." +
                                                                std::to_string(bottom_dim() - 1));
  if (bottom_index < 6) return bottom_index;
  const int finger = (bottom_index - 6) / 2;
  return 6 + 3 * finger + (bottom_index - 6) % 2;
}

Eigen::VectorXd StateLayout::to_bottom(const Eigen::VectorXd& x) const {
  check_full(x, "StateLayout::to_bottom");
  Eigen::VectorXd xb(bottom_dim());
  for (int b = 0; b < bottom_dim(); ++b) xb(b) = x(bottom_to_full(b));
  return xb;
}

Eigen::VectorXd StateLayout::from_bottom(const Eigen::VectorXd& xb) const {
  check_bottom(xb, "StateLayout::from_bottom");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dim());
  for (int b = 0; b < bottom_dim(); ++b) x(bottom_to_full(b)) = xb(b);
  return x;
}

Eigen::MatrixXd StateLayout::bottom_embedding() const {
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(dim(), bottom_dim());
  for (int b = 0; b < bottom_dim(); ++b) e(bottom_to_full(b), b) = 1.0;
  return e;
}

void StateLayout::check_full(const Eigen::VectorXd& x, const std::string& what) const {
  require(x.size() == dim(), what + ": state has " + std::to_string(x.size()) + " entries, expected 6 + 3N = " +
                                 std::to_string(dim()) + " for N = " + std::to_string(fingers_) + " fingers");
}

void StateLayout::check_bottom(const Eigen::VectorXd& xb, const std::string& what) const {
  require(xb.size() == bottom_dim(), what + ": bottom state has " + std::to_string(xb.size()) +
                                         " entries, expected 6 + 2N = " + std::to_string(bottom_dim()) + " for N = " +
                                         std::to_string(fingers_) + " fingers");
}

}  // namespace strata
