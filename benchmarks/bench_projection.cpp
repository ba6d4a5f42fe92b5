// Closest-point projection on real meshes, side by side in one run with the tools a user
// would pick instead: CGAL's AABB tree, raw Embree rtcPointQuery (textbook callback) and
// Open3D's RaycastingScene, and FCPW's MBVH (issue #15; built only with -DSTRATA_FCPW_DIR, see
// benchmarks/fetch-fcpw.sh). Same seeded points for every method. Before timing, an accuracy
// table (max distance error against brute force in double) is printed; after timing, the
// figures are summarised as markdown tables with ratios (--strata_markdown=FILE writes them).
//
// Extra flags (all optional, removed before Google Benchmark sees the command line):
//   --strata_meshes=cow,armadillo,armadillo-loop1,armadillo-loop2   meshes to use
//   --strata_markdown=FILE                                          write the summary tables
//   --strata_build_reps=N            index builds timed N times per mesh, interleaved (default 3)
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "support/brute_force.hpp"
#include "support/cgal_aabb.hpp"
#include "support/query_sets.hpp"
#include "support/raw_embree.hpp"
#ifdef STRATA_HAVE_OPEN3D
#include "support/open3d_scene.hpp"
#endif
#ifdef STRATA_HAVE_FCPW
#include "support/fcpw_scene.hpp"
#endif

namespace sb = strata::bench;
using strata::MeshPoint;
using strata::MeshProjector;
using strata::TriangleMesh;

