#pragma once
// Internal to the planner: Algorithm 1 step 6, one relocation phase before a local step that the
// fingers cannot all follow. Each relocation is the paper's primitive: the moving-off flow z_i
// 0 -> h, moving-on flows u_i, v_i at height h (one coordinate at a time), z_i h -> 0.
#include <map>
#include <utility>
#include <vector>

#include "grasp_selection.hpp"
#include "plan_builder.hpp"
#include "step_check.hpp"

namespace strata::detail {

/// The gait search's bounds (planner.cpp): backtracks per planning attempt, and how often one
/// checkpoint's phase runs again (each time with one more first choice banned).
inline constexpr int kMaxBacktracks = 24;
inline constexpr int kMaxPhaseRetries = 3;
/// Relocating earlier (planner.cpp): how many local steps back a stuck finger may be relocated,
/// and how many such moves one planning attempt may make.
inline constexpr std::size_t kEarlySteps = 2;
inline constexpr int kMaxEarlyMoves = 24;
/// The last resort once backtracking is spent (planner.cpp): how many phases with chains of two
/// helpers one planning attempt may run.
inline constexpr int kMaxChainPhases = 24;

class RelocationPhase {
 public:
  /// A phase at the builder's current state, for the step that `check` found the fingers cannot
  /// follow; `ahead` are the poses the candidates' room is measured on.
  /// `banned`: per finger, candidates this phase must not choose (the gait search's backtracking).
  /// `chains`: also try chains of two helpers (run()); the gait search's last resort.
  RelocationPhase(const PlannerContext& ctx, Plan& plan, PlanBuilder& builder, std::vector<SurfaceSample>& contacts,
                  const StepCheck& check, std::vector<Pose> ahead, int step_index,
                  const std::map<int, std::vector<int>>* banned = nullptr, bool chains = false);

  /// The failing fingers first (earliest failure first), then the others; each is relocated only
  /// if the grasp holding the object without it is force closure, and (for the others) only if
  /// that gives it clearly more room. A failing finger whose hold grasp is not force closure is
  /// helped: another finger first moves to make it so, or (with `chains`, if no single move
  /// does) a chain of two, kept only if the failing finger then moves. True if any finger was
  /// relocated.
  bool run();

  /// Smallest Ferrari-Canny epsilon of the hold grasps and joint margin of the paths so far.
  double min_epsilon() const { return min_epsilon_; }
  double min_margin() const { return min_margin_; }
  /// The relocations made, in order: (finger, candidate index).
  const std::vector<std::pair<int, int>>& chosen() const { return chosen_; }

 private:
  /// Relocates finger i (helping finger `help` if >= 0); false if not possible or not useful.
  bool relocate(int i, int help);
  /// The phase's state before a tentative chain of relocations, to go back to if it fails.
  struct Undo {
    PlanBuilder::Snapshot builder;
    std::vector<SurfaceSample> contacts;
    std::vector<bool> failing;
    std::size_t chosen = 0;
    double min_epsilon = 0, min_margin = 0;
  };
  Undo save() const;
  void load(const Undo& u);
  /// True if the grasp without finger i (contacts_without) reaches the request's minimum
  /// epsilon: finger i can be lifted.
  bool removable(int i) const;
  /// Appends the relocation's flows (lift, chart legs or space moves, put down) for finger i to the plan.
  void append_flows(int i, const RelocationChoice& choice, int id);
  /// The moves at height h while the fingers `holding` hold the object: the chart legs (one
  /// coordinate each), or the space chart's staircase from `at`, the fingertip at the top of the
  /// lift (object frame).
  void append_leg_flows(int i, const RelocationChoice& choice, int id, const std::vector<int>& holding);
  void append_space_flows(int i, const RelocationChoice& choice, int id, const std::vector<int>& holding, Vec3 at);
  /// Every finger's joints, finger i's at the IK branch for fingertip centre `tip` (object frame)
  /// closest to its current joints.
  std::vector<JointVec> joints_at(int i, const Vec3& tip) const;

  const PlannerContext& ctx_;
  Plan& plan_;
  PlanBuilder& b_;
  std::vector<SurfaceSample>& contacts_;
  const StepCheck& check_;
  std::vector<Pose> ahead_;
  int step_index_;
  std::vector<bool> failing_;
  const std::map<int, std::vector<int>>* banned_;
  bool chains_;
  std::vector<std::pair<int, int>> chosen_;
  double min_epsilon_ = std::numeric_limits<double>::infinity();
  double min_margin_ = std::numeric_limits<double>::infinity();
};

}  // namespace strata::detail
