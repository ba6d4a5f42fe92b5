#include "states_plot.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "external_tool.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/plan_io.hpp"

namespace strata::app {
namespace fs = std::filesystem;

namespace {

std::string find_gnuplot() {
  const char* env = std::getenv("STRATA_GNUPLOT");
  const std::string wanted = env && *env ? env : "gnuplot";
  const std::string found = wanted.find('/') != std::string::npos ? (::access(wanted.c_str(), X_OK) == 0 ? wanted : "")
                                                                   : find_on_path(wanted);
  if (found.empty())
    throw Error("gnuplot ('" + wanted + "') was not found; it draws states.png: install it "
                "(Debian: apt-get install gnuplot-nox) or set STRATA_GNUPLOT to its path");
  return found;
}

}  // namespace

void draw_states_plot(const fs::path& dir) {
  const std::string gnuplot = find_gnuplot();
  const char* png = "states.png";
  const fs::path log = dir / "gnuplot.log";
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && " + shell_quote(gnuplot) + " states.gp 2>gnuplot.log";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0 || !fs::exists(dir / png, ec)) {
    std::string first;
    std::ifstream in(log);
    std::getline(in, first);
    throw Error("gnuplot failed to make " + (dir / png).string() + (first.empty() ? "" : ": " + first));
  }
  fs::remove(log, ec);
}

}  // namespace strata::app
