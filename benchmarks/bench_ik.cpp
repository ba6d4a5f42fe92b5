// IK time per solve on one finger of the default hand: the closed form (all branches, and
// with branch selection), the damped-least-squares fallback, and KDL's ChainIkSolverPos_LMA
// with orientation weights 0 (when liborocos-kdl-dev is installed), side by side.
// Targets: FK of random joint vectors inside the limits (10 deg margin); numeric solvers
// start 0.1 rad (per joint, random sign) away from the generating configuration.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <vector>

#include "strata/kinematics/dls.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/kinematics/ik.hpp"

#ifdef STRATA_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#endif

namespace {

using namespace strata;

constexpr int kTargets = 1024;
constexpr double kNumericTolerance = 1e-10;  // both numeric solvers stop at this position error

struct Problem {
  Finger finger;
  std::vector<JointVec> q_true, q_start;
  std::vector<Eigen::Vector3d> target;
};

const Problem& problem() {
  static const Problem p = [] {
    Problem pr;
    pr.finger = load_hand(std::string(STRATA_SOURCE_DIR) + "/data/hands/default.json").fingers[0];
    const Finger& f = pr.finger;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    const double margin = 10 * 3.14159265358979323846 / 180;
    for (int k = 0; k < kTargets; ++k) {
      JointVec q;
      for (int j = 0; j < 3; ++j) q[j] = f.q_min[j] + margin + (f.q_max[j] - f.q_min[j] - 2 * margin) * u(rng);
      JointVec s;
      for (int j = 0; j < 3; ++j) s[j] = q[j] + (u(rng) < 0.5 ? -0.1 : 0.1);
      pr.q_true.push_back(q);
      pr.q_start.push_back(s.cwiseMax(f.q_min).cwiseMin(f.q_max));
      pr.target.push_back(fingertip(f, q));
    }
    return pr;
  }();
  return p;
}

void BM_ClosedFormAllBranches(benchmark::State& state) {
  const Problem& p = problem();
  size_t k = 0;
  for (auto _ : state) {
    IkBranches b = ik_branches(p.finger, p.target[k]);
    benchmark::DoNotOptimize(b);
    k = (k + 1) % kTargets;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedFormAllBranches);

void BM_ClosedFormSelected(benchmark::State& state) {
  const Problem& p = problem();
  size_t k = 0;
  double worst = 0;
  for (auto _ : state) {
    const std::optional<JointVec> q = try_ik(p.finger, p.target[k], p.q_start[k]);
    benchmark::DoNotOptimize(q);
    if (q) worst = std::max(worst, (*q - p.q_true[k]).norm());
    k = (k + 1) % kTargets;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["max_dq"] = worst;  // distance to the generating configuration
}
BENCHMARK(BM_ClosedFormSelected);

void BM_Fk(benchmark::State& state) {
  const Problem& p = problem();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fingertip(p.finger, p.q_true[k]));
    k = (k + 1) % kTargets;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Fk);

void BM_DlsWarm(benchmark::State& state) {
  const Problem& p = problem();
  DlsOptions o;
  o.tolerance = kNumericTolerance;
  size_t k = 0;
  double worst = 0, iters = 0;
  int64_t n = 0, fails = 0;
  for (auto _ : state) {
    const DlsResult r = ik_dls(p.finger, p.target[k], p.q_start[k], o);
    benchmark::DoNotOptimize(r);
    worst = std::max(worst, r.error);
    iters += r.iterations;
    fails += !r.converged;
    ++n;
    k = (k + 1) % kTargets;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["max_err"] = worst;
  state.counters["iters"] = iters / n;
  state.counters["failed"] = static_cast<double>(fails) / n;
}
BENCHMARK(BM_DlsWarm);

#ifdef STRATA_HAVE_KDL
KDL::Chain kdl_chain(const Finger& f) {
  KDL::Chain c;
  const Eigen::Matrix3d& r = f.base_rotation;
  const KDL::Rotation rot(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  const KDL::Vector pos(f.base_position.x(), f.base_position.y(), f.base_position.z());
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(rot, pos)));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(0, 0, f.l0))));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY), KDL::Frame(KDL::Vector(f.l1, 0, 0))));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY), KDL::Frame(KDL::Vector(f.l2, 0, 0))));
  return c;
}

void BM_KdlLmaWarm(benchmark::State& state) {
  const Problem& p = problem();
  const KDL::Chain chain = kdl_chain(p.finger);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0, 0, 0;  // position only
  KDL::ChainIkSolverPos_LMA solver(chain, weights, kNumericTolerance, 500, 1e-15);
  KDL::ChainFkSolverPos_recursive fk(chain);
  // Same model: KDL's FK must agree with ours.
  {
    KDL::JntArray q(3);
    for (int j = 0; j < 3; ++j) q(j) = p.q_true[3][j];
    KDL::Frame t;
    fk.JntToCart(q, t);
    const Eigen::Vector3d ours = fingertip(p.finger, p.q_true[3]);
    if ((Eigen::Vector3d(t.p.x(), t.p.y(), t.p.z()) - ours).norm() > 1e-12) {
      state.SkipWithError("KDL chain does not match the finger's FK");
      return;
    }
  }
  KDL::JntArray q0(3), q(3);
  std::vector<JointVec> out(kTargets, JointVec::Zero());
  std::vector<int> rcs(kTargets, 0);
  size_t k = 0;
  for (auto _ : state) {
    for (int j = 0; j < 3; ++j) q0(j) = p.q_start[k][j];
    const Eigen::Vector3d& x = p.target[k];
    rcs[k] = solver.CartToJnt(q0, KDL::Frame(KDL::Vector(x.x(), x.y(), x.z())), q);
    out[k] = JointVec(q(0), q(1), q(2));
    k = (k + 1) % kTargets;
  }
  // Accuracy outside the timed loop (over the last kTargets solves).
  double worst = 0;
  int fails = 0;
  for (int i = 0; i < kTargets; ++i) {
    const double err = (fingertip(p.finger, out[i]) - p.target[i]).norm();
    worst = std::max(worst, err);
    fails += rcs[i] < 0 || err > 1e-6;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["max_err"] = worst;
  state.counters["failed"] = static_cast<double>(fails) / kTargets;
}
BENCHMARK(BM_KdlLmaWarm);
#endif

}  // namespace

BENCHMARK_MAIN();
