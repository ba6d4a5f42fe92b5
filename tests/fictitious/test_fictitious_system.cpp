// Σ_f: strata systems (eq. 2-3), field roles, Proposition 2 and Corollary 2 by
// computation, and the bottom stratified fictitious system (eq. 6).
#include <gtest/gtest.h>

#include <random>

#include "strata/fictitious/fictitious_system.hpp"
#include "strata/fictitious/distribution.hpp"

using strata::FictitiousSystem;
using strata::FieldRole;
using strata::Stratum;
using strata::VectorField;

namespace {

// A random full state lying in the given stratum (z_i = 0 iff finger i is in contact).
Eigen::VectorXd random_state_in(const strata::StateLayout& l, const Stratum& s, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0), up(0.1, 2.0);
  Eigen::VectorXd x(l.dim());
  for (int i = 0; i < l.dim(); ++i) x(i) = uni(rng);
  for (int f = 0; f < l.fingers(); ++f) x(l.z(f)) = s.in_contact(f) ? 0.0 : up(rng);
  return x;
}

// The unit field e_k built as a generic callable, so brackets go through forward-mode
// differentiation instead of the constant-field shortcut.
VectorField unit_by_function(int n, int k, const std::string& name) {
  return VectorField::from_function(n, [n, k](const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    Eigen::Matrix<S, Eigen::Dynamic, 1> r(n);
    for (int i = 0; i < n; ++i) r(i) = S(i == k ? 1.0 : 0.0) + S(0.0) * x(i);  // depends on x formally
    return r;
  }, name);
}

}  // namespace

TEST(FictitiousSystem, HigherStratumMatchesEquationThree) {
  const FictitiousSystem fs(4);
  const auto s = fs.stratum_system(Stratum::without(4, 3));  // S_123, finger 4 free
  EXPECT_EQ(s.system.name(), "S_123");
  ASSERT_EQ(s.system.inputs(), 9);  // u^2 = (v_o^d, w_o^d, u_4^d, v_4^d, z_4^d)
  const std::vector<std::string> names = {"p_x", "p_y", "p_z", "phi_x", "phi_y", "phi_z", "u_4", "v_4", "z_4"};
  EXPECT_EQ(s.system.input_names(), names);
  // F = [I6 0; 0 I3] placed on rows (p, phi, u_4, v_4, z_4) of R^18.
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(18, 9);
  ref.topLeftCorner(6, 6).setIdentity();
  ref.bottomRightCorner(3, 3).setIdentity();
  EXPECT_TRUE((s.input_matrix - ref).isZero(0.0));
  std::mt19937 rng(1);
  const Eigen::VectorXd x = random_state_in(fs.layout(), s.stratum, rng);
  EXPECT_TRUE((s.system.matrix(x) - ref).isZero(0.0));
  Eigen::VectorXd u(9);
  u << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const Eigen::VectorXd xd = s.system.velocity(x, u);
  EXPECT_EQ(xd(fs.layout().z(3)), 9.0);
  EXPECT_EQ(xd(fs.layout().u(0)), 0.0);  // fingers in contact do not move (eq. 3)
}

TEST(FictitiousSystem, BottomStratumMatchesEquationTwo) {
  const FictitiousSystem fs(4);
  const auto b = fs.stratum_system(Stratum::bottom(4));
  EXPECT_EQ(b.system.inputs(), 6);
  EXPECT_TRUE(b.moving_off().empty());
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(18, 6);
  ref.topRows(6).setIdentity();
  EXPECT_TRUE((b.input_matrix - ref).isZero(0.0));
}

