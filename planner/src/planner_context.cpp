#include "planner_context.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <sstream>

#include <tbb/parallel_for.h>

#include "strata/geometry/error.hpp"
#include "strata/planner/collision.hpp"
#include "strata/planner/grasp_quality.hpp"
#include "surface_routes.hpp"

namespace strata::detail {
namespace {

std::string time_limit_message(double seconds) {
  std::ostringstream m;
  m << "planning stopped: the time limit of " << seconds
    << " s was reached before the goal (PlanRequest::time_limit, strata plan --time-limit)";
  return m.str();
}

}  // namespace

CandidateSource preferred_candidates(const ChartDomain& domain) {
  return domain.u_poles && domain.v_periodic ? CandidateSource::chart_grid : CandidateSource::surface_spread;
}

CandidateSource other_candidates(CandidateSource source) {
  return source == CandidateSource::chart_grid ? CandidateSource::surface_spread : CandidateSource::chart_grid;
}

std::vector<SurfaceSample> surface_spread_samples(const Object& object, int count) {
  const Box3 b = object.bounds();
  const Vec3 centre = b.center();
  const double radius = 0.5 * b.diagonal();
  // Points on spheres inside and around the object: the outer ones reach the convex parts, the
  // inner ones the recesses and the sides of protrusions a far point never projects to.
  constexpr int kDirections = 1024;
  constexpr double kShells[] = {0.125, 0.25, 0.5, 0.75, 1.0, 1.25};
  const double golden_angle = 3.141592653589793 * (3 - std::sqrt(5.0));
  std::vector<Vec3> points;
  points.reserve(std::size(kShells) * kDirections);
  for (const double shell : kShells)
    for (int k = 0; k < kDirections; ++k) {
      const double z = 1 - (2 * k + 1.0) / kDirections, r = std::sqrt(1 - z * z), a = k * golden_angle;
      points.push_back(centre + shell * radius * Vec3(r * std::cos(a), r * std::sin(a), z));
    }
  const std::vector<Projection> feet = object.project_all(points, ProjectionMode::closest);
  std::vector<const Projection*> pool;
  pool.reserve(feet.size());
  for (const Projection& p : feet)
    if (p.has_uv && p.point.allFinite()) pool.push_back(&p);
  // Farthest-point sampling: each pick is the pool point farthest from the picks so far (ties:
  // the lower index), so the picks cover the projected points about evenly, whatever the chart.
  std::vector<std::size_t> picks;
  const std::size_t want = std::min(pool.size(), static_cast<std::size_t>(std::max(count, 0)));
  std::vector<double> gap(pool.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  while (picks.size() < want) {
    picks.push_back(next);
    const Vec3 x = pool[next]->point;
    std::size_t far = 0;
    for (std::size_t k = 0; k < pool.size(); ++k) {
      gap[k] = std::min(gap[k], (pool[k]->point - x).squaredNorm());
      if (gap[k] > gap[far]) far = k;
    }
    next = far;
  }
  // Back to chart coordinates: the sample is what the planner will touch, lift(u, v, 0).
  std::vector<SurfaceSample> out(picks.size());
  std::vector<char> ok(picks.size(), 0);
  tbb::parallel_for(std::size_t{0}, picks.size(), [&](std::size_t k) {
    const Projection& p = *pool[picks[k]];
    try {
      const SurfaceCoords c =
          normalize_coords(object.chart_domain(p.coords.chart), {p.coords.u, p.coords.v, 0.0, p.coords.chart});
      const Lifted l = object.lift(c, ProjectionMode::smooth);
      if (!l.point.allFinite() || !l.normal.allFinite() || l.uv_distance > kChartImageTolerance) return;
      out[k] = {Vec2(c.u, c.v), c.chart, l.point, l.normal, contact_ball(object, l.point)};
      ok[k] = 1;
    } catch (const Error&) {
    }
  });
  std::vector<SurfaceSample> kept;
  kept.reserve(out.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    if (ok[k]) kept.push_back(out[k]);
  return kept;
}

PlannerContext::PlannerContext(const Object& o, const Hand& h, const PlanRequest& r, CandidateSource source)
    : object(o), hand(h), request(r), fingers(h.size()), candidate_source(source) {
  convex_ = o.convex();
  domain = o.domain();
  for (int c = 0; c < o.chart_count(); ++c) domains_.push_back(o.chart_domain(c));
  const Box3 b = o.bounds();
  torque_scale = 0.5 * (b.hi - b.lo).maxCoeff();
  require(std::isfinite(torque_scale) && torque_scale > 0, "object '" + o.name() + "' has empty bounds");
  diagonal = b.diagonal();
  clearance_tolerance = kClearanceTolerance * diagonal;
  min_relocation = kMinRelocation * diagonal;
  finger_gap = kFingerGap * diagonal;
  chart_span = std::max(domain.u_max - domain.u_min, domain.v_max - domain.v_min);
  if (source == CandidateSource::surface_spread) {
    candidates = surface_spread_samples(o, 1152);  // as many as the latitude/longitude grid
    return;
  }
  const int nu = 24, nv = domain.v_periodic ? 48 : 24;
  // A cell-centred grid over the chart (the poles, where v is undefined, are left out).
  // Points the chart cannot lift (outside a mesh's parameterised region) are skipped.
  candidates.reserve(static_cast<std::size_t>(nu * nv));
  for (int a = 0; a < nu; ++a)
    for (int c = 0; c < nv; ++c) {
      const Vec2 uv(domain.u_min + (a + 0.5) / nu * (domain.u_max - domain.u_min),
                    domain.v_min + (c + 0.5) / nv * (domain.v_max - domain.v_min));
      try {
        candidates.push_back(surface(uv, 0));
      } catch (const Error&) {
      }
    }
}

PlannerContext::~PlannerContext() = default;

const CandidateGraph& PlannerContext::candidate_graph() const {
  std::call_once(graph_once_, [this] { graph_ = std::make_unique<CandidateGraph>(detail::candidate_graph(object, candidates)); });
  return *graph_;
}

const ChartDomain& PlannerContext::chart_domain(int chart) const {
  if (chart == 0) return domain;
  require(chart > 0 && chart < static_cast<int>(domains_.size()), "chart " + std::to_string(chart) + " does not exist");
  return domains_[static_cast<std::size_t>(chart)];
}

Lifted PlannerContext::lift(const Vec2& uv, double z, int chart) const {
  const SurfaceCoords c = normalize_coords(chart_domain(chart), {uv.x(), uv.y(), z, chart});
  Lifted l = object.lift(c, ProjectionMode::smooth);
  // A mesh chart clamps (u, v) outside its image to the nearest point of its border
  // (Lifted::uv_distance): a lift that stands still and then jumps, not a path on the surface.
  // Beyond rounding, the planner treats such (u, v) as outside the chart.
  if (l.uv_distance > kChartImageTolerance)
    throw OutsideChartImage(outside_chart_image({uv.x(), uv.y(), z, chart}));
  return l;
}

SurfaceSample PlannerContext::surface(const Vec2& uv, int chart) const {
  const Lifted l = lift(uv, 0.0, chart);
  // Not require(): the message (the object's name formats numbers) would be built on every call.
  if (!l.point.allFinite() || !l.normal.allFinite()) throw Error("object '" + object.name() + "' lifted a non-finite point");
  return {uv, chart, l.point, l.normal, contact_ball(object, l.point)};
}

Vec3 PlannerContext::tip(int finger, const Vec2& uv, double z, int chart) const {
  return lift(uv, z + hand.fingers[static_cast<std::size_t>(finger)].tip_radius, chart).point;
}

namespace {

std::vector<double> epsilon_key(const std::vector<SurfaceSample>& contacts, int edges) {
  // A contact is fully determined by its chart and (u, v) (the same coordinates always lift to
  // the same point and normal), so the key is exact; the order of the contacts is part of it.
  std::vector<double> key;
  key.reserve(1 + 3 * contacts.size());
  key.push_back(edges);
  for (const auto& s : contacts) key.push_back(s.chart), key.push_back(s.uv.x()), key.push_back(s.uv.y());
  return key;
}

}  // namespace

GraspQualityOptions PlannerContext::epsilon_options(int edges) const {
  GraspQualityOptions opt;
  opt.friction = request.friction;
  opt.cone_edges = edges;
  opt.torque_scale = torque_scale;
  return opt;
}

double PlannerContext::epsilon(const std::vector<SurfaceSample>& contacts, int edges) const {
  std::vector<double> key = epsilon_key(contacts, edges);
  {
    const std::lock_guard<std::mutex> lock(epsilon_mutex_);
    const auto it = epsilon_cache_.find(key);
    if (it != epsilon_cache_.end()) return it->second;
  }
  std::vector<GraspContact> g;
  g.reserve(contacts.size());
  for (const auto& s : contacts) g.push_back({s.point, s.normal});
  const double e = ferrari_canny_epsilon(g, Vec3::Zero(), epsilon_options(edges));
  const std::lock_guard<std::mutex> lock(epsilon_mutex_);
  epsilon_cache_.emplace(std::move(key), e);
  return e;
}

bool PlannerContext::epsilon_zero_without_hull(const std::vector<SurfaceSample>& contacts, int edges) const {
  std::vector<double> key = epsilon_key(contacts, edges);
  {
    const std::lock_guard<std::mutex> lock(epsilon_mutex_);
    const auto it = epsilon_cache_.find(key);
    if (it != epsilon_cache_.end()) return !(it->second > 0);
  }
  std::vector<GraspContact> g;
  g.reserve(contacts.size());
  for (const auto& s : contacts) g.push_back({s.point, s.normal});
  if (!epsilon_is_zero_without_hull(g, Vec3::Zero(), epsilon_options(edges))) return false;
  // Exactly what epsilon() would compute and cache for this key.
  const std::lock_guard<std::mutex> lock(epsilon_mutex_);
  epsilon_cache_.emplace(std::move(key), 0.0);
  return true;
}

double PlannerContext::min_hold_epsilon(const std::vector<SurfaceSample>& contacts, int keep, int edges) const {
  // The minimum is 0 as soon as one grasp has epsilon 0: first look for one that the cache or
  // the cheap tests of ferrari_canny_epsilon show, before any hull is built (same value: the
  // loop below would return 0 on reaching it, or earlier).
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (static_cast<int>(j) == keep) continue;
    if (epsilon_zero_without_hull(contacts_without(contacts, static_cast<int>(j)), edges)) return 0;
  }
  double e = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (static_cast<int>(j) == keep) continue;
    e = std::min(e, epsilon(contacts_without(contacts, static_cast<int>(j)), edges));
    if (e <= 0) return 0;
  }
  return e;
}

int PlannerContext::chart_samples(double delta) const {
  // About kAngleResolution per sample on a latitude/longitude chart (span 2 pi); the same
  // number of samples per chart span on other charts.
  const double per_span = 2 * 3.141592653589793 / kAngleResolution;
  return std::max(2, static_cast<int>(std::ceil(std::abs(delta) / chart_span * per_span)));
}

FreeBall contact_ball(const Object& object, const Vec3& point) {
  const double diagonal = object.bounds().diagonal();
  return tangent_ball(object, point, 0.5 * diagonal, 0.5 * kClearanceTolerance * diagonal);
}

bool PlannerContext::clears_object(int finger, const Pose& pose, const JointVec& q, const ClearanceRule& rule,
                                   const FreeBall& ball, FingerPlanes* planes) const {
  if (std::chrono::steady_clock::now() > deadline)
    throw TimeLimitReached(time_limit_message(request.time_limit));
  const Finger& f = hand.fingers[static_cast<std::size_t>(finger)];
  // Without planes from earlier checks, a check still uses those of its own evaluations (made
  // only then: with the distance balls a FingerPlanes is a few kilobytes to initialise).
  std::optional<FingerPlanes> fresh;
  if (planes == nullptr) planes = &fresh.emplace();
  const FingerClearance c =
      finger_clearance(object, pose.p, pose.R, f, finger_links(f, q), rule, clearance_tolerance, ball, planes);
  collision_checks.fetch_add(1, std::memory_order_relaxed);
  distance_queries.fetch_add(c.evaluations, std::memory_order_relaxed);
  return c.clear;
}

bool PlannerContext::holds_clear(int finger, const Pose& before, const JointVec& q_before, const Pose& pose,
                                 const JointVec& q, double budget, const FreeBall& ball, FingerPlanes* planes) const {
  const Finger& f = hand.fingers[static_cast<std::size_t>(finger)];
  ClearanceRule rule = moved_between(finger_links(f, q_before), before.p, before.R, finger_links(f, q), pose.p, pose.R);
  rule.spread = budget;
  return clears_object(finger, pose, q, rule, ball, planes);
}

bool PlannerContext::clears_finger(int i, const JointVec& q_i, int j, const JointVec& q_j, double motion) const {
  const Finger& a = hand.fingers[static_cast<std::size_t>(i)];
  const Finger& b = hand.fingers[static_cast<std::size_t>(j)];
  return finger_separation(a, finger_links(a, q_i), b, finger_links(b, q_j)) >= finger_gap + motion;
}

double sample_spread(const Pose& a, const Pose& b, const JointVec& qa, const JointVec& qb) {
  return rotation_distance(a.R, b.R) + (qa - qb).cwiseAbs().sum();
}

bool ik_step(const Finger& finger, const Vec3& target, const JointVec& q_prev, double margin, JointVec& q_out,
             double& margin_out, double max_jump) {
  // = select_branch(ik_branches(...)), without building the branches it would discard.
  const std::optional<IkSolution> best = closest_branch(finger, target, q_prev);
  if (!best) return false;
  const IkSolution& s = *best;
  if (s.margin < margin) return false;
  if ((s.q - q_prev).cwiseAbs().maxCoeff() > max_jump) return false;
  q_out = s.q;
  margin_out = s.margin;
  return true;
}

bool liftable(const Finger& finger, const Vec3& lifted_target, const JointVec& q, double margin) {
  JointVec qn;
  double m = 0;
  return ik_step(finger, lifted_target, q, 0.5 * margin, qn, m, std::numeric_limits<double>::infinity());
}

std::vector<ObjectFlow> step_flows(const LocalStep& step) {
  std::vector<ObjectFlow> flows;
  for (int k = 0; k < 3; ++k)
    if (std::abs(step.rotation_flows[k]) > kNegligibleFlow) flows.push_back({3 + k, step.rotation_flows[k]});
  for (int k = 0; k < 3; ++k)
    if (std::abs(step.translation[k]) > kNegligibleFlow) flows.push_back({k, step.translation[k]});
  return flows;
}

Pose apply_flow(const Pose& pose, int coordinate, double amount) {
  Pose out = pose;
  if (coordinate < 3)
    out.p[coordinate] += amount;
  else
    out.R = axis_rotation(coordinate - 3, amount) * pose.R;
  return out;
}

Pose append_flow_poses(const Pose& start, const std::vector<ObjectFlow>& flows, std::vector<Pose>& out,
                       std::vector<int>* flow_end) {
  Pose pose = start;
  if (flow_end) flow_end->clear();
  for (const ObjectFlow& f : flows) {
    const double res = f.coordinate < 3 ? kLengthResolution : kAngleResolution;
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(f.delta) / res)));
    for (int k = 1; k <= n; ++k) out.push_back(apply_flow(pose, f.coordinate, f.delta * k / n));
    pose = out.back();
    if (flow_end) flow_end->push_back(static_cast<int>(out.size()) - 1);
  }
  return pose;
}

}  // namespace strata::detail
