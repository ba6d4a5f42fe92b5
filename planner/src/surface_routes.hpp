#pragma once
// Internal to the planner: routes over the surface between two contacts, through the
// surface-spread candidates. They are the relocation staircase's waypoints where the straight
// chord between the two contacts leaves the surface: its closest points jump across a recess or
// between a protrusion and the body (bunny00: gaps of 0.54 between consecutive waypoints), and
// no chart holds both sides of the jump (docs/planner.md, "Relocation").
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "planner_context.hpp"

namespace strata::detail {

/// The candidates' neighbour graph. Two candidates are neighbours if they are at most `reach`
/// apart in space, some chart holds both (so a step between them runs in one chart), and the
/// midpoint of the segment between them is within kRouteHug of that length from the surface
/// (so the step follows the surface, not a chord across a gap).
struct CandidateGraph {
  double reach = 0;                                      ///< kRouteReach x the median nearest-neighbour distance
  std::vector<std::vector<int>> charts;                  ///< Object::charts_at of each candidate, ascending
  std::vector<std::vector<std::pair<int, double>>> next; ///< each candidate's neighbours and their distances
};

/// Neighbour reach in units of the candidates' median nearest-neighbour distance, and how close
/// to the surface a neighbour segment's midpoint must stay, as a fraction of its length.
inline constexpr double kRouteReach = 2.5;
inline constexpr double kRouteHug = 0.25;

/// Builds the graph of `candidates` on `object` (deterministic).
CandidateGraph candidate_graph(const Object& object, const std::vector<SurfaceSample>& candidates);

/// Shortest routes over the candidate graph from one surface point, through the candidates that
/// `usable` accepts (asked once per candidate, when the search first reaches it). Dijkstra grown
/// on demand: each route() settles only as many candidates as it needs. Ties: lower index.
class SurfaceRoutes {
 public:
  SurfaceRoutes(const PlannerContext& ctx, const SurfaceSample& from, std::function<bool(int)> usable);

  /// Candidate indices of the route from `from` to `to`, in order, without `from`, ending at a
  /// neighbour of `to` (at `to` itself if it is a reachable candidate); empty if there is none.
  std::vector<int> route(const SurfaceSample& to);

 private:
  /// The candidates a surface point may step to directly: at most reach away, sharing a chart
  /// with it, the midpoint of the step near the surface.
  std::vector<std::pair<int, double>> attach(const SurfaceSample& s) const;
  bool enter(int c);  ///< usable, asked once
  void settle_until(const std::vector<std::pair<int, double>>& wanted);

  const PlannerContext& ctx_;
  const CandidateGraph& graph_;
  std::function<bool(int)> usable_;
  std::vector<double> dist_;
  std::vector<int> prev_;           ///< -1: reached from `from` directly
  std::vector<signed char> state_;  ///< -1 unknown, 0 unusable, 1 usable
  std::vector<char> settled_;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace strata::detail