namespace {

constexpr std::size_t kColdPoints = 1 << 15;   // per cold query set
constexpr std::size_t kTrajectories = 4;       // coherent: one per benchmark thread (>= cores)
constexpr std::size_t kTrajectoryLength = 8192;
constexpr double kStep = 1e-3;                 // coherent step, fraction of the diagonal
constexpr std::size_t kBatch = 1024;           // points per call of the batch APIs
// Points per query set checked against brute force: 200, fewer on big meshes (brute force is
// O(points x faces)), at least 40.
std::size_t accuracy_sample(std::size_t faces) { return std::clamp<std::size_t>(40'000'000 / faces, 40, 200); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Everything built for one mesh: the mesh, the four competitors, the query sets.
struct Fixture {
  std::string name;
  TriangleMesh mesh;
  double diag = 0;
  std::unique_ptr<MeshProjector> strata;
  std::unique_ptr<sb::CgalAabb> cgal;
  std::unique_ptr<sb::RawEmbree> embree;
  std::unique_ptr<sb::RawEmbree> embree_hq;  // same, RTC_BUILD_QUALITY_HIGH (as strata builds its BVH)
#ifdef STRATA_HAVE_OPEN3D
  std::unique_ptr<sb::Open3dScene> open3d;
#endif
#ifdef STRATA_HAVE_FCPW
  std::unique_ptr<sb::FcpwScene> fcpw;
#endif
  sb::Points near, far;
  std::vector<sb::Points> trajectories;
  sb::Points coherent;  // the trajectories concatenated (for batch APIs)
  std::string build_times;
  std::string step_stats;  // how coherent the trajectories really are
};

/// Loads a CGAL data-set mesh, or Loop-refines armadillo (cached as OFF in the build tree,
/// read back with strata::load_mesh like the others).
TriangleMesh load_named(const std::string& name) {
  const std::string dir = STRATA_MESH_DIR;
  if (name.rfind("armadillo-loop", 0) != 0) return strata::load_mesh(dir + "/" + name + ".off");
  const int steps = std::stoi(name.substr(std::string("armadillo-loop").size()));
  const std::filesystem::path cache = std::filesystem::path(STRATA_BINARY_DIR) / "data" / "refined" / (name + ".off");
  if (!std::filesystem::exists(cache)) {
    std::filesystem::create_directories(cache.parent_path());
    const TriangleMesh refined = sb::loop_refine(strata::load_mesh(dir + "/armadillo.off"), steps);
    const std::string tmp = cache.string() + ".tmp";
    {
      std::ofstream out(tmp);
      out << std::setprecision(17) << "OFF\n" << refined.vertices.size() << ' ' << refined.faces.size() << " 0\n";
      for (const auto& v : refined.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
      for (const auto& f : refined.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    }
    std::filesystem::rename(tmp, cache);
  }
  return strata::load_mesh(cache.string());
}

std::unique_ptr<Fixture> make_fixture(const std::string& name, unsigned seed) {
  auto fx = std::make_unique<Fixture>();
  fx->name = name;
  fx->mesh = load_named(name);
  fx->diag = sb::bounding_box(fx->mesh).diagonal();
  std::ostringstream bt;
  bt << std::fixed << std::setprecision(2);
  auto t0 = std::chrono::steady_clock::now();
  fx->strata = std::make_unique<MeshProjector>(fx->mesh);
  bt << "strata " << seconds_since(t0) << " s";
  t0 = std::chrono::steady_clock::now();
  fx->cgal = std::make_unique<sb::CgalAabb>(fx->mesh);
  bt << ", CGAL " << seconds_since(t0) << " s";
  t0 = std::chrono::steady_clock::now();
  fx->embree = std::make_unique<sb::RawEmbree>(fx->mesh);
  bt << ", Embree " << seconds_since(t0) << " s";
  t0 = std::chrono::steady_clock::now();
  fx->embree_hq = std::make_unique<sb::RawEmbree>(fx->mesh, RTC_BUILD_QUALITY_HIGH);
  bt << ", Embree high quality " << seconds_since(t0) << " s";
#ifdef STRATA_HAVE_OPEN3D
  t0 = std::chrono::steady_clock::now();
  fx->open3d = std::make_unique<sb::Open3dScene>(fx->mesh);
  bt << ", Open3D " << seconds_since(t0) << " s";
#endif
  // The (u, v) chart strata builds for a mesh object (strata::MeshObject, the command line):
  // construction cost only, no query uses it here.
  t0 = std::chrono::steady_clock::now();
  const strata::ChartChoice chart =
      strata::choose_chart(fx->mesh, fx->strata->report(), strata::ChartSource::automatic, name);
  bt << ", strata chart (" << strata::chart_source_name(chart.source) << ") " << seconds_since(t0) << " s";
#ifdef STRATA_HAVE_FCPW
  t0 = std::chrono::steady_clock::now();
  fx->fcpw = sb::make_fcpw(fx->mesh);
  bt << ", FCPW " << seconds_since(t0) << " s";
#endif
  fx->build_times = bt.str();
  fx->near = sb::near_points(fx->mesh, kColdPoints, seed);
  fx->far = sb::far_points(fx->mesh, kColdPoints, seed + 1);
  const sb::CgalAabb& cgal = *fx->cgal;
  for (std::size_t k = 0; k < kTrajectories; ++k) {
    fx->trajectories.push_back(sb::coherent_trajectory(fx->mesh, kTrajectoryLength, kStep, seed + 10 + unsigned(k),
                                                       [&](const Eigen::Vector3d& p) { return cgal.closest(p); }));
    fx->coherent.insert(fx->coherent.end(), fx->trajectories.back().begin(), fx->trajectories.back().end());
  }
  std::ostringstream ss;
  ss << "trajectory steps / diagonal (median, max):";
  for (const auto& t : fx->trajectories) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < t.size(); ++i) steps.push_back((t[i] - t[i - 1]).norm() / fx->diag);
    std::sort(steps.begin(), steps.end());
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.1e, %.1e)", steps[steps.size() / 2], steps.back());
    ss << buf;
  }
  fx->step_stats = ss.str();
  return fx;
}

std::vector<std::unique_ptr<Fixture>> g_fixtures;
int g_threads = 1;
#ifdef STRATA_HAVE_FCPW
const char* const kFcpw = "FCPW findClosestPoint";
#endif

// ---- accuracy (setup, not a benchmark row) -------------------------------------------

/// Max over points of |‖p - c‖ - d_ref| / diag.
double max_error(const sb::Points& p, const sb::Points& c, const std::vector<double>& ref, double diag) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e = std::max(e, std::abs((p[i] - c[i]).norm() - ref[i]) / diag);
  return e;
}

