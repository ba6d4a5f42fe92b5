#pragma once
// Realisation (Algorithm 1, step 7): the plan sampled every dt in the real system.
// Contact fingertips sit on the object's material point p_o + R_o c(u_i, v_i) (no sliding,
// no rolling), free fingertips at p_o + R_o lift(u_i, v_i, z_i) (smooth mode; in the space chart
// at p_o + R_o (o + (u_i, v_i, z_i)), space_chart.hpp), and the
// joints come from the closed-form IK with branch continuity.
#include <span>
#include <vector>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/plan.hpp"

namespace strata {

struct FingerSample {
  double u = 0, v = 0, z = 0;
  int chart = 0;                 ///< the chart (u, v) refer to (Segment::charts)
  bool contact = true;
  Vec3 tip = Vec3::Zero();       ///< fingertip target (palm frame) the IK solved for
  JointVec q = JointVec::Zero(); ///< joint angles
};

struct TrajectorySample {
  double t = 0;
  Vec3 p = Vec3::Zero();    ///< object position
  Vec3 phi = Vec3::Zero();  ///< integrated angular velocity (phi_x, phi_y, phi_z)
  Mat3 R = Mat3::Identity();///< object orientation
  /// The sample's fingers (finger i at [i]): a view into its Trajectory's `finger_samples`,
  /// valid while that Trajectory lives (copies of a Trajectory view their own storage).
  std::span<FingerSample> fingers;
};

/// The realised plan. All samples' fingers live in one contiguous array (`finger_samples`,
/// sample-major) rather than one heap vector per sample: 43 k samples at 1 ms would otherwise
/// be 43 k allocations, and their first-touch page faults dominate a fresh process.
struct Trajectory {
  int fingers = 0;
  /// The object's charts (Plan::chart_count): with more than one, trajectory.csv has chart columns.
  int chart_count = 1;
  double dt = 0;
  std::vector<TrajectorySample> samples;  ///< t = 0, dt, 2 dt, ..., and the end time last
  std::vector<FingerSample> finger_samples;  ///< samples.size() x fingers; samples[k].fingers views row k
  double max_fk_error = 0;      ///< max |FK(q) - tip| over all samples and fingers
  double min_joint_margin = 0;  ///< min joint margin (rad) over all samples and fingers
  double max_joint_step = 0;    ///< max |q(t + dt) - q(t)|_inf (rad): branch continuity
  int min_contacts = 0;         ///< fewest fingers in contact at any sample

  Trajectory() = default;
  /// Copies re-point every sample's `fingers` at the copy's own `finger_samples`.
  Trajectory(const Trajectory& other);
  Trajectory& operator=(const Trajectory& other);
  /// Moves keep the views valid (the storage moves with them).
  Trajectory(Trajectory&&) noexcept = default;
  Trajectory& operator=(Trajectory&&) noexcept = default;

  /// Allocates `count` samples of `n` fingers each (default values) and binds the views.
  void allocate(std::size_t count, int n);
};

/// How many samples realise() takes of a plan lasting `duration` at dt: t = 0, dt, 2 dt, ...
/// up to the duration, and the end itself if it is not on that grid (a double: it may be huge).
double trajectory_sample_count(double duration, double dt);

/// Samples the plan every dt (dt <= 0: the request's dt) and solves the IK at each sample.
/// Segments are realised in parallel from their stored start joints. Throws strata::Error
/// if a target leaves the fingers' reach (a planner bug: the plan was checked).
Trajectory realise(const Plan& plan, const Object& object, const Hand& hand, double dt = 0);

}  // namespace strata
