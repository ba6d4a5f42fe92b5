#pragma once
// VectorField: a state-dependent vector field f: R^n -> R^n with exact derivatives.
//
// Representation (the choice the Lie-bracket machinery rests on): a field is an
// immutable SYMBOLIC TREE whose leaves are user callables or constants and whose inner
// nodes are Lie brackets or linear combinations. Evaluation is recursive: a bracket
// [f, g](x) = Dg(x) f(x) - Df(x) g(x) is computed with two directional derivatives,
// each obtained by evaluating the child ONE nesting level deeper in forward-mode dual
// numbers (strata/fictitious/dual.hpp). Nothing is approximated: the result is exact
// up to floating-point rounding.
//
// Cost: a bracket costs 3 child evaluations (f at level L, g and f at level L+1), so a
// bracket tree of degree d costs O(3^(d-1)) leaf calls, and a level-k scalar carries 2^k
// doubles (multiplication ~3^k flops). Fine for the degrees Lafferriere-Sussmann needs
// (<= 6) on small states. Jacobians are n directional derivatives (n x that cost).
// Structural shortcuts keep constant systems cheap: a bracket of two constant fields is
// the zero field without any evaluation, a bracket with the zero field is zero, and
// Dc = 0 is never evaluated for a constant c.
//
// Nesting limit: level kMaxLevel (= 6): values of brackets of degree <= 7 and
// Jacobians of degree <= 6; deeper requests throw strata::Error.
//
// A callable must be generic in the scalar type, e.g.
//   auto g = VectorField::from_function(3, [](const auto& x) {
//     using S = typename std::decay_t<decltype(x)>::Scalar;
//     using std::cos; using std::sin;
//     Eigen::Matrix<S, Eigen::Dynamic, 1> r(3);
//     r << cos(x(2)), sin(x(2)), S(0.0);
//     return r;
//   }, "g1");
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strata/fictitious/dual.hpp"
#include "strata/geometry/error.hpp"

namespace strata {

namespace detail {

/// One pure virtual evaluation per nesting level (virtual functions cannot be templates).
template <int L>
struct EvalLevel : EvalLevel<L - 1> {
  using EvalLevel<L - 1>::eval;
  virtual LevelVector<L> eval(const LevelVector<L>& x) const = 0;
};
template <>
struct EvalLevel<0> {
  virtual ~EvalLevel() = default;
  virtual LevelVector<0> eval(const LevelVector<0>& x) const = 0;
};

/// A node of the symbolic field tree.
class FieldNode : public EvalLevel<kMaxLevel> {
 public:
  enum class Kind { Function, Constant, Bracket, Combination };
  Kind kind = Kind::Function;
  int dim = 0;
  int degree = 1;         ///< generator leaves under this node (1 for a plain field)
  int nesting = 0;        ///< dual levels needed below this node to evaluate its value
  bool constant = false;  ///< value independent of the state (known structurally)
  bool zero = false;      ///< identically zero (known structurally)
  Eigen::VectorXd constant_value;                    ///< for Kind::Constant
  std::shared_ptr<const FieldNode> left, right;      ///< for Kind::Bracket: [left, right]
  std::vector<std::shared_ptr<const FieldNode>> terms;  ///< for Kind::Combination
  std::vector<double> coefficients;                  ///< for Kind::Combination
};

/// Implements every level's virtual eval by forwarding to Derived::evaluate<L>.
template <class Derived, int L>
struct ImplementLevels : ImplementLevels<Derived, L - 1> {
  using ImplementLevels<Derived, L - 1>::eval;
  LevelVector<L> eval(const LevelVector<L>& x) const override {
    return static_cast<const Derived&>(*this).template evaluate<L>(x);
  }
};
template <class Derived>
struct ImplementLevels<Derived, -1> : FieldNode {
  using FieldNode::eval;
};

/// Leaf wrapping a generic user callable, instantiated for every level.
template <class F>
class FunctionNode final : public ImplementLevels<FunctionNode<F>, kMaxLevel> {
 public:
  FunctionNode(int n, F f) : f_(std::move(f)) {
    this->kind = FieldNode::Kind::Function;
    this->dim = n;
  }
  template <int L>
  LevelVector<L> evaluate(const LevelVector<L>& x) const {
    LevelVector<L> r = f_(x);
    require(r.size() == this->dim, "VectorField callable returned a vector of size " +
                                       std::to_string(r.size()) + ", expected the field's dimension " +
                                       std::to_string(this->dim));
    return r;
  }

