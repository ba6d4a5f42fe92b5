#include "surface_routes.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace strata::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool share_chart(const std::vector<int>& a, const std::vector<int>& b) {
  auto i = a.begin(), j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (*i == *j) return true;
    *i < *j ? ++i : ++j;
  }
  return false;
}

// The step from a to b (length d) follows the surface: its midpoint is near the object.
bool hugs_surface(const Object& object, const Vec3& a, const Vec3& b, double d) {
  const double z = object.project(0.5 * (a + b), ProjectionMode::closest).coords.z;
  return std::abs(z) <= kRouteHug * d;
}

}  // namespace

CandidateGraph candidate_graph(const Object& object, const std::vector<SurfaceSample>& candidates) {
  const std::size_t n = candidates.size();
  CandidateGraph g;
  g.charts.resize(n);
  g.next.resize(n);
  for (std::size_t c = 0; c < n; ++c) g.charts[c] = object.charts_at(candidates[c].coords());
  if (n < 2) return g;
  std::vector<double> nearest(n, kInf);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b) nearest[a] = std::min(nearest[a], (candidates[a].point - candidates[b].point).norm());
  std::vector<double> sorted = nearest;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
  g.reach = kRouteReach * sorted[n / 2];
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double d = (candidates[a].point - candidates[b].point).norm();
      if (d > g.reach || !share_chart(g.charts[a], g.charts[b])) continue;
      if (!hugs_surface(object, candidates[a].point, candidates[b].point, d)) continue;
      g.next[a].emplace_back(static_cast<int>(b), d);
      g.next[b].emplace_back(static_cast<int>(a), d);
    }
  return g;
}

SurfaceRoutes::SurfaceRoutes(const PlannerContext& ctx, const SurfaceSample& from, std::function<bool(int)> usable)
    : ctx_(ctx), graph_(ctx.candidate_graph()), usable_(std::move(usable)) {
  const std::size_t n = ctx.candidates.size();
  dist_.assign(n, kInf);
  prev_.assign(n, -1);
  state_.assign(n, -1);
  settled_.assign(n, 0);
  for (const auto& [c, d] : attach(from))
    if (enter(c) && d < dist_[static_cast<std::size_t>(c)]) {
      dist_[static_cast<std::size_t>(c)] = d;
      heap_.emplace(d, c);
    }
}

std::vector<std::pair<int, double>> SurfaceRoutes::attach(const SurfaceSample& s) const {
  std::vector<std::pair<int, double>> out;
  if (graph_.reach <= 0) return out;
  const std::vector<int> charts = ctx_.object.charts_at(s.coords());
  for (std::size_t c = 0; c < ctx_.candidates.size(); ++c) {
    const double d = (ctx_.candidates[c].point - s.point).norm();
    if (d > graph_.reach || !share_chart(charts, graph_.charts[c])) continue;
    if (d > 0 && !hugs_surface(ctx_.object, s.point, ctx_.candidates[c].point, d)) continue;
    out.emplace_back(static_cast<int>(c), d);
  }
  return out;
}

bool SurfaceRoutes::enter(int c) {
  signed char& s = state_[static_cast<std::size_t>(c)];
  if (s < 0) s = usable_(c) ? 1 : 0;
  return s == 1;
}

void SurfaceRoutes::settle_until(const std::vector<std::pair<int, double>>& wanted) {
  auto done = [&] {
    return std::all_of(wanted.begin(), wanted.end(), [&](const auto& w) {
      return settled_[static_cast<std::size_t>(w.first)] || state_[static_cast<std::size_t>(w.first)] == 0;
    });
  };
  while (!heap_.empty() && !done()) {
    const auto [d, u] = heap_.top();
    heap_.pop();
    const std::size_t ui = static_cast<std::size_t>(u);
    if (settled_[ui] || d > dist_[ui]) continue;
    settled_[ui] = 1;
    for (const auto& [v, w] : graph_.next[ui]) {
      const std::size_t vi = static_cast<std::size_t>(v);
      if (settled_[vi] || !enter(v)) continue;
      const double nd = d + w;
      // Ties: the lower predecessor index, so the routes do not depend on the heap's order.
      if (nd < dist_[vi] || (nd == dist_[vi] && u < prev_[vi])) {
        dist_[vi] = nd;
        prev_[vi] = u;
        heap_.emplace(nd, v);
      }
    }
  }
}

std::vector<int> SurfaceRoutes::route(const SurfaceSample& to) {
  const std::vector<std::pair<int, double>> ends = attach(to);
  settle_until(ends);
  // The end with the shortest total; ties: the shorter last step (the target itself when it is
  // a candidate: its predecessor ties with it), then the lower index.
  int best = -1;
  double best_total = kInf, best_step = kInf;
  for (const auto& [c, d] : ends) {
    const std::size_t ci = static_cast<std::size_t>(c);
    if (!settled_[ci]) continue;
    const double total = dist_[ci] + d;
    if (total < best_total || (total == best_total && (d < best_step || (d == best_step && c < best))))
      best = c, best_total = total, best_step = d;
  }
  std::vector<int> out;
  for (int c = best; c >= 0; c = prev_[static_cast<std::size_t>(c)]) out.push_back(c);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace strata::detail
