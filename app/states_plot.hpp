#pragma once
// states.png (the paper's Fig. 4), drawn by gnuplot from the data and script the planner writes.
#include <filesystem>

#include "strata/geometry/types.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata::app {

/// Runs gnuplot on dir/states.gp (written with dir/states.dat by write_plan_files) to make
/// dir/states.png. gnuplot is $STRATA_GNUPLOT (a path or a name on PATH), else gnuplot on PATH.
/// Throws strata::Error naming the Debian package when gnuplot is missing, or gnuplot's first
/// error line when it fails.
void draw_states_plot(const std::filesystem::path& dir);

}  // namespace strata::app