 private:
  F f_;
};

}  // namespace detail

/// A vector field on R^n (immutable, cheap to copy: shares its symbolic tree).
class VectorField {
 public:
  /// A field from a callable generic in the scalar type (see the file comment).
  template <class F>
  static VectorField from_function(int dim, F f, std::string name = "f") {
    require(dim >= 1, "VectorField::from_function: dimension must be >= 1, got " + std::to_string(dim));
    return VectorField(std::make_shared<detail::FunctionNode<F>>(dim, std::move(f)), std::move(name));
  }
  /// The constant field x -> value (derivative zero; brackets among constants are zero for free).
  static VectorField constant(const Eigen::VectorXd& value, std::string name = "c");
  /// The constant unit field e_index of R^dim (eq. 5), index 0-based.
  static VectorField unit(int dim, int index, std::string name = "");
  /// The zero field of R^dim.
  static VectorField zero(int dim);

  /// Dimension n of the state space.
  int dim() const { return node_->dim; }
  /// Human-readable name ("g1", "[g1,g2]").
  const std::string& name() const { return name_; }
  /// The same field under another name.
  VectorField renamed(std::string name) const { return VectorField(node_, std::move(name)); }
  /// True when the value does not depend on the state (known from the tree, not sampled).
  bool is_constant() const { return node_->constant; }
  /// True when the field is identically zero (known from the tree, not sampled).
  bool is_zero() const { return node_->zero; }
  /// Number of generator leaves in the bracket tree (1 for a plain field).
  int degree() const { return node_->degree; }
  /// Dual nesting levels needed to evaluate the value (0 for a plain field).
  int nesting() const { return node_->nesting; }

  /// f(x); throws strata::Error if x has the wrong size.
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const;
  /// Df(x)·direction, exact (one forward-mode pass).
  Eigen::VectorXd derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& direction) const;
  /// The Jacobian Df(x) (n x n), exact (n forward-mode passes; zero without work for constants).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const;
  /// f evaluated at any nesting level (for code that nests further, e.g. new node kinds).
  template <int L>
  LevelVector<L> evaluate(const LevelVector<L>& x) const {
    return node_->eval(x);
  }

  /// The symbolic tree (for inspection: kind, children).
  const std::shared_ptr<const detail::FieldNode>& node() const { return node_; }
  /// Wraps an existing tree node.
  VectorField(std::shared_ptr<const detail::FieldNode> node, std::string name);

 private:
  std::shared_ptr<const detail::FieldNode> node_;
  std::string name_;
};

/// The Lie bracket [f, g] = Dg·f - Df·g (named "[f,g]"); brackets of brackets work to
/// degree kMaxLevel + 1. Throws strata::Error if the dimensions differ.
VectorField lie_bracket(const VectorField& f, const VectorField& g);

/// Pointwise f + g.
VectorField operator+(const VectorField& f, const VectorField& g);
/// Pointwise f - g.
VectorField operator-(const VectorField& f, const VectorField& g);
/// Pointwise c·f.
VectorField operator*(double c, const VectorField& f);
/// A linear combination sum_i c_i f_i (all of one dimension; at least one term).
VectorField linear_combination(const std::vector<double>& coefficients, const std::vector<VectorField>& fields);

/// The flow exp(t f)(x): exact for constant fields (x + t c), classical RK4 with `steps`
/// equal steps otherwise (error O((t/steps)^4)).
Eigen::VectorXd flow(const VectorField& f, const Eigen::VectorXd& x, double t, int steps = 100);

}  // namespace strata
