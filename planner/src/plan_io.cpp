// plan.json, trajectory.csv and the data and gnuplot script of the Fig. 4 plot.
#include "strata/planner/plan_io.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>
#include <ostream>

#include "strata/geometry/error.hpp"
#include "strata/planner/space_chart.hpp"
#include "strata/planner/palm_flows.hpp"

namespace strata {
namespace {

using nlohmann::json;

json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

// JSON has no infinity: an absent quantity (no relocation, no sample) is written as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// %.17g: reads back to the same double.
void put(std::string& line, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  line.append(buf, r.ptr);
}

// A chart coordinate spanning pi or 2 pi is an angle (the analytic surfaces' latitude and
// longitude); mesh charts are on [0, 1] and have no unit.
std::string chart_unit(double lo, double hi) {
  const double span = hi - lo;
  if (std::abs(span - std::numbers::pi) < 1e-9 || std::abs(span - 2 * std::numbers::pi) < 1e-9) return "[rad]";
  char buf[64];
  std::snprintf(buf, sizeof buf, "[chart:%g..%g]", lo, hi);  // no blank: gnuplot's word() splits on them
  return buf;
}

}  // namespace

void write_plan_json(std::ostream& out, const Plan& plan, const Trajectory* trajectory) {
  const PlanRequest& r = plan.request;
  json inputs = {
      {"object", plan.object_name},
      {"object_spec", plan.object_spec},
      {"fit", {{"scale", plan.fit_scale}, {"center", vec(plan.fit_center)}}},
      {"hand", plan.hand_name},
      {"fingers", plan.fingers},
      {"axis", vec(r.axis)},
      {"angle", r.angle},
      {"translation", vec(r.translation)},
      {"lift_height", r.lift_height},
      {"friction", r.friction},
      {"cone_edges", r.cone_edges},
      {"joint_margin", r.joint_margin},
      {"min_epsilon", r.min_epsilon},
      {"max_step_angle", r.max_step_angle},
      {"max_step_length", r.max_step_length},
      {"time_scaling", to_string(r.time_scaling)},
      {"dt", r.dt},
  };
  json initial = json::array();
  for (int i = 0; i < plan.fingers; ++i)
    initial.push_back({plan.initial_state[finger_coordinate(i, 0)], plan.initial_state[finger_coordinate(i, 1)]});
  inputs["initial_contacts"] = initial;
  // Charts are written where they are not all 0: on an atlas, and where a finger moves through space.
  const bool atlas = plan.chart_count > 1 || uses_space_chart(plan);
  if (atlas) inputs["initial_charts"] = plan.initial_charts;
  inputs["initial_contacts_given"] = !r.initial_contacts.empty();

  json segments = json::array();
  for (const Segment& s : plan.segments) {
    json contacts = json::array();
    for (int c : s.contacts) contacts.push_back(c + 1);
    segments.push_back({{"t0", s.t0},
                        {"t1", s.t1},
                        {"contacts", contacts},
                        {"input", coordinate_name(s.coordinate, plan.fingers)},
                        {"delta", s.delta}});
    if (atlas) segments.back()["charts"] = s.charts;
    if (s.relocation >= 0) segments.back()["relocation"] = s.relocation;
  }
  json relocations = json::array();
  for (const Relocation& rel : plan.relocations) {
    relocations.push_back({{"finger", rel.finger + 1},
                           {"before_step", rel.before_step},
                           {"from", {rel.from.x(), rel.from.y()}},
                           {"to", {rel.to.x(), rel.to.y()}},
                           {"epsilon", rel.epsilon}});
    if (atlas) relocations.back()["from_chart"] = rel.from_chart, relocations.back()["to_chart"] = rel.to_chart;
  }
  const PlanSummary& s = plan.summary;
  json summary = {
      {"relocations", s.relocations},
      {"local_steps", s.local_steps},
      {"segments", plan.segments.size()},
      {"duration", s.duration},
      {"final_position_error", s.final_position_error},
      {"final_orientation_error", s.final_orientation_error},
      {"min_epsilon", number(s.min_epsilon)},
      {"min_joint_margin", number(s.min_joint_margin)},
      {"planning_time", s.planning_time},
      {"collision_checks", s.collision_checks},
      {"distance_queries", s.distance_queries},
  };
  if (trajectory) {
    summary["samples"] = trajectory->samples.size();
    summary["max_fk_error"] = trajectory->max_fk_error;
    summary["sampled_min_joint_margin"] = number(trajectory->min_joint_margin);
    summary["max_joint_step"] = trajectory->max_joint_step;
    summary["min_contacts"] = trajectory->min_contacts;
  }
  json doc = {{"inputs", inputs}, {"segments", segments}, {"relocations", relocations}, {"summary", summary}};
  out << doc.dump(2) << '\n';
}

std::string trajectory_csv_header(int fingers, bool charts) {
  std::string h = "t,p_x,p_y,p_z,phi_x,phi_y,phi_z,r11,r12,r13,r21,r22,r23,r31,r32,r33";
  for (int i = 1; i <= fingers; ++i) {
    const std::string s = std::to_string(i);
    h += ",u_" + s + ",v_" + s + ",z_" + s + ",contact_" + s + ",tip_" + s + "_x,tip_" + s + "_y,tip_" + s +
         "_z,q_" + s + "_1,q_" + s + "_2,q_" + s + "_3";
  }
  if (charts)
    for (int i = 1; i <= fingers; ++i) h += ",chart_" + std::to_string(i);
  return h;
}

void write_trajectory_csv(std::ostream& out, const Trajectory& traj) {
  const bool charts = traj.chart_count > 1 || uses_space_chart(traj);
  out << trajectory_csv_header(traj.fingers, charts) << '\n';
  std::string line;
  for (const TrajectorySample& s : traj.samples) {
    line.clear();
    put(line, s.t);
    for (int k = 0; k < 3; ++k) line += ',', put(line, s.p[k]);
    for (int k = 0; k < 3; ++k) line += ',', put(line, s.phi[k]);
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) line += ',', put(line, s.R(a, c));  // row-major
    for (const FingerSample& f : s.fingers) {
      line += ',', put(line, f.u);
      line += ',', put(line, f.v);
      line += ',', put(line, f.z);
      line += f.contact ? ",1" : ",0";
      for (int k = 0; k < 3; ++k) line += ',', put(line, f.tip[k]);
      for (int k = 0; k < 3; ++k) line += ',', put(line, f.q[k]);
    }
    if (charts)
      for (const FingerSample& f : s.fingers) line += ',' + std::to_string(f.chart);
    line += '\n';
    out << line;
  }
  require(static_cast<bool>(out), "could not write trajectory.csv (disk full or stream closed?)");
}

