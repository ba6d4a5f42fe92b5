// strata plan: Algorithm 1 end to end. Writes plan.json, trajectory.csv, hand.json, states.png
// and the pictures (viewer.html, snapshots/, fig3.png: app/pictures.hpp) into a directory
// that appears only when everything succeeded.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "cache_folder.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "pictures.hpp"
#include "states_plot.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/point_io.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/plan_io.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata::app {
namespace {

struct PlanOptions {
  std::string object = "egg", hand, axis = "1,1,1", translate = "0,0,0", out = "strata-run", fit = "auto";
  double angle_deg = 360, height = 0, friction = PlanRequest{}.friction,
         dt = PlanRequest{}.dt, time_limit = PlanRequest{}.time_limit;
  std::string cubic_or_quintic = "quintic";
  bool height_given = false;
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

bool is_analytic_spec(const std::string& spec) {
  return spec == "egg" || spec == "peanut" || spec.rfind("sphere", 0) == 0 || spec.rfind("ellipsoid", 0) == 0;
}

void run_plan(const PlanOptions& o) {
  PlanRequest request;
  request.axis = parse_vector(o.axis, "--axis");
  if (request.axis.norm() == 0) throw Error("--axis must not be the zero vector");
  if (!std::isfinite(o.angle_deg)) throw Error("--angle must be a finite number of degrees");
  request.angle = o.angle_deg * std::numbers::pi / 180;
  request.translation = parse_vector(o.translate, "--translate");
  request.friction = o.friction;
  request.dt = o.dt;
  request.time_limit = o.time_limit;
  if (o.cubic_or_quintic == "cubic") request.time_scaling = TimeScaling::cubic;
  else if (o.cubic_or_quintic != "quintic") throw Error("--timing must be 'quintic' or 'cubic'");
  validate_request(request);

  const Hand hand = o.hand.empty() ? default_hand() : load_hand(o.hand);
  std::unique_ptr<Object> object = make_object(o.object, "auto", chart_cache_folder());
  // The planner's own check sees the fitted wrapper only ("has no (u, v) chart"); the mesh knows
  // why it has none and what the user can supply instead.
  if (const auto* mesh = dynamic_cast<const MeshObject*>(object.get()); mesh && !mesh->has_chart())
    throw Error(mesh->no_chart_reason() + " (the planner moves fingers in chart coordinates)");
  if (o.fit == "on" || (o.fit == "auto" && !is_analytic_spec(o.object))) object = fit_to_egg(std::move(object));
  else if (o.fit != "auto" && o.fit != "off") throw Error("--fit must be 'auto', 'on' or 'off'");

  request.lift_height = o.height_given ? o.height : default_lift_height(*object);
  validate_request(request);

  StagedDirectory dir(o.out);  // checked before the work, so a bad --out fails fast
  Plan plan = plan_manipulation(*object, hand, request);
  plan.object_spec = is_analytic_spec(o.object) ? o.object : std::filesystem::absolute(o.object).string();
  const auto t0 = std::chrono::steady_clock::now();
  const Trajectory trajectory = realise(plan, *object, hand, request.dt);
  const double realise_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto write = [&](const char* name, auto&& body) {
    std::ofstream out(dir.path() / name);
    body(out);
    out.close();
    if (!out) throw Error(std::string("cannot write ") + name + " in " + dir.path().string());
  };
  write("plan.json", [&](std::ostream& out) { write_plan_json(out, plan, &trajectory); });
  write("trajectory.csv", [&](std::ostream& out) { write_trajectory_csv(out, trajectory); });
  const std::optional<ChartDomain> chart = object->has_chart() ? std::optional(object->domain()) : std::nullopt;
  draw_states_plot(trajectory, dir.path(), chart ? &*chart : nullptr);
  // The hand as planned, so that the run can be drawn (and re-drawn by strata view) later.
  if (std::error_code ec; !std::filesystem::copy_file(hand.source, dir.path() / "hand.json", ec))
    throw Error("cannot copy the hand file " + hand.source + " into " + dir.path().string());
  if (!o.no_pictures) write_run_pictures(dir.path(), load_run_scene(dir.path(), object.get()));
  const bool fig3 = std::filesystem::exists(dir.path() / "fig3.png");  // only with a relocation
  dir.commit();

  const PlanSummary& s = plan.summary;
  std::printf("strata plan: %s, %s, rotation %.6g deg about [%g %g %g], translation [%g %g %g]\n",
              plan.object_name.c_str(), plan.hand_name.c_str(), o.angle_deg, request.axis.x(), request.axis.y(),
              request.axis.z(), request.translation.x(), request.translation.y(), request.translation.z());
  std::printf("  segments %zu, local steps %d, relocations %d, duration %.3f s\n", plan.segments.size(),
              s.local_steps, s.relocations, s.duration);
  std::printf("  final error: position %.3g, orientation %.3g rad\n", s.final_position_error,
              s.final_orientation_error);
  std::printf("  min Ferrari-Canny epsilon %.4g (mu %.3g), min joint margin %.4g rad, max FK error %.3g\n",
              s.min_epsilon, request.friction, std::min(s.min_joint_margin, trajectory.min_joint_margin),
              trajectory.max_fk_error);
  std::printf("  planning %.1f ms (%ld collision checks, %ld distance queries), realisation at dt %.3g s: %zu samples in %.1f ms\n",
              1e3 * s.planning_time, s.collision_checks, s.distance_queries, request.dt, trajectory.samples.size(),
              1e3 * realise_time);
  std::printf("  wrote %s/plan.json, trajectory.csv, hand.json, states.png%s\n", o.out.c_str(),
              o.no_pictures ? "" : fig3 ? ", fig3.png, snapshots/, viewer.html" : ", snapshots/, viewer.html");
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "plan a reorientation by finger relocation (the paper's Algorithm 1)");
  cmd->add_option("--object", o->object, "egg | sphere[:R] | ellipsoid:A,B,C | peanut | mesh file")->capture_default_str();
  cmd->add_option("--hand", o->hand, "hand model JSON (default: data/hands/default.json)");
  cmd->add_option("--axis", o->axis, "rotation axis X,Y,Z (palm frame)")->capture_default_str();
  cmd->add_option("--angle", o->angle_deg, "rotation angle in degrees")->capture_default_str();
  cmd->add_option("--translate", o->translate, "object translation X,Y,Z")->capture_default_str();
  cmd->add_option("--height", o->height, "lift height h of relocating fingertips (default: 0.2, or 2 % of the object's bounding-box diagonal if more)");
  cmd->add_option("--friction", o->friction, "Coulomb friction coefficient mu (> 0)")->capture_default_str();
  cmd->add_option("--dt", o->dt, "sampling period of trajectory.csv (s)")->capture_default_str();
  cmd->add_option("--timing", o->cubic_or_quintic, "time scaling of every flow: quintic | cubic")->capture_default_str();
  cmd->add_option("--fit", o->fit, "scale the object to the hand: auto (meshes only) | on | off")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit, "seconds the planner may search before it gives up")->capture_default_str();
  cmd->add_flag("--no-pictures", o->no_pictures, "skip viewer.html, snapshots/ and fig3.png (no browser needed)");
  CLI::Option* height = cmd->get_option("--height");
  cmd->callback([o, height] {
    o->height_given = height->count() > 0;
    run_plan(*o);
  });
}

}  // namespace strata::app
