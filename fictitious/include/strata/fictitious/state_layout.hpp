#pragma once
// State layout of the fictitious stratified system Σ_f (docs/conventions.md, paper eq. 2-6):
//   full   x  = (p_x, p_y, p_z, phi_x, phi_y, phi_z, u_1, v_1, z_1, ..., u_N, v_N, z_N), dim 6+3N
//   bottom xb = (p_x, p_y, p_z, phi_x, phi_y, phi_z, u_1, v_1, ..., u_N, v_N),           dim 6+2N
// Fingers are 0-based in C++ arguments and 1-based in names ("u_2" is finger index 1).
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace strata {

/// Which kind of coordinate a state index is.
enum class Coordinate { Position, Orientation, U, V, Z };

/// Index arithmetic, names and bottom-stratum maps for N >= 3 fingers.
class StateLayout {
 public:
  /// Layout for `fingers` fingers; throws strata::Error unless 3 <= fingers <= 62.
  explicit StateLayout(int fingers);

  /// Number of fingers N.
  int fingers() const { return fingers_; }
  /// Full state dimension 6 + 3N.
  int dim() const { return dim_for(fingers_); }

  // The layout's arithmetic in one place, unchecked and constexpr for the planner's hot loops.
  /// The pose coordinates p_x..phi_z come first.
  static constexpr int kPoseDim = 6;
  /// Full-state dimension of an N-finger hand.
  static constexpr int dim_for(int fingers) { return kPoseDim + 3 * fingers; }
  /// Full-state index of 0-based finger's coordinate `which` (0: u, 1: v, 2: z).
  static constexpr int finger_index(int finger, int which) { return kPoseDim + 3 * finger + which; }
  /// For a finger coordinate (index >= kPoseDim): its 0-based finger, and which of u, v, z (0, 1, 2).
  static constexpr int finger_of_index(int index) { return (index - kPoseDim) / 3; }
  static constexpr int which_of_index(int index) { return (index - kPoseDim) % 3; }
  /// Bottom-stratum state dimension 6 + 2N (z's dropped, eq. 6).
  int bottom_dim() const { return 6 + 2 * fingers_; }

  /// Index of p_axis (axis 0, 1, 2 = x, y, z) — the same in full and bottom states.
  static int p(int axis);
  /// Index of phi_axis (axis 0, 1, 2) — the same in full and bottom states.
  static int phi(int axis);
  /// Full-state index of u_i (finger 0-based); throws on a bad finger.
  int u(int finger) const;
  /// Full-state index of v_i.
  int v(int finger) const;
  /// Full-state index of z_i.
  int z(int finger) const;
  /// Bottom-state index of u_i.
  int bottom_u(int finger) const;
  /// Bottom-state index of v_i.
  int bottom_v(int finger) const;

  /// Kind of the full-state coordinate `index`.
  Coordinate coordinate(int index) const;
  /// Finger (0-based) a full-state index belongs to, -1 for p and phi.
  int finger_of(int index) const;

  /// Name of full-state index ("p_x", "phi_z", "u_2", "z_4"); throws on a bad index.
  std::string name(int index) const;
  /// Full-state index of a name; throws strata::Error naming the accepted forms.
  int index(std::string_view name) const;
  /// All full-state names in order.
  std::vector<std::string> names() const;
  /// Name of bottom-state index.
  std::string bottom_name(int bottom_index) const;
  /// Bottom-state index of a name (z names are rejected: they are not bottom coordinates).
  int bottom_index(std::string_view name) const;
  /// All bottom-state names in order.
  std::vector<std::string> bottom_names() const;

  /// Full index -> bottom index, -1 for z_i.
  int full_to_bottom(int index) const;
  /// Bottom index -> full index.
  int bottom_to_full(int bottom_index) const;
  /// Drops the z's of a full state (no check that they are zero).
  Eigen::VectorXd to_bottom(const Eigen::VectorXd& x) const;
  /// The full state with every z_i = 0 (the point of S_{1..N} with these coordinates).
  Eigen::VectorXd from_bottom(const Eigen::VectorXd& xb) const;
  /// The (6+3N) x (6+2N) 0/1 matrix E with from_bottom(xb) = E xb and to_bottom(x) = E^T x.
  Eigen::MatrixXd bottom_embedding() const;

  /// Throws strata::Error unless x has dimension 6 + 3N (what names the caller).
  void check_full(const Eigen::VectorXd& x, const std::string& what) const;
  /// Throws strata::Error unless xb has dimension 6 + 2N.
  void check_bottom(const Eigen::VectorXd& xb, const std::string& what) const;

 private:
  void check_finger(int finger) const;
  int fingers_;
};

}  // namespace strata