void write_states_gnuplot(const Trajectory& traj, const std::string& directory, const std::string& png_name,
                          int stride, const ChartDomain* chart) {
  require(stride >= 1, "plot stride must be >= 1");
  require(!traj.samples.empty(), "cannot plot an empty trajectory");
  namespace fs = std::filesystem;
  std::error_code ec;
  require(fs::is_directory(directory, ec), "plot directory '" + directory + "' does not exist");
  const fs::path dir(directory);
  {
    std::ofstream dat(dir / "states.dat");
    require(static_cast<bool>(dat), "cannot write " + (dir / "states.dat").string());
    dat << "# t phi_x phi_y phi_z p_x p_y p_z u_1 v_1 z_1 contact_1 ... contact_N\n";
    std::string line;
    for (std::size_t k = 0; k < traj.samples.size(); ++k) {
      if (k % static_cast<std::size_t>(stride) != 0 && k + 1 != traj.samples.size()) continue;
      const TrajectorySample& s = traj.samples[k];
      line.clear();
      put(line, s.t);
      for (int c = 0; c < 3; ++c) line += ' ', put(line, s.phi[c]);
      for (int c = 0; c < 3; ++c) line += ' ', put(line, s.p[c]);
      if (!s.fingers.empty() && s.fingers[0].chart == kSpaceChart) {
        // Finger 1 moves through space: its u, v, z are a position, not surface coordinates,
        // so the curves have a gap there (gnuplot leaves NaN out).
        line += " NaN NaN NaN";
      } else {
        line += ' ', put(line, s.fingers.empty() ? 0.0 : s.fingers[0].u);
        line += ' ', put(line, s.fingers.empty() ? 0.0 : s.fingers[0].v);
        line += ' ', put(line, s.fingers.empty() ? 0.0 : s.fingers[0].z);
      }
      for (const FingerSample& f : s.fingers) line += f.contact ? " 1" : " 0";
      dat << line << '\n';
    }
  }
  {
    std::ofstream gp(dir / "states.gp");
    require(static_cast<bool>(gp), "cannot write " + (dir / "states.gp").string());
    gp << "# The paper's Fig. 4: object orientation/position states and finger 1's (u, v) against time.\n"
          "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
          "  set terminal pngcairo size 1200,1700 font 'sans,10'\n"
          "} else {\n"
          "  set terminal png size 1200,1700\n"
          "}\n"
          "set output '"
       << png_name
       << "'\n"
          "set multiplot layout 5,2 title 'States of the object and of finger 1, contacts (Fig. 4)'\n"
          "set grid\n"
          "set xlabel 't [s]'\n"
          "names = 'phi_x phi_y phi_z p_x p_y p_z u_1 v_1 z_1'\n"
          "units = '[rad] [rad] [rad] [length] [length] [length] "
       << (chart ? chart_unit(chart->u_min, chart->u_max) : "[rad]") << ' '
       << (chart ? chart_unit(chart->v_min, chart->v_max) : "[rad]")
       << " [length]'\n"
          "do for [k=1:9] {\n"
          "  set ylabel word(names, k).' '.word(units, k) noenhanced\n"
          "  plot 'states.dat' using 1:(column(k+1)) with lines lw 2 notitle\n"
          "}\n"
          "# Contact state: finger i's line is at i while it touches the object, at i - 0.5 while free.\n"
          "set ylabel 'contact (high = touching)' noenhanced\n"
          "set yrange [0.3:"
       << traj.fingers + 1.2
       << "]\n"
          "set ytics 1\n"
          "set key top center horizontal\n"
          "plot for [i=1:"
       << traj.fingers
       << "] 'states.dat' using 1:(i - 0.5 + 0.5 * column(10 + i)) with steps lw 2 title sprintf('finger %d', i)\n"
          "unset multiplot\n";
  }
}

}  // namespace strata
