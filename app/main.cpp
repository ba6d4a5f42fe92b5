// strata command line. Every failure is one line on stderr and exit status 2.
#include <malloc.h>

#include <iostream>

#include "commands.hpp"
#include "strata/geometry/error.hpp"

int main(int argc, char** argv) {
  // Streaming allocates a chunk's text, points and answers afresh for every chunk (1-3 MB each).
  // glibc serves blocks that large with mmap and unmaps them on free, so each chunk's pages were
  // faulted in anew: 32k page faults and ~0.3 s of system time for 200k points on armadillo, a
  // quarter of the process's CPU. Served from the heap and kept there after free, they are reused
  // (13k faults, ~0.17 s less CPU). Blocks above 32 MB (large meshes' arrays) still use mmap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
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
