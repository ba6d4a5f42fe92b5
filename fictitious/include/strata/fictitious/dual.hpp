#pragma once
// Forward-mode dual numbers used to differentiate vector fields EXACTLY (no finite
// differences). Level 1 is Eigen's AutoDiffScalar with one derivative direction;
// higher levels nest strata::Dual on top of it, because Eigen 3.4's AutoDiffScalar
// does not compile when nested three deep (its internals construct Scalar(0) from an
// int, which needs two user conversions). Dual<T> has the same semantics: value a,
// directional derivative b, and exact arithmetic a + b·ε with ε² = 0.
//
// A field callable written generically (`[](const auto& x) { using S = ...; }`) is
// instantiated for every level: double, Eigen::AutoDiffScalar, Dual<...>, ...
// At every level `S(c)` builds a constant from a double and `using std::sin; sin(s)`
// finds the right overload by argument-dependent lookup.
#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

namespace strata {

/// A dual number a + b·ε (ε² = 0) over any differentiable scalar T.
template <class T>
struct Dual {
  T a;  ///< value
  T b;  ///< derivative along the seeded direction

  Dual() : a(0.0), b(0.0) {}
  /// A constant (derivative zero); implicit so that literals mix with duals.
  Dual(double c) : a(T(c)), b(T(0.0)) {}  // NOLINT(google-explicit-constructor)
  Dual(int c) : a(T(double(c))), b(T(0.0)) {}  // NOLINT(google-explicit-constructor)
  /// A value with its derivative.
  Dual(const T& value, const T& derivative) : a(value), b(derivative) {}
  /// Promotes a value of the inner type (derivative zero).
  template <class U, class = std::enable_if_t<std::is_same_v<U, T> && !std::is_arithmetic_v<U>>>
  Dual(const U& value) : a(value), b(T(0.0)) {}  // NOLINT(google-explicit-constructor)

  Dual& operator+=(const Dual& o) { a += o.a; b += o.b; return *this; }
  Dual& operator-=(const Dual& o) { a -= o.a; b -= o.b; return *this; }
  Dual& operator*=(const Dual& o) { *this = *this * o; return *this; }
  Dual& operator/=(const Dual& o) { *this = *this / o; return *this; }

  friend Dual operator+(const Dual& x, const Dual& y) { return {x.a + y.a, x.b + y.b}; }
  friend Dual operator-(const Dual& x, const Dual& y) { return {x.a - y.a, x.b - y.b}; }
  friend Dual operator-(const Dual& x) { return {-x.a, -x.b}; }
  friend Dual operator+(const Dual& x) { return x; }
  friend Dual operator*(const Dual& x, const Dual& y) { return {x.a * y.a, x.a * y.b + x.b * y.a}; }
  friend Dual operator/(const Dual& x, const Dual& y) {
    T inv = T(1.0) / y.a;
    return {x.a * inv, (x.b * y.a - x.a * y.b) * inv * inv};
  }
  friend Dual operator+(const Dual& x, double c) { return {x.a + T(c), x.b}; }
  friend Dual operator+(double c, const Dual& x) { return {T(c) + x.a, x.b}; }
  friend Dual operator-(const Dual& x, double c) { return {x.a - T(c), x.b}; }
  friend Dual operator-(double c, const Dual& x) { return {T(c) - x.a, -x.b}; }
  friend Dual operator*(const Dual& x, double c) { return {x.a * T(c), x.b * T(c)}; }
  friend Dual operator*(double c, const Dual& x) { return {T(c) * x.a, T(c) * x.b}; }
  friend Dual operator/(const Dual& x, double c) { return {x.a / T(c), x.b / T(c)}; }
  friend Dual operator/(double c, const Dual& x) { return Dual(c) / x; }

  // Comparisons look at the value only (branches in a field are piecewise-smooth).
  friend bool operator<(const Dual& x, const Dual& y) { return x.a < y.a; }
  friend bool operator>(const Dual& x, const Dual& y) { return x.a > y.a; }
  friend bool operator<=(const Dual& x, const Dual& y) { return x.a <= y.a; }
  friend bool operator>=(const Dual& x, const Dual& y) { return x.a >= y.a; }
  friend bool operator==(const Dual& x, const Dual& y) { return x.a == y.a && x.b == y.b; }
  friend bool operator!=(const Dual& x, const Dual& y) { return !(x == y); }

