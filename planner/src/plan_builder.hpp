#pragma once
// Internal to the planner: the plan builder (Algorithm 1 step 5), which appends one flow along
// one coordinate at a time, checks it against its stratum (steps 2-3) and keeps the state.
#include <cstdint>
#include <map>
#include <vector>

#include "planner_context.hpp"
#include "strata/fictitious/fictitious_system.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/time_scaling.hpp"

namespace strata::detail {

// Builds the plan's segments while keeping the current state, pose and joints.
class PlanBuilder {
 public:
  PlanBuilder(Plan& plan, const PlannerContext& ctx) : plan_(plan), ctx_(ctx), fsys_(ctx.fingers) {}

  Eigen::VectorXd x;
  std::vector<int> charts;  ///< chart of each finger's (u, v) (Segment::charts)
  Mat3 R = Mat3::Identity();
  std::vector<JointVec> q;
  double t = 0;

  Pose pose() const { return {x.head<3>(), R}; }

  /// The plan so far and the builder's state, to come back to (the gait search, planner.cpp).
  struct Snapshot {
    std::size_t segments = 0, relocations = 0;
    Eigen::VectorXd x;
    std::vector<int> charts;
    Mat3 R = Mat3::Identity();
    std::vector<JointVec> q;
    double t = 0;
  };
  Snapshot snapshot() const { return {plan_.segments.size(), plan_.relocations.size(), x, charts, R, q, t}; }
  /// Drops what was added after `s` and returns to its state. Only back in time: the segments
  /// of a later state are gone (resizing up would add empty ones).
  void restore(const Snapshot& s) {
    require(s.segments <= plan_.segments.size() && s.relocations <= plan_.relocations.size(),
            "internal error: the planner restored a state later than its plan");
    plan_.segments.resize(s.segments);
    plan_.relocations.resize(s.relocations);
    x = s.x;
    charts = s.charts;
    R = s.R;
    q = s.q;
    t = s.t;
  }

  // Appends a flow of `coordinate` by delta; q_end are the joints at its end.
  // min_duration: a floor on the flow's duration (chart flows over a stretched chart).
  void add(int coordinate, double delta, const std::vector<int>& contacts, int step, int relocation,
           const std::vector<JointVec>& q_end, double min_duration = 0) {
    if (delta == 0) return;
    check_stratum(coordinate, contacts);
    Segment s;
    s.t0 = t;
    s.t1 = t + std::max(duration(coordinate, delta), min_duration);
    s.coordinate = coordinate;
    s.start = x[coordinate];
    s.delta = delta;
    s.contacts = contacts;
    s.step = step;
    s.relocation = relocation;
    s.x0 = x;
    s.charts = charts;
    s.R0 = R;
    s.q0 = q;
    plan_.segments.push_back(std::move(s));
    x[coordinate] += delta;
    if (coordinate >= 3 && coordinate < 6) R = axis_rotation(coordinate - 3, delta) * R;  // palm-frame ω
    q = q_end;
    t = plan_.segments.back().t1;
  }

  /// Relabels finger i's (u, v) into chart `chart` (the same surface point: Object::convert);
  /// not a flow, so it takes no time. Only a finger about to be relocated is relabelled.
  void relabel(int finger, const Vec2& uv, int chart) {
    x[finger_coordinate(finger, 0)] = uv.x();
    x[finger_coordinate(finger, 1)] = uv.y();
    charts[static_cast<std::size_t>(finger)] = chart;
  }
  /// Relabels lifted finger i into `chart` with all three coordinates (into or out of the space
  /// chart, space_chart.hpp: the same fingertip position, so again no flow and no time).
  void relabel(int finger, const Vec3& uvz, int chart) {
    relabel(finger, Vec2(uvz.x(), uvz.y()), chart);
    x[finger_coordinate(finger, 2)] = uvz.z();
  }

 private:
  double duration(int coordinate, double delta) const {
    const PlanRequest& r = ctx_.request;
    double speed = r.linear_speed;
    if (coordinate >= 3 && coordinate < 6) speed = r.angular_speed;
    // u and v move at the chart speed, except in the space chart, where all three are lengths.
    if (coordinate >= StateLayout::kPoseDim && StateLayout::which_of_index(coordinate) != 2 &&
        charts[static_cast<std::size_t>(StateLayout::finger_of_index(coordinate))] != kSpaceChart)
      speed = r.chart_speed;
    return std::max(r.min_segment_duration, peak_rate(r.time_scaling) * std::abs(delta) / speed);
  }

  // Steps 2-3: every flow must be an input of the stratum it runs in (Σ_f, Definition 7):
  // p, phi anywhere; u_i, v_i, z_i only while finger i is free.
  void check_stratum(int coordinate, const std::vector<int>& contacts) {
    std::uint64_t mask = 0;
    for (int c : contacts) mask |= std::uint64_t{1} << c;
    auto it = inputs_.find(mask);
    if (it == inputs_.end()) {
      const StratumSystem sys = fsys_.stratum_system(Stratum(ctx_.fingers, mask));
      it = inputs_.emplace(mask, sys.coordinates).first;
    }
    if (std::find(it->second.begin(), it->second.end(), coordinate) == it->second.end())
      throw Error("internal planner error: flow of coordinate " + std::to_string(coordinate) +
                  " is not an input of its stratum");
  }

  Plan& plan_;
  const PlannerContext& ctx_;
  FictitiousSystem fsys_;
  std::map<std::uint64_t, std::vector<int>> inputs_;
};

/// The fingers 0..n-1 without `skip` (-1: all of them).
inline std::vector<int> all_but(int n, int skip) {
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (i != skip) out.push_back(i);
  return out;
}

}  // namespace strata::detail
