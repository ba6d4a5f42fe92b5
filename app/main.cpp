// strata command line. Every failure is one line on stderr and exit status 2.
#include <iostream>

#include "commands.hpp"
#include "strata/geometry/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"strata: finger-relocation planning on a (u, v, z) projection kernel"};
  app.require_subcommand(1);
  strata::app::add_project_command(app);
  strata::app::add_lift_command(app);
  strata::app::add_plan_command(app);
  strata::app::add_demo_command(app);
  strata::app::add_view_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "strata: " << e.what() << " (see strata --help)\n";
    return 2;
  } catch (const strata::Error& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "strata: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
