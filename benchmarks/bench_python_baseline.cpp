// The C++ side of benchmarks/python_projection.py: MeshProjector::closest_all and
// Object::project_all on the very points the Python script projects with strata.Object.project,
// so that the script can report the Python binding's overhead as a ratio.
//   STRATA_BENCH_OBJECT  object SPEC (default: armadillo.off of the build's mesh set)
//   STRATA_BENCH_POINTS  raw little-endian float64 file of n x 3 points (default: 200 000 seeded
//                        uniform points in the bounding box grown by 30 % each side)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/object.hpp"

namespace {

struct Setup {
  std::unique_ptr<strata::Object> object;
  std::vector<strata::Vec3> points;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    const char* spec = std::getenv("STRATA_BENCH_OBJECT");
    s.object = strata::make_object(spec ? spec : STRATA_MESH_DIR "/armadillo.off");
    if (const char* path = std::getenv("STRATA_BENCH_POINTS")) {
      std::ifstream in(path, std::ios::binary);
      double xyz[3];
      while (in.read(reinterpret_cast<char*>(xyz), sizeof xyz)) s.points.emplace_back(xyz[0], xyz[1], xyz[2]);
      strata::require(!s.points.empty(), std::string("no points in ") + path);
    } else {
      const strata::Box3 b = s.object->bounds();
      const strata::Vec3 pad = 0.3 * (b.hi - b.lo);
      std::mt19937 rng(1);
      std::uniform_real_distribution<double> unit(0, 1);
      for (int i = 0; i < 200'000; ++i) {
        const strata::Vec3 t(unit(rng), unit(rng), unit(rng));
        s.points.push_back(b.lo - pad + t.cwiseProduct(b.hi - b.lo + 2 * pad));
      }
    }
    return s;
  }();
  return s;
}

void closest_all(benchmark::State& state) {
  const auto* mesh = dynamic_cast<const strata::MeshObject*>(setup().object.get());
  if (!mesh) return state.SkipWithError("closest_all needs a mesh object");
  for (auto _ : state) benchmark::DoNotOptimize(mesh->projector().closest_all(setup().points));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(setup().points.size()));
}

void project_all(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(setup().object->project_all(setup().points));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(setup().points.size()));
}

// One call per repetition, timed as the Python script times its calls: wall clock and the CPU time
// of the whole process (TBB workers included), the latter being what a shared machine disturbs least.
BENCHMARK(closest_all)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(1);
BENCHMARK(project_all)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
