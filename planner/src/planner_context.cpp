#include "planner_context.hpp"

#include <algorithm>
#include <cmath>

#include "strata/geometry/error.hpp"
#include "strata/planner/grasp_quality.hpp"

namespace strata::detail {

PlannerContext::PlannerContext(const Object& o, const Hand& h, const PlanRequest& r)
    : object(o), hand(h), request(r), fingers(h.size()) {
  domain = o.domain();
  const Box3 b = o.bounds();
  torque_scale = 0.5 * (b.hi - b.lo).maxCoeff();
  require(std::isfinite(torque_scale) && torque_scale > 0, "object '" + o.name() + "' has empty bounds");
  chart_span = std::max(domain.u_max - domain.u_min, domain.v_max - domain.v_min);
  // Candidate contacts: a cell-centred grid over the chart (the poles, where v is undefined,
  // are left out). Points the chart cannot lift (outside a mesh's parameterised region) are skipped.
  const int nu = 24, nv = domain.v_periodic ? 48 : 24;
  grid.reserve(static_cast<std::size_t>(nu * nv));
  for (int a = 0; a < nu; ++a)
    for (int c = 0; c < nv; ++c) {
      const Vec2 uv(domain.u_min + (a + 0.5) / nu * (domain.u_max - domain.u_min),
                    domain.v_min + (c + 0.5) / nv * (domain.v_max - domain.v_min));
      try {
        grid.push_back(surface(uv));
      } catch (const Error&) {
      }
    }
}

SurfaceSample PlannerContext::surface(const Vec2& uv) const {
  const SurfaceCoords c = normalize_coords(domain, {uv.x(), uv.y(), 0.0});
  const Lifted l = object.lift(c, ProjectionMode::smooth);
  require(l.point.allFinite() && l.normal.allFinite(), "object '" + object.name() + "' lifted a non-finite point");
  return {uv, l.point, l.normal};
}

Vec3 PlannerContext::tip(int finger, const Vec2& uv, double z) const {
  const SurfaceCoords c =
      normalize_coords(domain, {uv.x(), uv.y(), z + hand.fingers[static_cast<std::size_t>(finger)].tip_radius});
  return object.lift(c, ProjectionMode::smooth).point;
}

double PlannerContext::epsilon(const std::vector<SurfaceSample>& contacts, int edges) const {
  // A contact is fully determined by its (u, v) (the same (u, v) always lifts to the same
  // point and normal), so the key is exact; the order of the contacts is part of it.
  std::vector<double> key;
  key.reserve(1 + 2 * contacts.size());
  key.push_back(edges);
  for (const auto& s : contacts) key.push_back(s.uv.x()), key.push_back(s.uv.y());
  {
    const std::lock_guard<std::mutex> lock(epsilon_mutex_);
    const auto it = epsilon_cache_.find(key);
    if (it != epsilon_cache_.end()) return it->second;
  }
  std::vector<GraspContact> g;
  g.reserve(contacts.size());
  for (const auto& s : contacts) g.push_back({s.point, s.normal});
  GraspQualityOptions opt;
  opt.friction = request.friction;
  opt.cone_edges = edges;
  opt.torque_scale = torque_scale;
  const double e = ferrari_canny_epsilon(g, Vec3::Zero(), opt);
  const std::lock_guard<std::mutex> lock(epsilon_mutex_);
  epsilon_cache_.emplace(std::move(key), e);
  return e;
}

double PlannerContext::min_hold_epsilon(const std::vector<SurfaceSample>& contacts, int keep, int edges) const {
  double e = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (static_cast<int>(j) == keep) continue;
    std::vector<SurfaceSample> rest;
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (k != j) rest.push_back(contacts[k]);
    e = std::min(e, epsilon(rest, edges));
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

bool ik_step(const Finger& finger, const Vec3& target, const JointVec& q_prev, double margin, JointVec& q_out,
             double& margin_out, double max_jump) {
  const IkBranches b = ik_branches(finger, target, q_prev[0]);
  const int k = select_branch(b, q_prev);
  if (k < 0) return false;
  const IkSolution& s = b.solutions[static_cast<std::size_t>(k)];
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
