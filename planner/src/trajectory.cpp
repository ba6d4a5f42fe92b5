// Step 7: the plan in the real system, sampled every dt.
#include "strata/planner/trajectory.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "strata/geometry/error.hpp"
#include "strata/kinematics/ik.hpp"
#include "strata/planner/palm_flows.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/time_scaling.hpp"

namespace strata {
namespace {

// Reserves n elements and, on Linux, asks for transparent huge pages before the elements are
// constructed (their first touch): a fresh process otherwise takes a page fault per 4 KiB,
// and the trajectory at 1 ms is ~20 MB (in this sandbox ~12 us per fault, most of a cold
// realisation). Only advice: without THP the kernel simply uses small pages.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#ifdef __linux__
  const std::size_t bytes = n * sizeof(T);
  if (bytes < (std::size_t{4} << 20)) return;  // below two huge pages: not worth a system call
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t a = (begin + page - 1) / page * page, b = (begin + bytes) / page * page;
  if (b > a) madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);
#endif
}

}  // namespace

void Trajectory::allocate(std::size_t count, int n) {
  fingers = n;
  const std::size_t nf = static_cast<std::size_t>(std::max(n, 0));
  samples.clear();
  finger_samples.clear();
  reserve_huge(samples, count);
  reserve_huge(finger_samples, count * nf);
  samples.resize(count);
  finger_samples.resize(count * nf);
  for (std::size_t k = 0; k < count; ++k) samples[k].fingers = std::span<FingerSample>(finger_samples.data() + k * nf, nf);
}

Trajectory::Trajectory(const Trajectory& o)
    : fingers(o.fingers),
      chart_count(o.chart_count),
      dt(o.dt),
      samples(o.samples),
      finger_samples(o.finger_samples),
      max_fk_error(o.max_fk_error),
      min_joint_margin(o.min_joint_margin),
      max_joint_step(o.max_joint_step),
      min_contacts(o.min_contacts) {
  // Each view moves to the same offset in the copy's storage (views outside it become empty).
  const FingerSample* base = o.finger_samples.data();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::span<FingerSample> v = o.samples[k].fingers;
    const bool inside = !v.empty() && v.data() >= base && v.data() + v.size() <= base + o.finger_samples.size();
    samples[k].fingers = inside ? std::span<FingerSample>(finger_samples.data() + (v.data() - base), v.size())
                                : std::span<FingerSample>();
  }
}

Trajectory& Trajectory::operator=(const Trajectory& o) {
  if (this != &o) *this = Trajectory(o);
  return *this;
}

namespace {
// Samples at k * dt for k = 0 .. steps, plus the end time when it is not one of them.
struct SampleGrid {
  double steps = 0;
  bool end = false;
  double count() const { return steps + 1 + (end ? 1 : 0); }
};

SampleGrid sample_grid(double duration, double dt) {
  SampleGrid g;
  g.steps = std::floor(duration / dt + 1e-9);
  g.end = duration - g.steps * dt > 1e-12;
  return g;
}
}  // namespace

double trajectory_sample_count(double duration, double dt) { return sample_grid(duration, dt).count(); }

