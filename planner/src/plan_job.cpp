// prepare_plan / run_plan / write_plan_files: the body of `strata plan` (app/plan_command.cpp),
// here so that the Python package plans and writes exactly as the command line does.
#include "strata/planner/plan_job.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/plan_io.hpp"
#include "strata/planner/planner.hpp"

namespace strata {
namespace {

// The command line parses its vectors with read_triples, which has the same rule; other callers
// (Python) hand over doubles directly.
void check_vector(const Vec3& v, const char* option) {
  if (v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxCoordinate) return;
  std::ostringstream got;
  got << v.x() << ',' << v.y() << ',' << v.z();
  throw Error(std::string(option) + " expects X,Y,Z (three finite numbers of magnitude at most 1e18), got '" +
              got.str() + "'");
}

}  // namespace

bool is_analytic_spec(const std::string& spec) {
  return spec == "egg" || spec == "peanut" || spec.rfind("sphere", 0) == 0 || spec.rfind("ellipsoid", 0) == 0;
}

PlanSetup prepare_plan(const PlanJob& job) {
  PlanSetup setup;
  PlanRequest& request = setup.request;
  check_vector(job.axis, "--axis");
  if (job.axis.norm() == 0) throw Error("--axis must not be the zero vector");
  request.axis = job.axis;
  if (!std::isfinite(job.angle_deg)) throw Error("--angle must be a finite number of degrees");
  request.angle = job.angle_deg * std::numbers::pi / 180;
  check_vector(job.translation, "--translate");
  request.translation = job.translation;
  request.friction = job.friction;
  request.dt = job.dt;
  request.time_limit = job.time_limit;
  if (job.timing == "cubic") request.time_scaling = TimeScaling::cubic;
  else if (job.timing != "quintic") throw Error("--timing must be 'quintic' or 'cubic'");
  validate_request(request);

  setup.hand = job.hand.empty() ? default_hand() : load_hand(job.hand);
  setup.object = make_object(job.object, job.chart, job.chart_cache);
  // The planner's own check sees the fitted wrapper only ("has no (u, v) chart"); the mesh knows
  // why it has none and what the user can supply instead.
  if (const auto* mesh = dynamic_cast<const MeshObject*>(setup.object.get()); mesh && !mesh->has_chart())
    throw Error(mesh->no_chart_reason() + " (the planner moves fingers in chart coordinates)");
  if (job.fit == "on" || (job.fit == "auto" && !is_analytic_spec(job.object)))
    setup.object = fit_to_egg(std::move(setup.object));
  else if (job.fit != "auto" && job.fit != "off")
    throw Error("--fit must be 'auto', 'on' or 'off'");

  request.lift_height = job.height ? *job.height : default_lift_height(*setup.object);
  validate_request(request);
  setup.object_spec = is_analytic_spec(job.object) ? job.object : std::filesystem::absolute(job.object).string();
  return setup;
}

PlanRun run_plan(PlanSetup setup) {
  PlanRun run;
  run.setup = std::move(setup);
  const PlanSetup& s = run.setup;
  run.plan = plan_manipulation(*s.object, s.hand, s.request);
  run.plan.object_spec = s.object_spec;
  const auto t0 = std::chrono::steady_clock::now();
  run.trajectory = realise(run.plan, *s.object, s.hand, s.request.dt);
  run.realise_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

void write_plan_files(const PlanRun& run, const std::filesystem::path& dir) {
  const auto write = [&](const char* name, auto&& body) {
    std::ofstream out(dir / name);
    body(out);
    out.close();
    if (!out) throw Error(std::string("cannot write ") + name + " in " + dir.string());
  };
  write("plan.json", [&](std::ostream& out) { write_plan_json(out, run.plan, &run.trajectory); });
  write("trajectory.csv", [&](std::ostream& out) { write_trajectory_csv(out, run.trajectory); });
  const Object& object = *run.setup.object;
  const std::optional<ChartDomain> chart = object.has_chart() ? std::optional(object.domain()) : std::nullopt;
  write_states_gnuplot(run.trajectory, dir.string(), "states.png", 10, chart ? &*chart : nullptr);
  // The hand as planned, so that the run can be drawn (and re-drawn by strata view) later.
  const std::string& hand = run.setup.hand.source;
  if (std::error_code ec; !std::filesystem::copy_file(hand, dir / "hand.json", std::filesystem::copy_options::overwrite_existing, ec))
    throw Error("cannot copy the hand file " + hand + " into " + dir.string());
}

}  // namespace strata
