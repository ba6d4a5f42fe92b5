#pragma once
// `strata plan` as one library call, shared by the command line and the Python package so that
// both build the same request, the same (fitted) object and write the same files.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/plan_request.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata {

/// The options of `strata plan`, typed. Error messages name the command-line option
/// ("--axis", "--angle", ...), whatever the caller is.
struct PlanJob {
  std::string object = "egg";          ///< make_object SPEC
  std::string hand;                    ///< hand JSON file, "" for default_hand()
  Vec3 axis = Vec3(1, 1, 1);           ///< rotation axis (palm frame), non-zero
  double angle_deg = 360;              ///< rotation angle in degrees
  Vec3 translation = Vec3::Zero();     ///< object translation
  std::optional<double> height;        ///< lift height h; none: default_lift_height
  double friction = PlanRequest{}.friction;
  double dt = PlanRequest{}.dt;
  double time_limit = PlanRequest{}.time_limit;
  /// Most samples trajectory.csv may hold (about 950 bytes each with four fingers): a plan that
  /// would need more at dt is refused with the dt that fits, before anything is realised.
  double max_samples = 2e6;
  std::string timing = "quintic";      ///< quintic | cubic
  std::string fit = "auto";            ///< auto (meshes only) | on | off
  /// Where a mesh's (u, v) come from (make_object's chart argument); "auto" plans on "auto-atlas":
  /// a texture or radial chart, else the atlas; where the atlas finds no plan (PlanNotFound),
  /// run_plan tries the mesh's disk parameterisation in the time left.
  std::string chart = "auto";
  std::string chart_cache;             ///< make_object's chart cache folder ("" : none)
};

/// A checked job: the request, the hand and the object as the planner will see them.
struct PlanSetup {
  PlanRequest request;
  Hand hand;
  std::unique_ptr<Object> object;  ///< fitted to the egg when the job asks for it
  std::string object_spec;         ///< the SPEC, a mesh file made absolute (plan.json's object_spec)
  double max_samples = PlanJob{}.max_samples;  ///< PlanJob::max_samples
  /// The object on a second chart, for run_plan to try when `object` finds no plan (set for
  /// chart "auto" on a mesh atlas: the disk parameterisation, fitted alike); empty: none.
  std::function<std::unique_ptr<Object>()> fallback_object;
};

/// A planned and realised job.
struct PlanRun {
  PlanSetup setup;
  Plan plan;
  Trajectory trajectory;
  double realise_time = 0;  ///< s, wall clock of realise()
  /// Why the first object found no plan, when the plan is the fallback object's; else empty.
  std::string first_try_failure;
};

/// True for the analytic SPECs (egg, peanut, sphere..., ellipsoid...), false for mesh paths.
bool is_analytic_spec(const std::string& spec);

/// Checks the job, loads the hand and builds the object; throws strata::Error before any planning.
PlanSetup prepare_plan(const PlanJob& job);

/// Plans (plan_manipulation) and realises (realise) a prepared job; if the object finds no plan
/// and the setup has a fallback object, plans on that one within the time left (the run's
/// setup.object is then the fallback, and summary.planning_time counts both attempts). Throws
/// strata::Error for a goal the hand cannot reach (the first object's reason), and for a plan
/// too long to sample at dt in max_samples.
PlanRun run_plan(PlanSetup setup);

/// Writes the run's plan.json, trajectory.csv, hand.json, and states.dat with states.gp (the gnuplot
/// script that draws states.png; `strata plan` runs it, write_states_gnuplot) into the existing
/// directory `dir`. Throws strata::Error if a file cannot be written.
void write_plan_files(const PlanRun& run, const std::filesystem::path& dir);

}  // namespace strata