Trajectory realise(const Plan& plan, const Object& object, const Hand& hand, double dt) {
  if (!(dt > 0)) dt = plan.request.dt;
  require(std::isfinite(dt) && dt > 0, "sampling period dt must be a finite number > 0");
  require(hand.size() == plan.fingers, "hand '" + hand.name + "' has " + std::to_string(hand.size()) +
                                           " fingers but the plan was made for " + std::to_string(plan.fingers));
  const int n = plan.fingers;
  const double T = plan.duration();
  Trajectory traj;
  traj.dt = dt;
  const SampleGrid grid = sample_grid(T, dt);
  if (!(grid.steps < 5e7)) {
    std::ostringstream m;
    m << "dt = " << dt << " s gives too many samples for a plan of " << T << " s (at most 5e7)";
    throw Error(m.str());
  }
  std::vector<double> times(static_cast<std::size_t>(grid.count()));
  for (std::size_t k = 0; k < times.size(); ++k) times[k] = static_cast<double>(k) * dt;
  if (grid.end) times.back() = T;  // the end pose is always sampled
  traj.allocate(times.size(), n);  // one contiguous block for every sample's fingers

  traj.chart_count = plan.chart_count;
  std::vector<ChartDomain> domains;
  for (int c = 0; c < object.chart_count(); ++c) domains.push_back(object.chart_domain(c));
  const SpaceChart space(object);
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
    const Segment* seg = plan.segments.empty() ? nullptr : &plan.segments[s];
    std::vector<JointVec> q = seg ? seg->q0 : plan.initial_joints;
    const Eigen::VectorXd& x0 = seg ? seg->x0 : plan.initial_state;
    const std::vector<int>& charts = seg ? seg->charts : plan.initial_charts;
    const Mat3& R0 = seg ? seg->R0 : plan.initial_rotation;
    const int coordinate = seg ? seg->coordinate : -1;
    // The finger whose u, v or z this segment moves (-1: an object flow or an empty plan).
    const int moving = coordinate >= StateLayout::kPoseDim ? StateLayout::finger_of_index(coordinate) : -1;
    const bool object_moves = coordinate >= 0 && coordinate < 6;
    // A contact finger's tip is a fixed material point of the object for the whole segment.
    std::vector<Vec3> material(static_cast<std::size_t>(n));
    // While the object is still, a finger that does not move has the same target at every
    // sample, hence (branch closest to its own previous solution) the same joints: its first
    // sample is solved, the others copy it (bit-identical to solving again).
    std::vector<FingerSample> still(static_cast<std::size_t>(n));
    const double T = seg ? seg->t1 - seg->t0 : 0;
    for (std::size_t k = first[s]; k < first[s + 1]; ++k) {
      const bool first_sample = k == first[s];
      TrajectorySample& out = traj.samples[k];
      out.t = times[k];
      // The plan's state at t (as evaluate_segment, without allocating).
      double value = 0, progress = 0;
      if (seg) {
        const ScalingValue sv = time_scaling(plan.request.time_scaling, T > 0 ? (times[k] - seg->t0) / T : 1.0);
        value = seg->start + seg->delta * sv.s;
        progress = sv.s;
      }
      out.p = x0.head<3>();
      if (coordinate >= 0 && coordinate < 3) out.p[coordinate] = value;
      out.phi = x0.segment<3>(3);
      if (coordinate >= 3 && coordinate < 6) out.phi[coordinate - 3] = value;
      out.R = R0;
      if (object_moves && coordinate >= 3)  // palm-frame angular velocity: left multiplication
        out.R = axis_rotation(coordinate - 3, seg->delta * progress) * R0;
      int in_contact = 0;
      for (int i = 0; i < n; ++i) {
        const std::size_t fi = static_cast<std::size_t>(i);
        const Finger& f = hand.fingers[fi];
        FingerSample& fs = out.fingers[fi];
        const bool is_moving = i == moving;
        if (!is_moving && !object_moves && !first_sample) {
          fs = still[fi];
          in_contact += fs.contact ? 1 : 0;
          continue;
        }
        fs.u = x0[finger_coordinate(i, 0)];
        fs.v = x0[finger_coordinate(i, 1)];
        fs.z = x0[finger_coordinate(i, 2)];
        fs.chart = fi < charts.size() ? charts[fi] : 0;
        if (is_moving) {
          const int which = StateLayout::which_of_index(coordinate);
          (which == 0 ? fs.u : which == 1 ? fs.v : fs.z) = value;
        }
        fs.contact = fs.z == 0;
        in_contact += fs.contact ? 1 : 0;
        Vec3 x_obj;
        if (!is_moving && !first_sample) {
          x_obj = material[fi];
        } else if (fs.chart == kSpaceChart) {
          x_obj = space.point(Vec3(fs.u, fs.v, fs.z));  // the fingertip centre itself
        } else {
          if (fs.chart < 0 || fs.chart >= static_cast<int>(domains.size())) check_chart_id(object, fs.chart);
          const SurfaceCoords c = normalize_coords(domains[static_cast<std::size_t>(fs.chart)],
                                                   {fs.u, fs.v, fs.z + f.tip_radius, fs.chart});
          x_obj = object.lift(c, ProjectionMode::smooth).point;
          if (!is_moving) material[fi] = x_obj;
        }
        fs.tip = out.p + out.R * x_obj;
        // = select_branch(ik_branches(...)), without building the branches it would discard.
        const std::optional<IkSolution> best = closest_branch(f, fs.tip, q[fi]);
        if (!best)
          throw Error("realisation: finger " + std::to_string(i + 1) + " cannot reach its target at t = " +
                      std::to_string(times[k]) + " (reach error " +
                      std::to_string(ik_branches(f, fs.tip, q[fi][0]).reach_error) + ")");
        const IkSolution& sol = *best;
        if (k > first[s] || s > 0) st.jump = std::max(st.jump, (sol.q - q[fi]).cwiseAbs().maxCoeff());
        fs.q = sol.q;
        q[fi] = sol.q;
        st.margin = std::min(st.margin, sol.margin);
        st.fk = std::max(st.fk, (fingertip(f, sol.q) - fs.tip).norm());
        if (!is_moving && !object_moves) still[fi] = fs;
      }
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