/// Rows: method; columns: mesh. Also checks |signed_distance| of strata against brute force.
std::string accuracy_table() {
  std::map<std::string, std::map<std::string, double>> err;  // method -> mesh -> error
  for (const auto& fx : g_fixtures) {
    auto t0 = std::chrono::steady_clock::now();
    const std::size_t per_set = accuracy_sample(fx->mesh.faces.size());
    sb::Points sample(fx->near.begin(), fx->near.begin() + per_set);
    sample.insert(sample.end(), fx->far.begin(), fx->far.begin() + per_set);
    const sb::Points& traj = fx->trajectories[0];
    sample.insert(sample.end(), traj.begin(), traj.begin() + per_set);
    const std::vector<double> ref = sb::brute_force_distances(fx->mesh, sample);
    std::cerr << "accuracy reference for " << fx->name << ": " << sample.size() << " points, "
              << seconds_since(t0) << " s\n";
    auto record = [&](const std::string& method, const sb::Points& c, const std::vector<double>& r,
                      const sb::Points& p) { err[method][fx->name] = std::max(err[method][fx->name], max_error(p, c, r, fx->diag)); };
    sb::Points c;
    double zerr = 0;
    for (std::size_t i = 0; i < sample.size(); ++i) {
      const MeshPoint mp = fx->strata->closest(sample[i]);
      c.push_back(mp.point);
      zerr = std::max(zerr, std::abs(std::abs(mp.signed_distance) - ref[i]) / fx->diag);
    }
    record("strata closest", c, ref, sample);
    err["strata closest |z|"][fx->name] = zerr;
    c.clear();
    for (const auto& mp : fx->strata->closest_all(sample)) c.push_back(mp.point);
    record("strata closest_all", c, ref, sample);
    // closest_near along the trajectory part of the sample, each step from the previous result.
    {
      const sb::Points tp(sample.end() - per_set, sample.end());
      const std::vector<double> tr(ref.end() - per_set, ref.end());
      sb::Points tc;
      MeshPoint prev = fx->strata->closest(tp[0]);
      for (const auto& p : tp) tc.push_back((prev = fx->strata->closest_near(p, prev)).point);
      record("strata closest_near (trajectory)", tc, tr, tp);
    }
    c.clear();
    for (const auto& p : sample) c.push_back(fx->cgal->closest(p).first);
    record("CGAL AABB_tree closest_point", c, ref, sample);
    c.clear();
    for (const auto& p : sample) c.push_back(fx->embree->closest(p).point.cast<double>());
    record("raw Embree rtcPointQuery (float)", c, ref, sample);
#ifdef STRATA_HAVE_OPEN3D
    record("Open3D ComputeClosestPoints (float)", fx->open3d->closest(sample), ref, sample);
#endif
#ifdef STRATA_HAVE_FCPW
    c.clear();
    for (const auto& p : sample) {
      const auto h = fx->fcpw->closest(p.x(), p.y(), p.z());
      c.push_back(Eigen::Vector3f(h.point[0], h.point[1], h.point[2]).cast<double>());
    }
    record("FCPW findClosestPoint (float)", c, ref, sample);
#endif
  }
  std::ostringstream out;
  out << "| method: max abs distance error / bbox diagonal |";
  for (const auto& fx : g_fixtures) out << ' ' << fx->name << " (" << 3 * accuracy_sample(fx->mesh.faces.size()) << " points) |";
  out << "\n|---|";
  for (std::size_t i = 0; i < g_fixtures.size(); ++i) out << "---|";
  out << '\n';
  for (const auto& [method, row] : err) {
    out << "| " << method << " |";
    for (const auto& fx : g_fixtures) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1e", row.at(fx->name));
      out << ' ' << buf << " |";
    }
    out << '\n';
  }
  return out.str();
}

