#pragma once
// Each subcommand of the strata tool registers itself here. Subcommands parse,
// call the library and write files; all logic lives in the library.
#include <CLI/CLI.hpp>

namespace strata::app {

void add_project_command(CLI::App& app);  // strata project
void add_lift_command(CLI::App& app);     // strata lift
void add_plan_command(CLI::App& app);     // strata plan     (app/plan_command.cpp)
void add_demo_command(CLI::App& app);     // strata demo: the README's main job
void add_view_commands(CLI::App& app);    // strata view, strata render (app/view_command.cpp)

}  // namespace strata::app