TEST(FictitiousSystem, RolesAreComputedNotDeclared) {
  // Moving off = exactly the z_i^d fields of free fingers (Definition 5/6).
  for (int n = 3; n <= 5; ++n) {
    const FictitiousSystem fs(n);
    for (const auto& s : fs.admissible_systems()) {
      std::vector<int> expected_off;
      for (int i = 0; i < s.system.inputs(); ++i)
        if (s.system.input_name(i)[0] == 'z') expected_off.push_back(i);
      EXPECT_EQ(s.moving_off(), expected_off) << s.stratum.label();
      EXPECT_EQ(static_cast<int>(s.moving_off().size()), n - s.stratum.contact_count());
      EXPECT_EQ(s.moving_on().size() + s.moving_off().size(), static_cast<std::size_t>(s.system.inputs()));
    }
  }
  // classify_field on a non-unit field: any z component makes it moving off.
  const strata::StateLayout l(3);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(l.dim());
  c(l.u(0)) = 1.0;
  EXPECT_EQ(strata::classify_field(VectorField::constant(c), l, Eigen::VectorXd::Zero(l.dim())), FieldRole::MovingOn);
  c(l.z(2)) = 1e-3;
  EXPECT_EQ(strata::classify_field(VectorField::constant(c), l, Eigen::VectorXd::Zero(l.dim())), FieldRole::MovingOff);
}

TEST(FictitiousSystem, PropositionTwoBracketsVanish) {
  // Every bracket of a moving-on and a moving-off field is zero (so flows can be
  // rearranged, Proposition 1/Corollary 1). Checked twice: through the structural
  // constant-field rule, and through real forward-mode differentiation of the same fields
  // written as callables, at random points of each stratum.
  std::mt19937 rng(42);
  for (int n = 3; n <= 5; ++n) {
    const FictitiousSystem fs(n);
    const int dim = fs.layout().dim();
    for (const auto& s : fs.admissible_systems()) {
      for (int on : s.moving_on()) {
        for (int off : s.moving_off()) {
          const VectorField& f = s.system.field(on);
          const VectorField& g = s.system.field(off);
          EXPECT_TRUE(strata::lie_bracket(f, g).is_zero());
          const VectorField fa = unit_by_function(dim, s.coordinates[static_cast<std::size_t>(on)], f.name());
          const VectorField ga = unit_by_function(dim, s.coordinates[static_cast<std::size_t>(off)], g.name());
          const VectorField b = strata::lie_bracket(fa, ga);
          ASSERT_FALSE(b.is_zero());  // really evaluated
          for (int k = 0; k < 3; ++k) {
            const Eigen::VectorXd x = random_state_in(fs.layout(), s.stratum, rng);
            EXPECT_TRUE(b(x).isZero(0.0)) << s.stratum.label() << " " << b.name();
            // and the fields themselves agree with the constant versions
            EXPECT_TRUE((fa(x) - f(x)).isZero(0.0));
          }
        }
      }
    }
  }
}

TEST(FictitiousSystem, CorollaryTwoStratifiedControllability) {
  std::mt19937 rng(3);
  for (int n = 3; n <= 5; ++n) {
    const FictitiousSystem fs(n);
    const int dim = fs.layout().dim();
    const Eigen::VectorXd x0 = random_state_in(fs.layout(), Stratum::bottom(n), rng);
    // (a) Theorem 1 with a nested chain S_{1..N} ⊂ S_{2..N} ⊂ ... ⊂ S_0 = M.
    const auto chain = fs.controllability(strata::nested_chain(n, 0), x0, true, 2);
    EXPECT_TRUE(chain.controllable) << n;
    EXPECT_EQ(chain.rank, dim);
    EXPECT_EQ(static_cast<int>(chain.witnesses.size()), dim);
    // (b) The paper's strata (bottom + every one-free stratum), summed.
    std::vector<Stratum> family{Stratum::bottom(n)};
    for (const auto& s : strata::one_free_strata(n)) family.push_back(s);
    const auto star = fs.controllability(family, x0, false, 2);
    EXPECT_TRUE(star.controllable) << n;
    EXPECT_EQ(star.rank, dim);
    // Every z_i direction is witnessed by the stratum that frees finger i (moving off).
    for (int f = 0; f < n; ++f) {
      bool found = false;
      for (const auto& w : star.witnesses)
        if (w.field.name() == "e_z_" + std::to_string(f + 1)) {
          found = true;
          EXPECT_EQ(w.stratum_name, Stratum::without(n, f).label());
        }
      EXPECT_TRUE(found) << "z_" << f + 1;
    }
    // (c) A chain of admissible strata alone can free at most N-3 fingers: rank 6+3(N-3).
    const auto admissible = fs.controllability(strata::nested_chain(n), x0, true, 2);
    EXPECT_EQ(admissible.rank, 6 + 3 * (n - 3));
    EXPECT_FALSE(admissible.controllable);
    // Brackets never help in Σ_f: depth 0 gives the same ranks.
    EXPECT_EQ(fs.controllability(family, x0, false, 0).rank, dim);
  }
}