// ---- benchmark bodies ------------------------------------------------------------------

/// What a summary row is: query set, mesh, method and the thread count it used.
struct Meta {
  std::string query, mesh, method;
  int threads = 0;  // 0: taken from the Google Benchmark run (->Threads)
};
std::map<std::string, Meta> g_meta;

const sb::Points& points_of(const Fixture& fx, const std::string& query) {
  return query == "near" ? fx.near : query == "far" ? fx.far : fx.coherent;
}

/// CPU seconds of this thread (per-point rows) or of the whole process (batch rows, whose
/// work runs on TBB workers). The machine is shared, so CPU time is reported next to wall time.
double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Runs body(k) for k = 0, 1, ... once per iteration; records queries and CPU seconds (summed over threads).
template <class Body>
void timed_loop(benchmark::State& st, clockid_t clock, std::size_t queries_per_iteration, Body&& body) {
  std::size_t k = 0;
  const double c0 = cpu_seconds(clock);
  for (auto _ : st) body(k++);
  st.counters["cpu_s"] = cpu_seconds(clock) - c0;
  st.counters["queries"] = double(st.iterations() * queries_per_iteration);
  st.SetItemsProcessed(st.iterations() * int64_t(queries_per_iteration));
}

/// One query per iteration, cycling through the points; each thread starts at its own offset.
template <class F>
void per_point(benchmark::State& st, const sb::Points& pts, F&& f) {
  const std::size_t start = (pts.size() / std::size_t(st.threads())) * std::size_t(st.thread_index());
  timed_loop(st, CLOCK_THREAD_CPUTIME_ID, 1, [&](std::size_t k) { f(pts[(start + k) % pts.size()]); });
}

/// One step of a trajectory per iteration (one trajectory per thread), carrying the previous result.
template <class Init, class Step>
void per_step(benchmark::State& st, const Fixture& fx, Init&& init, Step&& step) {
  const sb::Points& traj = fx.trajectories[std::size_t(st.thread_index()) % fx.trajectories.size()];
  auto state = init(traj[0]);
  timed_loop(st, CLOCK_THREAD_CPUTIME_ID, 1, [&](std::size_t k) {
    state = step(traj[k % traj.size()], state);
    benchmark::DoNotOptimize(state);
  });
}

/// One batch call per iteration, cycling through the batches (of `items` points each).
template <class Batch, class F>
void per_batch(benchmark::State& st, const std::vector<Batch>& batches, F&& f, std::size_t items = kBatch) {
  timed_loop(st, CLOCK_PROCESS_CPUTIME_ID, items, [&](std::size_t k) { f(batches[k % batches.size()]); });
}

void add(const Fixture& fx, const std::string& query, const std::string& method, bool threaded,
         std::function<void(benchmark::State&)> body) {
  const std::string name = query + "/" + fx.name + "/" + method;
  auto* b = benchmark::RegisterBenchmark(name.c_str(), std::move(body));
  b->UseRealTime()->Unit(benchmark::kMicrosecond);
  if (threaded) {
    b->Threads(1);
    if (g_threads > 1) b->Threads(g_threads);
  }
  g_meta[name] = {query, fx.name, method, threaded ? 0 : g_threads};
}

