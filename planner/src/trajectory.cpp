// Step 7: the plan in the real system, sampled every dt.
#include "strata/planner/trajectory.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "strata/geometry/error.hpp"
#include "strata/kinematics/ik.hpp"

namespace strata {

Trajectory realise(const Plan& plan, const Object& object, const Hand& hand, double dt) {
  if (!(dt > 0)) dt = plan.request.dt;
  require(std::isfinite(dt) && dt > 0, "sampling period dt must be a finite number > 0");
  require(hand.size() == plan.fingers, "hand '" + hand.name + "' has " + std::to_string(hand.size()) +
                                           " fingers but the plan was made for " + std::to_string(plan.fingers));
  const int n = plan.fingers;
  const double T = plan.duration();
  Trajectory traj;
  traj.fingers = n;
  traj.dt = dt;
  const double steps = std::floor(T / dt + 1e-9);
  require(steps < 5e7, "dt = " + std::to_string(dt) + " gives too many samples for a plan of " + std::to_string(T) + " s");
  const std::size_t count = static_cast<std::size_t>(steps) + 1;
  std::vector<double> times(count);
  for (std::size_t k = 0; k < count; ++k) times[k] = static_cast<double>(k) * dt;
  if (T - times.back() > 1e-12) times.push_back(T);  // the end pose is always sampled
  traj.samples.resize(times.size());

  const ChartDomain domain = object.domain();
  const std::size_t nseg = std::max<std::size_t>(1, plan.segments.size());
  // First sample of each segment (samples at a switch time belong to the segment that starts there).
  std::vector<std::size_t> first(nseg + 1, times.size());
  first[0] = 0;
  for (std::size_t s = 1; s < plan.segments.size(); ++s)
    first[s] = static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), plan.segments[s].t0) - times.begin());
  first[nseg] = times.size();

  struct Stats {
    double fk = 0, margin = std::numeric_limits<double>::infinity(), jump = 0;
    int contacts = 1 << 30;
  };
  std::vector<Stats> stats(nseg);

  tbb::parallel_for(std::size_t{0}, nseg, [&](std::size_t s) {
    Stats& st = stats[s];
    std::vector<JointVec> q = plan.segments.empty() ? plan.initial_joints : plan.segments[s].q0;
    // A contact finger's tip is a fixed material point of the object for the whole segment.
    std::vector<Vec3> material(static_cast<std::size_t>(n));
    bool material_ready = false;
    for (std::size_t k = first[s]; k < first[s + 1]; ++k) {
      const PlanState ps = plan.segments.empty() ? evaluate(plan, times[k]) : evaluate_segment(plan, static_cast<int>(s), times[k]);
      TrajectorySample& out = traj.samples[k];
      out.t = times[k];
      out.p = ps.x.head<3>();
      out.phi = ps.x.segment<3>(3);
      out.R = ps.R;
      out.fingers.resize(static_cast<std::size_t>(n));
      int in_contact = 0;
      for (int i = 0; i < n; ++i) {
        const std::size_t fi = static_cast<std::size_t>(i);
        const Finger& f = hand.fingers[fi];
        FingerSample& fs = out.fingers[fi];
        fs.u = ps.x[finger_coordinate(i, 0)];
        fs.v = ps.x[finger_coordinate(i, 1)];
        fs.z = ps.x[finger_coordinate(i, 2)];
        fs.contact = fs.z == 0;
        in_contact += fs.contact ? 1 : 0;
        Vec3 x_obj;
        const bool moving = !plan.segments.empty() && plan.segments[s].coordinate >= 6 &&
                            (plan.segments[s].coordinate - 6) / 3 == i;
        if (!moving && material_ready) {
          x_obj = material[fi];
        } else {
          const SurfaceCoords c = normalize_coords(domain, {fs.u, fs.v, fs.z + f.tip_radius});
          x_obj = object.lift(c, ProjectionMode::smooth).point;
          if (!moving) material[fi] = x_obj;
        }
        fs.tip = out.p + out.R * x_obj;
        const IkBranches br = ik_branches(f, fs.tip, q[fi][0]);
        const int b = select_branch(br, q[fi]);
        if (b < 0)
          throw Error("realisation: finger " + std::to_string(i + 1) + " cannot reach its target at t = " +
                      std::to_string(times[k]) + " (reach error " + std::to_string(br.reach_error) + ")");
        const IkSolution& sol = br.solutions[static_cast<std::size_t>(b)];
        if (k > first[s] || s > 0) st.jump = std::max(st.jump, (sol.q - q[fi]).cwiseAbs().maxCoeff());
        fs.q = sol.q;
        q[fi] = sol.q;
        st.margin = std::min(st.margin, sol.margin);
        st.fk = std::max(st.fk, (fingertip(f, sol.q) - fs.tip).norm());
      }
      material_ready = true;
      st.contacts = std::min(st.contacts, in_contact);
    }
  });
  traj.min_joint_margin = std::numeric_limits<double>::infinity();
  traj.min_contacts = n;
  for (const Stats& st : stats) {
    traj.max_fk_error = std::max(traj.max_fk_error, st.fk);
    traj.min_joint_margin = std::min(traj.min_joint_margin, st.margin);
    traj.max_joint_step = std::max(traj.max_joint_step, st.jump);
    traj.min_contacts = std::min(traj.min_contacts, st.contacts);
  }
  return traj;
}

}  // namespace strata
