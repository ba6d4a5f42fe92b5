// strata plan: Algorithm 1 end to end. Writes plan.json, trajectory.csv, hand.json, states.png
// and the pictures (viewer.html, snapshots/, fig3.png: app/pictures.hpp) into a directory
// that appears only when everything succeeded.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cache_folder.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "pictures.hpp"
#include "states_plot.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/point_io.hpp"
#include "strata/planner/plan_job.hpp"

namespace strata::app {
namespace {

struct PlanOptions {
  std::string axis = "1,1,1", translate = "0,0,0", out = "strata-run";
  double height = 0;
  PlanJob job;
  bool no_pictures = false;
};

// "X,Y,Z" -> vector, with the option's name in the message.
Vec3 parse_vector(const std::string& text, const std::string& option) {
  std::istringstream in(text);
  std::vector<Vec3> rows;
  try {
    rows = read_triples(in, option);
  } catch (const Error& e) {
    throw Error(option + " expects X,Y,Z (three finite numbers of magnitude at most 1e18), got '" + text + "'");
  }
  if (rows.size() != 1) throw Error(option + " expects X,Y,Z (three finite numbers of magnitude at most 1e18), got '" + text + "'");
  return rows.front();
}

void run_plan_command(PlanOptions o) {
  o.job.axis = parse_vector(o.axis, "--axis");
  o.job.translation = parse_vector(o.translate, "--translate");
  o.job.chart_cache = chart_cache_folder();
  PlanSetup setup = prepare_plan(o.job);
  StagedDirectory dir(o.out);  // checked before the work, so a bad --out fails fast
  const PlanRun run = run_plan(std::move(setup));
  write_plan_files(run, dir.path());
  draw_states_plot(dir.path());
  if (!o.no_pictures) write_run_pictures(dir.path(), load_run_scene(dir.path(), run.setup.object.get()));
  const bool fig3 = std::filesystem::exists(dir.path() / "fig3.png");  // only with a relocation
  dir.commit();

  const Plan& plan = run.plan;
  const PlanRequest& request = run.setup.request;
  const Trajectory& trajectory = run.trajectory;
  const PlanSummary& s = plan.summary;
  std::printf("strata plan: %s, %s, rotation %.6g deg about [%g %g %g], translation [%g %g %g]\n",
              plan.object_name.c_str(), plan.hand_name.c_str(), o.job.angle_deg, request.axis.x(), request.axis.y(),
              request.axis.z(), request.translation.x(), request.translation.y(), request.translation.z());
  if (!run.first_try_failure.empty())
    std::printf("  planned on the disk parameterisation: on the atlas, %s\n", run.first_try_failure.c_str());
  std::printf("  segments %zu, local steps %d, relocations %d, duration %.3f s\n", plan.segments.size(),
              s.local_steps, s.relocations, s.duration);
  std::printf("  final error: position %.3g, orientation %.3g rad\n", s.final_position_error,
              s.final_orientation_error);
  std::printf("  min Ferrari-Canny epsilon %.4g (mu %.3g), min joint margin %.4g rad, max FK error %.3g\n",
              s.min_epsilon, request.friction, std::min(s.min_joint_margin, trajectory.min_joint_margin),
              trajectory.max_fk_error);
  std::printf("  planning %.1f ms (%ld collision checks, %ld distance queries), realisation at dt %.3g s: %zu samples in %.1f ms\n",
              1e3 * s.planning_time, s.collision_checks, s.distance_queries, request.dt, trajectory.samples.size(),
              1e3 * run.realise_time);
  std::printf("  wrote %s/plan.json, trajectory.csv, hand.json, states.png%s\n", o.out.c_str(),
              o.no_pictures ? "" : fig3 ? ", fig3.png, snapshots/, viewer.html" : ", snapshots/, viewer.html");
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "plan a reorientation by finger relocation (the paper's Algorithm 1)");
  cmd->add_option("--object", o->job.object, "egg | sphere[:R] | ellipsoid:A,B,C | peanut | mesh file")->capture_default_str();
  cmd->add_option("--hand", o->job.hand, "hand model JSON (default: data/hands/default.json)");
  cmd->add_option("--axis", o->axis, "rotation axis X,Y,Z (palm frame)")->capture_default_str();
  cmd->add_option("--angle", o->job.angle_deg, "rotation angle in degrees")->capture_default_str();
  cmd->add_option("--translate", o->translate, "object translation X,Y,Z")->capture_default_str();
  cmd->add_option("--height", o->height, "lift height h of relocating fingertips (default: 0.2, or 2 % of the object's bounding-box diagonal if more)");
  cmd->add_option("--friction", o->job.friction, "Coulomb friction coefficient mu (> 0)")->capture_default_str();
  cmd->add_option("--dt", o->job.dt, "sampling period of trajectory.csv (s)")->capture_default_str();
  cmd->add_option("--timing", o->job.timing, "time scaling of every flow: quintic | cubic")->capture_default_str();
  cmd->add_option("--fit", o->job.fit, "scale the object to the hand: auto (meshes only) | on | off")->capture_default_str();
  cmd->add_option("--chart", o->job.chart,
                  "where a mesh's (u, v) come from: auto (texture, radial, else an atlas, then the disk parameterization if the atlas finds no plan) | texture | radial | spherical | "
                  "parameterization | atlas")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--time-limit", o->job.time_limit, "seconds the planner may search before it gives up")->capture_default_str();
  cmd->add_option("--max-samples", o->job.max_samples, "most samples trajectory.csv may hold (a longer plan is refused with the --dt that fits)")
      ->capture_default_str();
  cmd->add_flag("--no-pictures", o->no_pictures, "skip viewer.html, snapshots/ and fig3.png (no browser needed)");
  CLI::Option* height = cmd->get_option("--height");
  cmd->callback([o, height] {
    if (height->count() > 0) o->job.height = o->height;
    run_plan_command(*o);
  });
}

}  // namespace strata::app
