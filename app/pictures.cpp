#include "pictures.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <numbers>
#include <thread>

#include "browser.hpp"
#include "strata/geometry/error.hpp"
#include "viewer_page.hpp"

namespace strata::app {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// What the picture at time t shows, from the full-rate trajectory: per finger z and contact.
json scene_description(const RunScene& scene, double t, const std::string& label) {
  std::size_t k = 0;
  while (k + 1 < scene.samples.size() && scene.samples[k + 1].t <= t + 1e-9) ++k;
  const RunSample& s = scene.samples[k];
  json fingers = json::array();
  for (std::size_t i = 0; i < s.z.size(); ++i)
    fingers.push_back({{"finger", i + 1}, {"z", s.z[i]}, {"contact", static_cast<bool>(s.contact[i])}});
  return {{"time", t}, {"sample_time", s.t}, {"label", label}, {"fingers", fingers}};
}

struct Shot {
  double t;
  std::string label;
};

// The paper's four snaps: start; the object turning held by all fingers (the last flow before
// the first relocation); the first relocation half done (object still); the first moment after
// it with every finger on the object again.
std::vector<Shot> paper_snaps(const RunScene& scene) {
  const json& data = scene.data;
  const json& segs = data["segments"];
  const json& rels = data["relocations"];
  std::vector<Shot> shots{{0.0, "initial configuration"}};
  // The object flow just before the first relocation: by then the object has visibly turned.
  const double first_relocation = rels.empty() ? 1e300 : rels[0]["t0"].get<double>();
  const json* turning = nullptr;
  for (const json& s : segs)
    if (s["object_moves"].get<bool>() && (!turning || s["t1"].get<double>() <= first_relocation + 1e-9)) turning = &s;
  if (turning)
    shots.push_back({0.5 * ((*turning)["t0"].get<double>() + (*turning)["t1"].get<double>()),
                     "object turning (" + (*turning)["input"].get<std::string>() + "), " +
                         std::to_string((*turning)["contacts"].size()) + " contacts"});
  if (!rels.empty()) {
    const json& r = rels[0];
    const double t1 = r["t1"];
    shots.push_back({0.5 * (r["t0"].get<double>() + t1),
                     "finger " + std::to_string(r["finger"].get<int>()) + " relocating, object still"});
    // The first sample at or after the relocation's end with every finger touching: at the
    // boundary itself the last descent sample may still be a hair above the surface.
    for (const RunSample& s : scene.samples)
      if (s.t >= t1 - 1e-9 && std::all_of(s.contact.begin(), s.contact.end(), [](bool c) { return c; })) {
        shots.push_back({s.t, "all fingers in contact again"});
        break;
      }
  }
  const double end = data["samples"]["t"].back();
  if (shots.size() < 4) shots.push_back({end, "final configuration"});
  while (shots.size() < 4) shots.push_back({0.5 * end, ""});
  return shots;
}

// One camera for all four snaps, as in the paper: facing the first relocating finger from a
// little aside, so that its lifted path is in front of the object.
View snap_view(const json& data) {
  View v;
  if (data["relocations"].empty()) return v;
  const json& base = data["fingers"][data["relocations"][0]["finger"].get<int>() - 1]["base"];
  v.azimuth = std::atan2(base[1].get<double>(), base[0].get<double>()) * 180 / std::numbers::pi - 30;
  v.elevation = 25;
  return v;
}


}  // namespace

void write_viewer(const RunScene& scene, const fs::path& html) {
  const std::string page = viewer_page(scene.data);
  std::ofstream out(html, std::ios::binary);
  out << page;
  out.close();
  if (!out) throw Error("cannot write " + html.string());
}

void render_page(const fs::path& page, double t, const std::optional<View>& view, const fs::path& png,
                 const std::string& label, int fig3) {
  std::string hash = "snapshot=1&t=" + number(t);
  if (view) hash += "&az=" + number(view->azimuth) + "&el=" + number(view->elevation);
  if (!label.empty()) hash += "&label=" + url_encode(label);
  if (fig3 > 0) hash += "&fig3=" + std::to_string(fig3);
  screenshot(page, hash, png);
}


void write_run_pictures(const fs::path& dir, const RunScene& scene) {
  const fs::path html = dir / "viewer.html";
  write_viewer(scene, html);
  fs::create_directories(dir / "snapshots");
  const std::vector<Shot> shots = paper_snaps(scene);
  const View view = snap_view(scene.data);
  std::vector<std::function<void()>> jobs;
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const std::string name = "snap" + std::to_string(k + 1);
    std::ofstream(dir / "snapshots" / (name + ".json")) << scene_description(scene, shots[k].t, shots[k].label).dump(2) << '\n';
    jobs.push_back([=] { render_page(html, shots[k].t, view, dir / "snapshots" / (name + ".png"), shots[k].label); });
  }
  if (!scene.data["relocations"].empty())
    jobs.push_back([=] { render_page(html, 0, std::nullopt, dir / "fig3.png", "", 1); });
  // A browser start is mostly waiting, not computing: three at a time halve the wall time.
  std::atomic<std::size_t> next = 0;
  std::vector<std::exception_ptr> failures(jobs.size());
  std::vector<std::thread> workers;
  for (int w = 0; w < 3; ++w)
    workers.emplace_back([&] {
      for (std::size_t j; (j = next++) < jobs.size();) {
        try {
          jobs[j]();
        } catch (...) {
          failures[j] = std::current_exception();
        }
      }
    });
  for (std::thread& t : workers) t.join();
  for (const std::exception_ptr& e : failures)
    if (e) std::rethrow_exception(e);
}

}  // namespace strata::app