void register_all() {
  for (const auto& fxp : g_fixtures) {
    const Fixture& fx = *fxp;
    for (const std::string query : {"near", "far", "coherent"}) {
      const sb::Points& pts = points_of(fx, query);
      add(fx, query, "strata closest", true, [&fx, &pts](benchmark::State& st) {
        per_point(st, pts, [&](const Eigen::Vector3d& p) { benchmark::DoNotOptimize(fx.strata->closest(p)); });
      });
      if (query == "coherent") {
        add(fx, query, "strata closest_near", true, [&fx](benchmark::State& st) {
          per_step(st, fx, [&](const Eigen::Vector3d& p) { return fx.strata->closest(p); },
                   [&](const Eigen::Vector3d& p, const MeshPoint& prev) { return fx.strata->closest_near(p, prev); });
        });
      }
      add(fx, query, "strata closest_all (TBB batch)", false, [&fx, &pts](benchmark::State& st) {
        std::vector<std::vector<Eigen::Vector3d>> batches;
        for (std::size_t b = 0; b + kBatch <= pts.size(); b += kBatch)
          batches.emplace_back(pts.begin() + b, pts.begin() + b + kBatch);
        per_batch(st, batches, [&](const sb::Points& b) { benchmark::DoNotOptimize(fx.strata->closest_all(b)); });
      });
      // The whole query set in one call: large batches run in Morton order inside closest_all.
      add(fx, query, "strata closest_all (one call, all points)", false, [&fx, &pts](benchmark::State& st) {
        const std::vector<sb::Points> all{pts};
        per_batch(st, all, [&](const sb::Points& b) { benchmark::DoNotOptimize(fx.strata->closest_all(b)); }, pts.size());
      });
      add(fx, query, "CGAL AABB_tree closest_point", true, [&fx, &pts](benchmark::State& st) {
        per_point(st, pts, [&](const Eigen::Vector3d& p) { benchmark::DoNotOptimize(fx.cgal->closest(p)); });
      });
      if (query == "coherent") {
        add(fx, query, "CGAL closest_point(p, hint=previous)", true, [&fx](benchmark::State& st) {
          per_step(st, fx, [&](const Eigen::Vector3d& p) { return fx.cgal->closest(p).first; },
                   [&](const Eigen::Vector3d& p, const Eigen::Vector3d& prev) { return fx.cgal->closest(p, prev); });
        });
      }
      add(fx, query, "raw Embree rtcPointQuery", true, [&fx, &pts](benchmark::State& st) {
        per_point(st, pts, [&](const Eigen::Vector3d& p) { benchmark::DoNotOptimize(fx.embree->closest(p)); });
      });
      add(fx, query, "raw Embree rtcPointQuery, BUILD_QUALITY_HIGH", false, [&fx, &pts](benchmark::State& st) {
        per_point(st, pts, [&](const Eigen::Vector3d& p) { benchmark::DoNotOptimize(fx.embree_hq->closest(p)); });
      });
      g_meta[query + "/" + fx.name + "/raw Embree rtcPointQuery, BUILD_QUALITY_HIGH"].threads = 1;
#ifdef STRATA_HAVE_FCPW
      add(fx, query, kFcpw, false, [&fx, &pts](benchmark::State& st) {
        per_point(st, pts, [&](const Eigen::Vector3d& p) { benchmark::DoNotOptimize(fx.fcpw->closest(p.x(), p.y(), p.z())); });
      });
      g_meta[query + "/" + fx.name + "/" + kFcpw].threads = 1;
#endif
#ifdef STRATA_HAVE_OPEN3D
      for (int nthreads : {1, 0}) {
        const std::string method = nthreads == 1 ? "Open3D ComputeClosestPoints (batch, nthreads=1)"
                                                 : "Open3D ComputeClosestPoints (batch, nthreads=0)";
        add(fx, query, method, false, [&fx, &pts, nthreads](benchmark::State& st) {
          std::vector<open3d::core::Tensor> batches;
          for (std::size_t b = 0; b + kBatch <= pts.size(); b += kBatch)
            batches.push_back(sb::Open3dScene::batch(pts, b, b + kBatch));
          per_batch(st, batches, [&](const open3d::core::Tensor& b) {
            benchmark::DoNotOptimize(fx.open3d->closest(b, nthreads));
          });
        });
        if (nthreads == 1) g_meta[query + "/" + fx.name + "/" + method].threads = 1;
      }
#endif
    }
  }
}

// ---- summary ---------------------------------------------------------------------------

