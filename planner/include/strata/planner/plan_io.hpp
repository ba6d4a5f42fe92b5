#pragma once
// Output files of `strata plan`: plan.json, trajectory.csv and the data of states.png (the paper's Fig. 4).
#include <iosfwd>
#include <string>

#include "strata/geometry/types.hpp"
#include "strata/planner/plan.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata {

/// plan.json: "inputs", "segments" [{t0, t1, contacts (1-based), input, delta}], "relocations",
/// "summary". A segment of a relocation also has "relocation": its index in "relocations" (0-based).
/// With a trajectory, the summary also carries its FK error and sampled joint margin.
/// On an atlas (Plan::chart_count > 1), and in a plan where a finger moves through the space
/// chart (kSpaceChart = -1, space_chart.hpp), every segment also has "charts" (each finger's
/// chart), every relocation "from_chart" and "to_chart", and the inputs "initial_charts".
void write_plan_json(std::ostream& out, const Plan& plan, const Trajectory* trajectory = nullptr);

/// Header line of trajectory.csv (no newline) for a hand of `fingers` fingers; with `charts`
/// (an atlas, or the space chart in use), chart_1 .. chart_N at the end (the other columns keep their places).
std::string trajectory_csv_header(int fingers, bool charts = false);

/// trajectory.csv: header, then one row per sample (%.17g).
void write_trajectory_csv(std::ostream& out, const Trajectory& trajectory);

/// Writes directory/states.dat and directory/states.gp, the gnuplot script that draws it into
/// directory/<png_name> (phi_x, phi_y, phi_z, p_x, p_y, p_z, u_1, v_1, z_1 and every finger's
/// contact state against time) when run in that directory; the command line runs gnuplot on it.
/// u and v are labelled by `chart`: radians on the analytic surfaces' angular charts, chart units
/// otherwise (none given: radians). `stride` thins the samples (>= 1). While finger 1 moves
/// through the space chart its u_1, v_1, z_1 are written as NaN (a gap in the curves).
void write_states_gnuplot(const Trajectory& trajectory, const std::string& directory,
                          const std::string& png_name = "states.png", int stride = 10,
                          const ChartDomain* chart = nullptr);

}  // namespace strata
