// The pictures of a run, checked in a real browser: viewer.html loads from file:// and says
// "ready" with no JavaScript error; the snapshots, fig3.png and `strata render` are real,
// distinct pictures; a relocation snapshot shows a finger off the surface.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "../cli/cli_support.hpp"

namespace strata::test {
namespace {
namespace fs = std::filesystem;

struct Picture {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
  std::size_t colours() const {
    std::set<std::uint32_t> c;
    for (std::size_t k = 0; k + 3 < rgba.size(); k += 4)
      c.insert(rgba[k] | rgba[k + 1] << 8 | rgba[k + 2] << 16);
    return c.size();
  }
};

Picture read_png(const fs::path& p) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Picture pic;
  if (!png_image_begin_read_from_file(&image, p.c_str())) return pic;
  image.format = PNG_FORMAT_RGBA;
  pic.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pic.rgba.data(), 0, nullptr)) return {};
  pic.width = static_cast<int>(image.width), pic.height = static_cast<int>(image.height);
  return pic;
}

// The browser the tool uses; a missing one fails the test with the package to install.
std::string browser() {
  for (const char* p : {"/usr/bin/chromium-headless-shell", "/usr/bin/chromium"})
    if (fs::exists(p)) return p;
  return "";
}

// One browser start costs 1-2 s and a plan with its pictures about 15 s on a shared machine,
// and CTest runs every test in its own process: so one test plans one small run (a third of a
// turn, two relocations) and checks everything that needs it, section by section.
void require_browser() {
  ASSERT_FALSE(browser().empty()) << "no headless browser: install the Debian package chromium-headless-shell "
                                     "(bash scripts/setup-debian.sh)";
}

// Runs the browser on url; returns its stdout (the DOM) and leaves its log in log.
std::string headless(const std::string& args, const std::string& url, const fs::path& log) {
  const fs::path profile = log.parent_path() / "profile";
  const fs::path out = log.parent_path() / "dom.html";
  const std::string cmd = "timeout 120 '" + browser() +
                          "' --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --use-angle=swiftshader "
                          "--disable-background-networking --disable-component-update --disable-sync --no-first-run "
                          "--enable-logging=stderr --v=0 --user-data-dir='" + profile.string() + "' " + args + " '" + url +
                          "' > '" + out.string() + "' 2> '" + log.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return slurp(out);
}