/// Console output as usual, plus every run's µs/query (wall and CPU) kept for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  // A custom display reporter does not see --benchmark_color: colour only on a terminal.
  SummaryReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}
  struct Samples {
    std::vector<double> wall, cpu;  // µs per query, one entry per repetition
  };
  std::map<std::pair<std::string, int>, Samples> runs;  // (registered name, threads)

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const auto rate = r.counters.find("items_per_second"), cpu = r.counters.find("cpu_s"),
                 n = r.counters.find("queries");
      if (rate == r.counters.end() || cpu == r.counters.end() || n == r.counters.end() || n->second.value <= 0) continue;
      Samples& s = runs[{r.run_name.function_name, int(r.threads)}];
      s.wall.push_back(1e6 / rate->second.value);
      s.cpu.push_back(1e6 * cpu->second.value / n->second.value);
    }
  }
};

struct Stat {
  double med = 0, lo = 0, hi = 0;
};

Stat stat_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.front(), v.back()};
}

std::string numfmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

/// Per query set: a one-thread table on CPU time and an all-rows table on wall-clock time, each
/// cell "µs/query (median [min–max] over repetitions) ×E ×C" with speed-ups against raw Embree and
/// CGAL, one thread, same points, same run, same clock.
std::string summary(const SummaryReporter& rep) {
  struct Cell {
    Stat wall, cpu;
  };
  using Row = std::pair<int, std::string>;                                       // (threads, method)
  std::map<std::string, std::map<Row, std::map<std::string, Cell>>> t;             // query -> row -> mesh
  for (const auto& [key, s] : rep.runs) {
    const Meta& m = g_meta.at(key.first);
    t[m.query][{m.threads ? m.threads : key.second, m.method}][m.mesh] = {stat_of(s.wall), stat_of(s.cpu)};
  }
  std::ostringstream out;
  for (const std::string query : {"near", "far", "coherent"}) {
    if (!t.count(query)) continue;
    auto& rows = t[query];
    for (const bool wall : {false, true}) {
      out << "\n#### " << query << " queries, " << (wall ? "wall-clock time, all rows" : "one thread, CPU time")
          << "\n\n| method | threads |";
      for (const auto& fx : g_fixtures) out << ' ' << fx->name << " (" << fx->mesh.faces.size() / 1000 << "k) |";
      out << "\n|---|---|";
      for (std::size_t i = 0; i < g_fixtures.size(); ++i) out << "---|";
      out << '\n';
      for (auto& [row, cells] : rows) {
        if (!wall && row.first != 1) continue;
        out << "| " << row.second << " | " << row.first << " |";
        for (const auto& fx : g_fixtures) {
          const auto c = cells.find(fx->name);
          if (c == cells.end()) {
            out << " – |";
            continue;
          }
          const Stat& x = wall ? c->second.wall : c->second.cpu;
          const auto ratio = [&](const std::string& method) {
            const auto r = rows.find({1, method});
            if (r == rows.end() || !r->second.count(fx->name)) return std::string("?");
            const Cell& ref = r->second.at(fx->name);
            return numfmt("%.2f", (wall ? ref.wall.med : ref.cpu.med) / x.med);
          };
          out << ' ' << numfmt("%.3g", x.med) << " [" << numfmt("%.3g", x.lo) << "–" << numfmt("%.3g", x.hi) << "] ×"
              << ratio("raw Embree rtcPointQuery") << "E ×" << ratio("CGAL AABB_tree closest_point") << "C";
#ifdef STRATA_HAVE_FCPW
          out << " ×" << ratio(kFcpw) << "F";
#endif
          out << " |";
        }
        out << '\n';
      }
    }
  }
  return out.str();
}

// ---- index build (setup, not a benchmark row) ------------------------------------------

