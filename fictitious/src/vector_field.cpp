// Symbolic field tree: constant, bracket and linear-combination nodes, and the
// level-0 entry points (value, directional derivative, Jacobian, flow).
#include "strata/fictitious/vector_field.hpp"

#include <cmath>

namespace strata {
namespace {

using detail::FieldNode;
using detail::ImplementLevels;
using detail::kMaxLevel;
using NodePtr = std::shared_ptr<const FieldNode>;

// x + ε·d at the next level.
template <int L>
LevelVector<L + 1> seed(const LevelVector<L>& x, const LevelVector<L>& d) {
  LevelVector<L + 1> y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) y(i) = make_dual<L>(x(i), d(i));
  return y;
}

template <int L>
void split(const LevelVector<L + 1>& y, LevelVector<L>& value, LevelVector<L>& derivative) {
  value.resize(y.size());
  derivative.resize(y.size());
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    value(i) = dual_value<L>(y(i));
    derivative(i) = dual_derivative<L>(y(i));
  }
}

template <int L>
LevelVector<L> zeros(int n) {
  LevelVector<L> r(n);
  for (int i = 0; i < n; ++i) r(i) = LevelScalar<L>(0.0);
  return r;
}

class ConstantNode final : public ImplementLevels<ConstantNode, kMaxLevel> {
 public:
  explicit ConstantNode(const Eigen::VectorXd& c) {
    kind = Kind::Constant;
    dim = static_cast<int>(c.size());
    constant = true;
    zero = c.isZero(0.0);
    constant_value = c;
  }
  template <int L>
  LevelVector<L> evaluate(const LevelVector<L>& x) const {
    LevelVector<L> r(dim);
    for (int i = 0; i < dim; ++i) r(i) = LevelScalar<L>(constant_value(i));
    return r;
  }
};

class BracketNode final : public ImplementLevels<BracketNode, kMaxLevel> {
 public:
  BracketNode(NodePtr f, NodePtr g) {
    kind = Kind::Bracket;
    dim = f->dim;
    degree = f->degree + g->degree;
    nesting = 1 + std::max(f->nesting, g->nesting);
    left = std::move(f);
    right = std::move(g);
  }
  // [f,g](x) = Dg(x) f(x) - Df(x) g(x), each D· a forward-mode pass one level deeper.
  template <int L>
  LevelVector<L> evaluate(const LevelVector<L>& x) const {
    if constexpr (L >= kMaxLevel) {
      throw Error("Lie bracket of degree " + std::to_string(degree) +
                  " needs more dual nesting levels than the supported " + std::to_string(kMaxLevel) +
                  "; use brackets of lower degree");
    } else {
      const FieldNode& f = *left;
      const FieldNode& g = *right;
      LevelVector<L> fx, gx, dg_f, df_g;
      fx = f.eval(x);
      if (g.constant) {
        gx = g.eval(x);
        dg_f = zeros<L>(dim);
      } else {
        split<L>(g.eval(seed<L>(x, fx)), gx, dg_f);
      }
      if (f.constant) {
        df_g = zeros<L>(dim);
      } else {
        LevelVector<L> unused;
        split<L>(f.eval(seed<L>(x, gx)), unused, df_g);
      }
      return dg_f - df_g;
    }
  }
};

class CombinationNode final : public ImplementLevels<CombinationNode, kMaxLevel> {
 public:
  CombinationNode(std::vector<NodePtr> t, std::vector<double> c) {
    kind = Kind::Combination;
    dim = t.front()->dim;
    degree = 0;
    constant = true;
    for (const auto& n : t) {
      degree = std::max(degree, n->degree);
      nesting = std::max(nesting, n->nesting);
      constant = constant && n->constant;
    }
    terms = std::move(t);
    coefficients = std::move(c);
  }
  template <int L>
  LevelVector<L> evaluate(const LevelVector<L>& x) const {
    LevelVector<L> r = zeros<L>(dim);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      LevelVector<L> t = terms[k]->eval(x);
      const double c = coefficients[k];
      for (int i = 0; i < dim; ++i) r(i) += t(i) * LevelScalar<L>(c);
    }
    return r;
  }
};

void check_state(const VectorField& f, const Eigen::VectorXd& x, const char* what) {
  require(x.size() == f.dim(), std::string(what) + ": state has dimension " + std::to_string(x.size()) +
                                   ", field '" + f.name() + "' expects " + std::to_string(f.dim()));
  require(x.allFinite(), std::string(what) + ": state of field '" + f.name() + "' has a NaN or infinite entry");
}

void check_nesting(const VectorField& f, int extra, const char* what) {
  require(f.nesting() + extra <= kMaxLevel,
          std::string(what) + ": field '" + f.name() + "' (bracket degree " + std::to_string(f.degree()) +
              ") needs " + std::to_string(f.nesting() + extra) + " dual nesting levels, at most " +
              std::to_string(kMaxLevel) + " are supported");
}

Eigen::VectorXd checked_result(const VectorField& f, Eigen::VectorXd r, const char* what) {
  require(r.allFinite(), std::string(what) + ": field '" + f.name() +
                             "' evaluated to NaN or infinity (outside its domain?)");
  return r;
}

}  // namespace

VectorField::VectorField(std::shared_ptr<const detail::FieldNode> node, std::string name)
    : node_(std::move(node)), name_(std::move(name)) {
  require(node_ != nullptr, "VectorField: null node");
}

VectorField VectorField::constant(const Eigen::VectorXd& value, std::string name) {
  require(value.size() >= 1, "VectorField::constant: value must have at least one entry");
  require(value.allFinite(), "VectorField::constant: value '" + name + "' has a NaN or infinite entry");
  return VectorField(std::make_shared<ConstantNode>(value), std::move(name));
}