// A 64-bit FNV-1a hash: pictures are compared by it (a failure message then stays short).
std::uint64_t fingerprint(const std::vector<unsigned char>& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

void check_page_in_browser(const fs::path& run) {
  ScratchDir tmp;
  const std::string url = "file://" + (run / "viewer.html").string();
  const std::string dom = headless("--virtual-time-budget=10000 --dump-dom", url, tmp.path / "dom.log");
  EXPECT_NE(dom.find("data-strata-status=\"ready\""), std::string::npos) << dom.substr(dom.find("<body"), 300);
  EXPECT_EQ(dom.find("data-strata-status=\"error"), std::string::npos);
  const std::string log = slurp(tmp.path / "dom.log");
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log.substr(0, 2000);

  // Playback runs (requestAnimationFrame under virtual time) and raises no error.
  const std::string played = headless("--virtual-time-budget=3000 --dump-dom", url + "#play=1&speed=8", tmp.path / "play.log");
  const auto at = played.find("data-strata-time=\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::stod(played.substr(at + 18)), 1.0) << "playback did not advance";
  EXPECT_NE(played.find("data-strata-status=\"ready\""), std::string::npos);
  EXPECT_EQ(slurp(tmp.path / "play.log").find("Uncaught"), std::string::npos);

  // The interactive page itself (no snapshot mode) draws a scene, not a blank canvas.
  headless("--window-size=1024,768 --virtual-time-budget=10000 --screenshot='" + (tmp.path / "page.png").string() + "'",
           url, tmp.path / "shot.log");
  const Picture page = read_png(tmp.path / "page.png");
  EXPECT_EQ(page.width, 1024);
  EXPECT_GT(page.colours(), 200u);
}

void check_page_file(const fs::path& run) {
  const std::string page = slurp(run / "viewer.html");
  EXPECT_LT(page.size(), 10u << 20);
  EXPECT_EQ(page.find("<script src"), std::string::npos);  // three.js inlined, no network
  EXPECT_EQ(page.find("<!--STRATA_"), std::string::npos);  // every placeholder filled
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
}

void check_snapshots(const fs::path& run) {
  std::set<std::uint64_t> distinct;
  for (int k = 1; k <= 4; ++k) {
    const fs::path png = run / "snapshots" / ("snap" + std::to_string(k) + ".png");
    const Picture pic = read_png(png);
    ASSERT_GE(pic.width, 800) << png;
    ASSERT_GE(pic.height, 600) << png;
    EXPECT_GT(pic.colours(), 200u) << png << " looks blank";
    distinct.insert(fingerprint(pic.rgba));
    const fs::path json = fs::path(png).replace_extension(".json");
    EXPECT_EQ(nlohmann::json::parse(slurp(json))["fingers"].size(), 4u) << json;
  }
  EXPECT_EQ(distinct.size(), 4u) << "two snapshots are the same picture";

  // Snaps 1, 2 and 4: every finger on the object. Snap 3, a relocation: one finger lifted off it.
  for (const char* all_on : {"snap1.json", "snap2.json", "snap4.json"}) {
    const nlohmann::json snap = nlohmann::json::parse(slurp(run / "snapshots" / all_on));
    for (const auto& f : snap["fingers"]) EXPECT_TRUE(f["contact"].get<bool>()) << all_on << ": " << snap.dump();
  }
  const nlohmann::json snap3 = nlohmann::json::parse(slurp(run / "snapshots" / "snap3.json"));
  int free = 0;
  for (const auto& f : snap3["fingers"])
    if (!f["contact"].get<bool>() && f["z"].get<double>() > 0.05) ++free;
  EXPECT_EQ(free, 1) << snap3.dump();

  const Picture fig3 = read_png(run / "fig3.png");
  EXPECT_GE(fig3.width, 800);
  EXPECT_GT(fig3.colours(), 200u);
}

void check_render_and_view(const fs::path& dir) {
  const RunResult r = run_strata("render run --time 0.5 --view 60,30 --out r.png", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const Picture pic = read_png(dir / "r.png");
  EXPECT_EQ(pic.width, 1024);
  EXPECT_EQ(pic.height, 768);
  EXPECT_GT(pic.colours(), 200u);
  EXPECT_NE(fingerprint(pic.rgba), fingerprint(read_png(dir / "run" / "snapshots" / "snap1.png").rgba));

  // strata view: the same page, less the projections only the planned object can give.
  const RunResult v = run_strata("view run --out again.html", dir);
  ASSERT_EQ(v.status, 0) << v.err;
  const std::string again = slurp(dir / "again.html");
  EXPECT_GT(again.size(), 100000u);
  EXPECT_EQ(again.find("\"projection\""), std::string::npos);
  EXPECT_NE(slurp(dir / "run" / "viewer.html").find("\"projection\""), std::string::npos);
}

struct BadCall {
  std::string name, args, expect, env_name = "", env_value = "";
};

// Every failure: one line, status 2, nothing written.
void check_error(const BadCall& c, const fs::path& dir) {
  SCOPED_TRACE(c.name);
  // The child inherits the environment: set the case's variable for its run only.
  const char* before = c.env_name.empty() ? nullptr : std::getenv(c.env_name.c_str());
  const std::string saved = before ? before : "";
  if (!c.env_name.empty()) ::setenv(c.env_name.c_str(), c.env_value.c_str(), 1);
  const RunResult r = run_strata(c.args, dir);
  if (!c.env_name.empty()) {
    if (before) ::setenv(c.env_name.c_str(), saved.c_str(), 1);
    else ::unsetenv(c.env_name.c_str());
  }
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  EXPECT_FALSE(fs::exists(dir / "bad.html"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST(Viewer, PlanWritesAWorkingViewerAndThePapersPictures) {
  require_browser();
  ScratchDir dir;
  const RunResult plan = run_strata("plan --angle 120 --dt 0.02 --out run", dir.path);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const fs::path run = dir.path / "run";
  {
    SCOPED_TRACE("viewer.html in a real browser");
    check_page_in_browser(run);
  }
  {
    SCOPED_TRACE("viewer.html is self-contained");
    check_page_file(run);
  }
  {
    SCOPED_TRACE("snapshots and fig3.png");
    check_snapshots(run);
  }
  {
    SCOPED_TRACE("strata render, strata view");
    check_render_and_view(dir.path);
  }
  for (const BadCall& c :
       {BadCall{"render_time_outside", "render run --time 1e6 --out bad.png", "outside"},
        BadCall{"render_bad_view", "render run --time 1 --view 30 --out bad.png", "--view"},
        BadCall{"render_no_browser", "render run --time 1 --out bad.png", "chromium-headless-shell", "PATH", "/nonexistent"},
        BadCall{"view_no_three", "view run --out bad.html", "libjs-three", "STRATA_THREE_DIR", "/nonexistent"}})
    check_error(c, dir.path);
}

TEST(Viewer, NoRunDirectoryIsOneLineAndStatusTwo) {
  ScratchDir dir;
  check_error({"render_no_run", "render nowhere --time 1 --out bad.png", "nowhere"}, dir.path);
  check_error({"view_no_run", "view nowhere --out bad.html", "nowhere"}, dir.path);
}

TEST(Viewer, PlanFailsCleanlyWithoutTheBrowser) {
  // No browser: plan stops with the package's name and leaves no run directory behind.
  ScratchDir dir;
  check_error({"plan_no_browser", "plan --angle 120 --dt 0.05 --out run", "chromium-headless-shell", "STRATA_CHROMIUM",
               "/nonexistent"},
              dir.path);
  EXPECT_FALSE(fs::exists(dir.path / "run"));
}

TEST(Viewer, LargeRunPageStaysSmallAndKeepsEverySegmentBoundary) {
  // The paper's task at 1 ms: about 43k samples, decimated into the page.
  require_browser();
  ScratchDir dir;
  const RunResult plan = run_strata("plan --out run", dir.path);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const std::string page = slurp(dir.path / "run" / "viewer.html");
  EXPECT_LT(page.size(), 10u << 20);
  const std::string open = "<script id=\"strata-data\" type=\"application/json\">";
  const auto a = page.find(open) + open.size();
  const nlohmann::json data = nlohmann::json::parse(page.substr(a, page.find("</script>", a) - a));
  const std::vector<double> t = data["samples"]["t"].get<std::vector<double>>();
  EXPECT_GT(nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"))["summary"]["samples"].get<std::size_t>(), 40000u);
  EXPECT_LT(t.size(), 8000u);
  // Every boundary lies between two kept samples one sampling period apart.
  for (const auto& s : data["segments"]) {
    const double t0 = s["t0"];
    const auto above = std::lower_bound(t.begin(), t.end(), t0 - 1e-12);
    ASSERT_NE(above, t.end());
    const double before = above == t.begin() ? *above : *(above - 1);
    EXPECT_LE(*above - before, 1.5e-3) << "segment boundary at t = " << t0;
  }
  // The page counts relocations as the plan does ("relocation 3 of 16").
  EXPECT_EQ(data["relocations"].size(), nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"))["relocations"].size());
}

// A relocation through the space chart moves its finger's z more than twice (lift, the staircase's
// z moves, descent); the page takes each segment's relocation from plan.json instead of counting
// z flows. Planted: one move of the egg's first relocation renamed into a z flow.
TEST(Viewer, RelocationsComeFromThePlanNotFromCountingZFlows) {
  ScratchDir dir;
  const RunResult plan = run_strata("plan --angle 120 --dt 0.01 --no-pictures --out run", dir.path);
  ASSERT_EQ(plan.status, 0) << plan.err;
  nlohmann::json p = nlohmann::json::parse(slurp(dir.path / "run" / "plan.json"));
  const std::size_t count = p["relocations"].size();
  ASSERT_GE(count, 1u);
  bool planted = false;
  for (auto& s : p["segments"])
    if (s.value("relocation", -1) == 0 && s["input"].get<std::string>()[0] != 'z') {
      s["input"] = "z_" + std::to_string(p["relocations"][0]["finger"].get<int>());
      planted = true;
      break;
    }
  ASSERT_TRUE(planted);
  std::ofstream(dir.path / "run" / "plan.json") << p.dump(2);
  const RunResult view = run_strata("view run", dir.path);
  ASSERT_EQ(view.status, 0) << view.err;
  const std::string page = slurp(dir.path / "run" / "viewer.html");
  const std::string open = "<script id=\"strata-data\" type=\"application/json\">";
  const auto a = page.find(open) + open.size();
  const nlohmann::json data = nlohmann::json::parse(page.substr(a, page.find("</script>", a) - a));
  EXPECT_EQ(data["relocations"].size(), count);
}

}  // namespace
}  // namespace strata::test