/// What `closest` needs, built `reps` times per mesh, the methods interleaved, first on one
/// thread (tbb::global_control) and then on all cores: strata's validate_mesh (the MeshReport that
/// picks the sign rule; CGAL's self-intersection test included), MeshProjector(mesh, report) (the
/// distance tree, the sign data, the start grid, the side labels), their sum, and MeshProjector(mesh)
/// (the constructor that does both); FCPW's scene
/// build, alone and with computeObjectNormals (what its recordNormal needs). Seconds, median
/// [min–max]; ratios strata / FCPW of the medians. Also what a later `strata project` run does
/// instead: a MeshObject (chart none) whose projector and report are read from the cache folder.
const char* const kProjectorOfMesh = "strata MeshProjector(mesh) (the constructor: validates, then builds)";
const char* const kFromCache = "strata MeshObject(mesh), chart none: report and projector read from the cache";

std::string build_table(int reps) {
  struct Times {
    std::vector<double> one, wall, cpu;  // one thread (wall), all cores (wall, process CPU)
  };
  std::ostringstream out;
  out << "| mesh | what | one thread: s | all cores: wall s | all cores: CPU s |\n|---|---|---|---|---|\n";
  for (const auto& fx : g_fixtures) {
    std::map<std::string, Times> t;
    std::vector<std::string> order;
    strata::MeshObjectOptions cached;
    cached.chart = strata::ChartSource::none;
    cached.chart_cache =
        (std::filesystem::temp_directory_path() / ("strata-bench-cache-" + std::to_string(::getpid()))).string();
    { const strata::MeshObject fill(fx->mesh, fx->name, cached); }  // builds and stores
    auto timed = [&](const std::string& what, int mode, auto&& build) {
      if (!t.count(what)) order.push_back(what);
      const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
      const auto t0 = std::chrono::steady_clock::now();
      build();
      const double w = seconds_since(t0), c = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
      Times& x = t[what];
      if (mode == 1) x.one.push_back(w);
      else x.wall.push_back(w), x.cpu.push_back(c);
      return std::pair{w, c};
    };
    for (int mode : {1, 0}) {
      std::unique_ptr<tbb::global_control> gc;
      if (mode == 1) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
      for (int r = 0; r < reps; ++r) {
        strata::MeshReport report;
        const auto v = timed("strata validate_mesh", mode, [&] { report = strata::validate_mesh(fx->mesh); });
        const auto p = timed("strata MeshProjector(mesh, report)", mode,
                             [&] { benchmark::DoNotOptimize(MeshProjector(fx->mesh, report)); });
        const std::string total = "strata total (validate + projector)";
        if (!t.count(total)) order.push_back(total);
        if (mode == 1) t[total].one.push_back(v.first + p.first);
        else t[total].wall.push_back(v.first + p.first), t[total].cpu.push_back(v.second + p.second);
        timed(kProjectorOfMesh, mode, [&] { benchmark::DoNotOptimize(MeshProjector(fx->mesh)); });
        timed(kFromCache, mode, [&] {
          const strata::MeshObject object(fx->mesh, fx->name, cached);
          benchmark::DoNotOptimize(&object);
        });
#ifdef STRATA_HAVE_FCPW
        timed("FCPW build", mode, [&] { benchmark::DoNotOptimize(sb::make_fcpw(fx->mesh)); });
        timed("FCPW build + computeObjectNormals", mode, [&] { benchmark::DoNotOptimize(sb::make_fcpw(fx->mesh, true)); });
#endif
      }
    }
    std::filesystem::remove_all(cached.chart_cache);
    auto cell = [](const std::vector<double>& v) {
      const Stat x = stat_of(v);
      return numfmt("%.3g", x.med) + " [" + numfmt("%.3g", x.lo) + "–" + numfmt("%.3g", x.hi) + "]";
    };
    for (const auto& what : order) {
      const Times& x = t[what];
      out << "| " << fx->name << " (" << fx->mesh.faces.size() / 1000 << "k) | " << what << " | " << cell(x.one) << " | "
          << cell(x.wall) << " | " << cell(x.cpu) << " |\n";
    }
#ifdef STRATA_HAVE_FCPW
    const auto ratio = [&](const std::string& a, const std::string& b, auto Times::*m) {
      return numfmt("%.1f", stat_of(t[a].*m).med / stat_of(t[b].*m).med);
    };
    const std::string total = "strata total (validate + projector)", proj = "strata MeshProjector(mesh, report)";
    out << "| " << fx->name << " | **ratio strata total / FCPW build** | " << ratio(total, "FCPW build", &Times::one)
        << " | " << ratio(total, "FCPW build", &Times::wall) << " | " << ratio(total, "FCPW build", &Times::cpu) << " |\n";
    out << "| " << fx->name << " | **ratio strata MeshProjector(mesh) / FCPW build** | "
        << ratio(kProjectorOfMesh, "FCPW build", &Times::one) << " | " << ratio(kProjectorOfMesh, "FCPW build", &Times::wall)
        << " | " << ratio(kProjectorOfMesh, "FCPW build", &Times::cpu) << " |\n";
    out << "| " << fx->name << " | ratio strata MeshProjector(mesh, report) / FCPW build | " << ratio(proj, "FCPW build", &Times::one)
        << " | " << ratio(proj, "FCPW build", &Times::wall) << " | " << ratio(proj, "FCPW build", &Times::cpu) << " |\n";
#endif
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes = {"cow", "armadillo", "armadillo-loop1", "armadillo-loop2"};
  std::string markdown;
  int build_reps = 3;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--strata_meshes=", 0) == 0) {
      meshes.clear();
      std::stringstream ss(a.substr(16));
      for (std::string m; std::getline(ss, m, ',');) meshes.push_back(m);
    } else if (a.rfind("--strata_build_reps=", 0) == 0) {
      build_reps = std::max(0, std::stoi(a.substr(20)));
    } else if (a.rfind("--strata_markdown=", 0) == 0) {
      markdown = a.substr(18);
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = int(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  g_threads = int(std::max(1u, std::thread::hardware_concurrency()));

  std::ostringstream setup;
  try {
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      g_fixtures.push_back(make_fixture(meshes[k], 1000u * unsigned(k + 1)));
      const Fixture& fx = *g_fixtures.back();
      setup << "- " << fx.name << ": " << fx.strata->report().summary() << "; bbox diagonal " << numfmt("%.4g", fx.diag)
            << "; sign rule " << (fx.strata->sign_rule() == strata::SignRule::pseudo_normal ? "pseudo_normal" : "winding_number")
            << "; build " << fx.build_times << " (fixture " << numfmt("%.1f", seconds_since(t0)) << " s); "
            << fx.step_stats << "\n";
      std::cerr << setup.str().substr(setup.str().rfind("- "));
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_projection: setup failed: " << e.what() << '\n';
    return 2;
  }
  const std::string accuracy = accuracy_table();
  std::cout << "\nAccuracy (vs brute force in double):\n" << accuracy << '\n';
  const std::string builds = build_reps > 0 ? build_table(build_reps) : std::string();
  if (!builds.empty())
    std::cout << "\nIndex build (what closest needs; " << build_reps << " builds per mesh and mode, interleaved):\n"
              << builds << '\n';

  register_all();
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const std::string tables = summary(reporter);
  std::cout << "\nSummary (µs/query, median [min–max] over repetitions; ×E = speed-up vs raw Embree "
               "1 thread, ×C = vs CGAL 1 thread"
#ifdef STRATA_HAVE_FCPW
               ", ×F = vs FCPW 1 thread"
#endif
               ", same points, same clock):\n"
            << tables;
  if (!markdown.empty()) {
    std::ofstream out(markdown);
    out << "### Meshes\n\n" << setup.str() << "\n### Accuracy\n\n" << accuracy;
    if (!builds.empty()) out << "\n### Index build (" << build_reps << " builds per mesh and mode, interleaved)\n\n" << builds;
    out << "\n### Speed\n" << tables;
    std::cerr << "bench_projection: wrote " << markdown << '\n';
  }
  benchmark::Shutdown();
  return 0;
}
