// The atlas of charts (#12): what it costs to build, and what it adds to a projection, against
// the same mesh with no chart (--chart none) and with its one-chart disk parameterisation.
//  - BM_AtlasBuild/<mesh>: MeshAtlas construction (growth, LSCM maps, checks), all cores.
//  - BM_Project/<mesh>/<chart>: MeshObject::project (closest mode, one thread) on the seeded
//    near-surface points of bench_projection (support/query_sets.hpp), per query.
// Meshes: armadillo (52k), bunny00 (75k), elephant (genus 3, atlas only) and armadillo's Loop
// refinement (208k; --benchmark_filter to skip it).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "support/cgal_aabb.hpp"
#include "support/query_sets.hpp"

namespace sb = strata::bench;

namespace {

const strata::TriangleMesh& mesh_named(const std::string& name) {
  static std::map<std::string, strata::TriangleMesh> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  strata::TriangleMesh m = name == "armadillo-loop1"
                               ? sb::loop_refine(strata::load_mesh(std::string(STRATA_MESH_DIR) + "/armadillo.off"), 1)
                               : strata::load_mesh(std::string(STRATA_MESH_DIR) + "/" + name + ".off");
  return cache.emplace(name, std::move(m)).first->second;
}

void BM_AtlasBuild(benchmark::State& state, const std::string& name) {
  const strata::TriangleMesh& mesh = mesh_named(name);
  std::size_t charts = 0;
  for (auto _ : state) {
    const strata::MeshAtlas atlas(mesh);
    charts = atlas.stats().charts;
    benchmark::DoNotOptimize(charts);
  }
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
  state.counters["charts"] = static_cast<double>(charts);
}

void BM_Project(benchmark::State& state, const std::string& name, strata::ChartSource source) {
  const strata::MeshObject object(mesh_named(name), name, strata::MeshObjectOptions{source});
  const sb::Points points = sb::near_points(object.mesh(), 1 << 14, 7);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(object.project(points[i]));
    i = (i + 1) % points.size();
  }
  state.SetItemsProcessed(state.iterations());
}

const bool registered = [] {
  for (const char* name : {"armadillo", "bunny00", "elephant", "armadillo-loop1"}) {
    benchmark::RegisterBenchmark((std::string("BM_AtlasBuild/") + name).c_str(), BM_AtlasBuild, std::string(name))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2)
        ->UseRealTime();
    for (auto [label, source] : {std::pair{"none", strata::ChartSource::none},
                                 std::pair{"parameterization", strata::ChartSource::parameterization},
                                 std::pair{"atlas", strata::ChartSource::atlas}}) {
      if (std::string(name) == "elephant" && source == strata::ChartSource::parameterization) continue;  // genus 3
      if (std::string(name) == "armadillo-loop1") continue;  // build only
      benchmark::RegisterBenchmark((std::string("BM_Project/") + name + "/" + label).c_str(), BM_Project,
                                   std::string(name), source)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
