// prepare_plan / run_plan / write_plan_files: the body of `strata plan` (app/plan_command.cpp),
// here so that the Python package plans and writes exactly as the command line does.
#include "strata/planner/plan_job.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <numbers>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/plan_io.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/trajectory.hpp"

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

// x rounded up to three significant digits (a --dt to suggest that surely fits).
double round_up(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::ceil(x / unit) * unit;
}

// plan_manipulation on setup.object; where it finds no plan, on setup.fallback_object within
// what is left of the time limit once that object is built (it then becomes setup.object, and
// `failure` gets the first reason). Failures report the first object's reason; a second try
// that finds no plan is PlanNotFound, one stopped by the time limit or budget a plain Error.
Plan plan_with_fallback(PlanSetup& setup, std::string& failure) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  try {
    return plan_manipulation(*setup.object, setup.hand, setup.request);
  } catch (const PlanNotFound& first) {
    if (!setup.fallback_object) throw;
    const std::exception_ptr first_ptr = std::current_exception();
    setup.object.reset();  // not needed any more: free a large mesh before building the other
    std::unique_ptr<Object> other;
    try {
      other = setup.fallback_object();
    } catch (const Error&) {  // no disk parameterisation (the mesh is not a disk after one cut)
      std::rethrow_exception(first_ptr);
    }
    PlanRequest request = setup.request;
    request.time_limit -= seconds_since_start();
    if (!(request.time_limit > 0)) std::rethrow_exception(first_ptr);
    Plan plan;
    const std::string tried = std::string(first.what()) + "; on the mesh's disk parameterisation (--chart parameterization), ";
    try {
      plan = plan_manipulation(*other, setup.hand, request);
    } catch (const PlanNotFound&) {
      throw PlanNotFound(tried + "tried second, no plan was found either");
    } catch (const Error& e) {
      std::ostringstream m;
      m.precision(3);
      m << tried << "tried second in the " << request.time_limit << " s left of the time limit, the search stopped: " << e.what();
      throw Error(m.str());
    }
    plan.summary.planning_time = seconds_since_start();  // both tries and the second object's build
    setup.object = std::move(other);
    failure = first.what();
    return plan;
  }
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
  if (!(job.max_samples >= 3)) throw Error("--max-samples must be a number >= 3");
  setup.max_samples = job.max_samples;
  if (job.timing == "cubic") request.time_scaling = TimeScaling::cubic;
  else if (job.timing != "quintic") throw Error("--timing must be 'quintic' or 'cubic'");
  validate_request(request);

  setup.hand = job.hand.empty() ? default_hand() : load_hand(job.hand);
  // auto: a mesh's texture or radial chart, else its atlas, not a disk parameterisation (whose
  // squeezed legs leave most relocations infeasible: docs/planner.md, "Atlases").
  if (job.fit != "auto" && job.fit != "on" && job.fit != "off") throw Error("--fit must be 'auto', 'on' or 'off'");
  const bool fit = job.fit == "on" || (job.fit == "auto" && !is_analytic_spec(job.object));
  setup.object = make_object(job.object, job.chart == "auto" ? "auto-atlas" : job.chart, job.chart_cache);
  // The planner's own check sees the fitted wrapper only ("has no (u, v) chart"); the mesh knows
  // why it has none and what the user can supply instead.
  if (const auto* mesh = dynamic_cast<const MeshObject*>(setup.object.get())) {
    if (!mesh->has_chart()) throw Error(mesh->no_chart_reason() + " (the planner moves fingers in chart coordinates)");
    // Some meshes plan on their disk parameterisation and not on their atlas (bull at 90 deg:
    // docs/planner.md, "Atlases"), so "auto" keeps it as a second try.
    if (mesh->atlas() && job.chart == "auto")
      setup.fallback_object = [path = std::filesystem::absolute(job.object).string(), cache = job.chart_cache, fit] {
        std::unique_ptr<Object> object = make_object(path, "parameterization", cache);
        return fit ? fit_to_egg(std::move(object)) : std::move(object);
      };
  }
  if (fit) setup.object = fit_to_egg(std::move(setup.object));

  request.lift_height = job.height ? *job.height : default_lift_height(*setup.object);
  validate_request(request);
  setup.object_spec = is_analytic_spec(job.object) ? job.object : std::filesystem::absolute(job.object).string();
  return setup;
}

PlanRun run_plan(PlanSetup setup) {
  PlanRun run;
  run.setup = std::move(setup);
  const PlanSetup& s = run.setup;
  run.plan = plan_with_fallback(run.setup, run.first_try_failure);
  run.plan.object_spec = s.object_spec;
  // A long plan on a squeezed chart sampled at 1 ms used to fill gigabytes of memory and disk.
  const double duration = run.plan.duration();
  if (const double samples = trajectory_sample_count(duration, s.request.dt); samples > s.max_samples) {
    // Counts as integers where they are exact (a huge one as a double, never an overflowing cast).
    auto whole = [](double x) {
      std::ostringstream t;
      t.precision(3);
      if (x < 1e15) t << static_cast<long long>(x);
      else t << x;
      return t.str();
    };
    const double bytes = 950 * samples;  // a trajectory.csv row with four fingers
    std::ostringstream m;
    m.precision(3);
    m << "the plan lasts " << duration << " s: trajectory.csv at dt " << s.request.dt << " s would hold "
      << whole(samples) << " samples (about " << (bytes >= 1e9 ? bytes * 1e-9 : bytes * 1e-6)
      << (bytes >= 1e9 ? " GB" : " MB") << "), more than --max-samples " << whole(s.max_samples)
      << "; pass --dt " << round_up(duration / (s.max_samples - 2)) << " or more, or a larger --max-samples";
    if (!run.first_try_failure.empty())  // the user asked for neither this chart nor its long plan
      throw Error("the atlas found no plan (" + run.first_try_failure + "), and the plan on the disk parameterisation is too long: " + m.str());
    throw Error(m.str());
  }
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