TEST(FictitiousSystem, ControllabilityChecksTheChain) {
  const FictitiousSystem fs(4);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(18);
  EXPECT_THROW(fs.controllability({Stratum::without(4, 0), Stratum::bottom(4)}, x0), strata::Error);
  EXPECT_THROW(fs.controllability({Stratum::bottom(4), Stratum::without(4, 0), Stratum::without(4, 1)}, x0),
               strata::Error);
  Eigen::VectorXd lifted = x0;
  lifted(fs.layout().z(0)) = 0.5;  // x0 in S_234, not in the bottom
  EXPECT_THROW(fs.controllability({Stratum::bottom(4), Stratum::without(4, 0)}, lifted), strata::Error);
  EXPECT_THROW(fs.stratum_system(Stratum::bottom(5)), strata::Error);
  EXPECT_THROW(FictitiousSystem(2), strata::Error);
}

TEST(FictitiousSystem, BottomSystemSpansWithoutBrackets) {
  const FictitiousSystem fs(4);
  const auto bottom = fs.bottom_system();
  EXPECT_EQ(bottom.dim(), 14);
  EXPECT_EQ(bottom.inputs(), 14);
  EXPECT_EQ(bottom.input_names(), fs.layout().bottom_names());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  Eigen::VectorXd xb(14);
  for (int i = 0; i < 14; ++i) xb(i) = uni(rng);
  EXPECT_TRUE((bottom.matrix(xb) - Eigen::MatrixXd::Identity(14, 14)).isZero(0.0));  // eq. 6
  const auto c = strata::involutive_closure(bottom.fields(), xb, 0);
  EXPECT_EQ(c.rank, 14);
  EXPECT_TRUE(c.spans());
  EXPECT_EQ(c.witnesses.size(), 14u);
  EXPECT_NEAR(c.singular_values.minCoeff(), 1.0, 1e-15);
  // Its brackets are all zero, so the extended system adds nothing (paper, after eq. 6).
  const auto deep = strata::involutive_closure(bottom.fields(), xb, 2);
  EXPECT_EQ(deep.rank, 14);
  for (const auto& w : deep.witnesses) EXPECT_EQ(w.degree(), 1);
  // Embedded version: the moving-on fields of all strata in R^18, z rows zero.
  const auto emb = fs.bottom_system_embedded();
  EXPECT_EQ(emb.dim(), 18);
  EXPECT_EQ(emb.inputs(), 14);
  const Eigen::VectorXd x = fs.layout().from_bottom(xb);
  EXPECT_TRUE((emb.matrix(x) - fs.layout().bottom_embedding()).isZero(0.0));
  for (const auto& f : emb.fields()) EXPECT_EQ(strata::classify_field(f, fs.layout(), x), FieldRole::MovingOn);
}

TEST(FictitiousSystem, DimensionsForOtherHands) {
  for (int n = 3; n <= 6; ++n) {
    const FictitiousSystem fs(n);
    EXPECT_EQ(fs.bottom_system().dim(), 6 + 2 * n);
    EXPECT_EQ(fs.stratum_system(Stratum::bottom(n)).system.dim(), 6 + 3 * n);
  }
}