VectorField VectorField::unit(int dim, int index, std::string name) {
  require(dim >= 1 && index >= 0 && index < dim, "VectorField::unit: index " + std::to_string(index) +
                                                     " outside 0.." + std::to_string(dim - 1));
  if (name.empty()) name = "e" + std::to_string(index);
  return constant(Eigen::VectorXd::Unit(dim, index), std::move(name));
}

VectorField VectorField::zero(int dim) {
  require(dim >= 1, "VectorField::zero: dimension must be >= 1, got " + std::to_string(dim));
  return constant(Eigen::VectorXd::Zero(dim), "0");
}

Eigen::VectorXd VectorField::operator()(const Eigen::VectorXd& x) const {
  check_state(*this, x, "VectorField evaluation");
  check_nesting(*this, 0, "VectorField evaluation");
  if (node_->constant && node_->kind == detail::FieldNode::Kind::Constant) return node_->constant_value;
  return checked_result(*this, node_->eval(LevelVector<0>(x)), "VectorField evaluation");
}

Eigen::VectorXd VectorField::derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& direction) const {
  check_state(*this, x, "VectorField::derivative");
  require(direction.size() == dim(), "VectorField::derivative: direction has dimension " +
                                         std::to_string(direction.size()) + ", expected " + std::to_string(dim()));
  if (node_->constant) return Eigen::VectorXd::Zero(dim());
  check_nesting(*this, 1, "VectorField::derivative");
  LevelVector<0> value, d;
  split<0>(node_->eval(seed<0>(LevelVector<0>(x), LevelVector<0>(direction))), value, d);
  return checked_result(*this, d, "VectorField::derivative");
}

Eigen::MatrixXd VectorField::jacobian(const Eigen::VectorXd& x) const {
  check_state(*this, x, "VectorField::jacobian");
  const int n = dim();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
  if (node_->constant) return j;
  for (int c = 0; c < n; ++c) j.col(c) = derivative(x, Eigen::VectorXd::Unit(n, c));
  return j;
}

VectorField lie_bracket(const VectorField& f, const VectorField& g) {
  require(f.dim() == g.dim(), "lie_bracket: fields '" + f.name() + "' (dim " + std::to_string(f.dim()) +
                                  ") and '" + g.name() + "' (dim " + std::to_string(g.dim()) +
                                  ") live in different spaces");
  std::string name = "[" + f.name() + "," + g.name() + "]";
  // Structural zeros: constant fields commute, 0 commutes with everything, [f, f] = 0.
  if ((f.is_constant() && g.is_constant()) || f.is_zero() || g.is_zero() || f.node() == g.node()) {
    auto z = std::make_shared<ConstantNode>(Eigen::VectorXd::Zero(f.dim()));
    return VectorField(z, std::move(name));
  }
  return VectorField(std::make_shared<BracketNode>(f.node(), g.node()), std::move(name));
}

VectorField linear_combination(const std::vector<double>& coefficients, const std::vector<VectorField>& fields) {
  require(!fields.empty(), "linear_combination: no fields given");
  require(coefficients.size() == fields.size(), "linear_combination: " + std::to_string(coefficients.size()) +
                                                    " coefficients for " + std::to_string(fields.size()) + " fields");
  std::vector<NodePtr> nodes;
  std::string name;
  bool all_constant = true;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    require(fields[k].dim() == fields[0].dim(), "linear_combination: field '" + fields[k].name() +
                                                    "' has dimension " + std::to_string(fields[k].dim()) +
                                                    ", expected " + std::to_string(fields[0].dim()));
    require(std::isfinite(coefficients[k]), "linear_combination: coefficient " + std::to_string(k) + " is not finite");
    nodes.push_back(fields[k].node());
    all_constant = all_constant && fields[k].node()->kind == detail::FieldNode::Kind::Constant;
    if (k > 0) name += "+";
    name += std::to_string(coefficients[k]) + "*" + fields[k].name();
  }
  if (all_constant) {  // fold constants so that brackets with the result stay structural zeros
    Eigen::VectorXd c = Eigen::VectorXd::Zero(fields[0].dim());
    for (std::size_t k = 0; k < fields.size(); ++k) c += coefficients[k] * fields[k].node()->constant_value;
    return VectorField(std::make_shared<ConstantNode>(c), std::move(name));
  }
  return VectorField(std::make_shared<CombinationNode>(std::move(nodes), coefficients), std::move(name));
}

VectorField operator+(const VectorField& f, const VectorField& g) {
  return linear_combination({1.0, 1.0}, {f, g}).renamed("(" + f.name() + "+" + g.name() + ")");
}

VectorField operator-(const VectorField& f, const VectorField& g) {
  return linear_combination({1.0, -1.0}, {f, g}).renamed("(" + f.name() + "-" + g.name() + ")");
}

VectorField operator*(double c, const VectorField& f) { return linear_combination({c}, {f}); }

Eigen::VectorXd flow(const VectorField& f, const Eigen::VectorXd& x, double t, int steps) {
  check_state(f, x, "flow");
  require(std::isfinite(t), "flow: time is not finite");
  if (f.is_constant()) return x + t * f(x);
  require(steps >= 1, "flow: steps must be >= 1, got " + std::to_string(steps));
  const double h = t / steps;
  Eigen::VectorXd y = x;
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd k1 = f(y);
    const Eigen::VectorXd k2 = f(y + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(y + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(y + h * k3);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return y;
}

}  // namespace strata
