// strata view DIR: writes the interactive viewer for an existing run.
// strata render DIR --time T: draws one instant of a run into a PNG (headless browser).
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"
#include "output.hpp"
#include "pictures.hpp"
#include "strata/geometry/error.hpp"
#include "viewer_page.hpp"

namespace strata::app {
namespace fs = std::filesystem;
namespace {

void require_run(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error("run directory '" + dir + "' does not exist");
}

View parse_view(const std::string& text) {
  View v;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> v.azimuth >> comma >> v.elevation) || comma != ',' || !(in >> std::ws).eof() ||
      !std::isfinite(v.azimuth) || !std::isfinite(v.elevation))
    throw Error("--view expects AZ,EL in degrees, got '" + text + "'");
  return v;
}

// A temporary directory for the page the browser loads; removed on every path out.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string p = (fs::temp_directory_path() / "strata-render-XXXXXX").string();
    if (!::mkdtemp(p.data())) throw Error("cannot make a temporary directory in " + fs::temp_directory_path().string());
    path = p;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

void add_view_commands(CLI::App& app) {
  struct ViewOptions {
    std::string dir, out;
  };
  auto v = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand("view", "write viewer.html (one self-contained 3-D player) for a run of strata plan");
  view->add_option("DIR", v->dir, "run directory of strata plan")->required();
  view->add_option("--out", v->out, "output HTML file (default: DIR/viewer.html)");
  view->callback([v] {
    require_run(v->dir);
    const std::string out = v->out.empty() ? (fs::path(v->dir) / "viewer.html").string() : v->out;
    const RunScene scene = load_run_scene(v->dir);
    const std::string page = viewer_page(scene.data);
    write_atomically(out, [&](std::ostream& os) { os << page; });
  });

  struct RenderOptions {
    std::string dir, out = "render.png", view;
    double time = 0;
  };
  auto r = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand("render", "draw one instant of a run into a PNG (headless Chromium, no GPU)");
  render->add_option("DIR", r->dir, "run directory of strata plan")->required();
  render->add_option("--time", r->time, "time of the instant (s)")->required();
  render->add_option("--view", r->view, "camera azimuth,elevation in degrees (default -35,22)");
  render->add_option("--out", r->out, "output PNG file")->capture_default_str();
  render->callback([r] {
    require_run(r->dir);
    if (!std::isfinite(r->time)) throw Error("--time must be a finite number of seconds");
    std::optional<View> view;
    if (!r->view.empty()) view = parse_view(r->view);
    const RunScene scene = load_run_scene(r->dir);
    const double end = scene.samples.back().t;
    if (r->time < 0 || r->time > end + 1e-9)
      throw Error("--time " + std::to_string(r->time) + " is outside the run (0 ... " + std::to_string(end) + " s)");
    TempDir tmp;
    write_viewer(scene, tmp.path / "viewer.html");
    render_page(tmp.path / "viewer.html", r->time, view, tmp.path / "render.png");
    // Into place only when complete: copy next to the target, then rename.
    const fs::path out = fs::absolute(r->out), part = out.string() + ".tmp-render";
    std::error_code ec;
    fs::copy_file(tmp.path / "render.png", part, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::rename(part, out, ec);
    if (ec) {
      fs::remove(part, ec);
      throw Error("cannot write " + r->out);
    }
  });
}

}  // namespace strata::app