  // Elementary functions (chain rule); found by ADL from `using std::sin; sin(x)`.
  friend Dual sin(const Dual& x) { using std::sin; using std::cos; return {sin(x.a), cos(x.a) * x.b}; }
  friend Dual cos(const Dual& x) { using std::sin; using std::cos; return {cos(x.a), -(sin(x.a) * x.b)}; }
  friend Dual tan(const Dual& x) {
    using std::tan;
    T t = tan(x.a);
    return {t, (T(1.0) + t * t) * x.b};
  }
  friend Dual exp(const Dual& x) { using std::exp; T e = exp(x.a); return {e, e * x.b}; }
  friend Dual log(const Dual& x) { using std::log; return {log(x.a), x.b / x.a}; }
  friend Dual sqrt(const Dual& x) { using std::sqrt; T s = sqrt(x.a); return {s, x.b / (T(2.0) * s)}; }
  friend Dual pow(const Dual& x, double p) {
    using std::pow;
    return {pow(x.a, p), T(p) * pow(x.a, p - 1.0) * x.b};
  }
  friend Dual asin(const Dual& x) { using std::asin; using std::sqrt; return {asin(x.a), x.b / sqrt(T(1.0) - x.a * x.a)}; }
  friend Dual acos(const Dual& x) { using std::acos; using std::sqrt; return {acos(x.a), -(x.b / sqrt(T(1.0) - x.a * x.a))}; }
  friend Dual atan(const Dual& x) { using std::atan; return {atan(x.a), x.b / (T(1.0) + x.a * x.a)}; }
  friend Dual atan2(const Dual& y, const Dual& x) {
    using std::atan2;
    T r2 = x.a * x.a + y.a * y.a;
    return {atan2(y.a, x.a), (x.a * y.b - y.a * x.b) / r2};
  }
  friend Dual tanh(const Dual& x) { using std::tanh; T t = tanh(x.a); return {t, (T(1.0) - t * t) * x.b}; }
  friend Dual sinh(const Dual& x) { using std::sinh; using std::cosh; return {sinh(x.a), cosh(x.a) * x.b}; }
  friend Dual cosh(const Dual& x) { using std::sinh; using std::cosh; return {cosh(x.a), sinh(x.a) * x.b}; }
  friend Dual abs(const Dual& x) { return x.a < T(0.0) ? -x : x; }
  friend Dual abs2(const Dual& x) { return x * x; }
};

namespace detail {

/// Eigen's first-order forward-mode scalar with one derivative direction.
using EigenDual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

template <int L>
struct LevelScalar {
  using type = Dual<typename LevelScalar<L - 1>::type>;
};
template <>
struct LevelScalar<0> {
  using type = double;
};
template <>
struct LevelScalar<1> {
  using type = EigenDual;
};

/// Deepest nesting level: a bracket of degree d needs level d-1 for its value and
/// level d for its Jacobian, so degree <= kMaxLevel + 1 (values), <= kMaxLevel (Jacobians).
inline constexpr int kMaxLevel = 6;

}  // namespace detail

/// The scalar type of nesting level L (0 = double, 1 = Eigen::AutoDiffScalar, >=2 Dual).
template <int L>
using LevelScalar = typename detail::LevelScalar<L>::type;

/// Column vector of scalars of level L.
template <int L>
using LevelVector = Eigen::Matrix<LevelScalar<L>, Eigen::Dynamic, 1>;

/// Value part of a level-L+1 scalar (a level-L scalar).
template <int L>
inline LevelScalar<L> dual_value(const LevelScalar<L + 1>& s) {
  if constexpr (L == 0) return s.value();
  else return s.a;
}

/// Derivative part of a level-L+1 scalar (a level-L scalar).
template <int L>
inline LevelScalar<L> dual_derivative(const LevelScalar<L + 1>& s) {
  if constexpr (L == 0) return s.derivatives()(0);
  else return s.b;
}

/// Builds the level-L+1 scalar value + derivative·ε.
template <int L>
inline LevelScalar<L + 1> make_dual(const LevelScalar<L>& value, const LevelScalar<L>& derivative) {
  if constexpr (L == 0) return detail::EigenDual(value, Eigen::Matrix<double, 1, 1>(derivative));
  else return Dual<LevelScalar<L>>(value, derivative);
}

}  // namespace strata

namespace Eigen {

// Eigen 3.4's AutoDiffScalar has no atan; this overload (found by ADL) completes the set
// so that one generic field callable compiles at every nesting level.
inline AutoDiffScalar<Matrix<double, 1, 1>> atan(const AutoDiffScalar<Matrix<double, 1, 1>>& x) {
  using std::atan;
  return AutoDiffScalar<Matrix<double, 1, 1>>(atan(x.value()), x.derivatives() / (1.0 + x.value() * x.value()));
}

// Lets Eigen matrices hold strata::Dual (dot products, products, Zero()).
template <class T>
struct NumTraits<strata::Dual<T>> : GenericNumTraits<strata::Dual<T>> {
  using Real = strata::Dual<T>;
  using NonInteger = strata::Dual<T>;
  using Nested = strata::Dual<T>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2 * NumTraits<T>::ReadCost,
    AddCost = 2 * NumTraits<T>::AddCost,
    MulCost = 3 * NumTraits<T>::MulCost + NumTraits<T>::AddCost
  };
  static inline Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};

// Vector<Dual> * double and double * Vector<Dual>.
template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<strata::Dual<T>, double, BinaryOp> {
  using ReturnType = strata::Dual<T>;
};
template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<double, strata::Dual<T>, BinaryOp> {
  using ReturnType = strata::Dual<T>;
};

}  // namespace Eigen
