// Planning time of the finger-relocation planner (issue 3 target: the whole default plan,
// realised and sampled at 1 ms, in under 50 ms), and its growth with the rotation angle
// and the number of fingers.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/trajectory.hpp"

using namespace strata;

namespace {

const Hand& hand4() {
  static const Hand h = load_hand(std::string(STRATA_SOURCE_DIR) + "/data/hands/default.json");
  return h;
}

const Object& egg() {
  static const auto o = make_object("egg");
  return *o;
}

// The default hand with n fingers spread evenly around the z axis (same finger design).
Hand hand_with(int n) {
  Hand h = hand4();
  const Finger proto = h.fingers[0];
  const double radius = proto.base_position.head<2>().norm();
  h.fingers.clear();
  for (int i = 0; i < n; ++i) {
    Finger f = proto;
    f.name = "f" + std::to_string(i + 1);
    const double a = std::numbers::pi / 4 + 2 * std::numbers::pi * i / n;
    f.base_position = Vec3(radius * std::cos(a), radius * std::sin(a), proto.base_position.z());
    // Base x axis towards the z axis, z up.
    f.base_rotation = Eigen::AngleAxisd(a + std::numbers::pi, Vec3::UnitZ()).toRotationMatrix();
    h.fingers.push_back(f);
  }
  h.name = std::to_string(n) + "-finger variant of the default hand";
  return h;
}

}  // namespace

// Steps 1-6 only.
static void BM_PlanDefault(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(plan_manipulation(egg(), hand4(), PlanRequest{}));
}
BENCHMARK(BM_PlanDefault)->Unit(benchmark::kMillisecond);

// Steps 1-7: planned, realised and sampled every 1 ms (the 50 ms target).
static void BM_PlanAndRealiseDefault(benchmark::State& state) {
  std::size_t samples = 0;
  for (auto _ : state) {
    const Plan p = plan_manipulation(egg(), hand4(), PlanRequest{});
    const Trajectory t = realise(p, egg(), hand4(), 1e-3);
    samples = t.samples.size();
    benchmark::DoNotOptimize(t.samples.data());
  }
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_PlanAndRealiseDefault)->Unit(benchmark::kMillisecond);

// Step 7 alone: the default plan (made once) realised and sampled every 1 ms.
static void BM_RealiseDefault(benchmark::State& state) {
  static const Plan p = plan_manipulation(egg(), hand4(), PlanRequest{});
  for (auto _ : state) {
    const Trajectory t = realise(p, egg(), hand4(), 1e-3);
    benchmark::DoNotOptimize(t.samples.data());
  }
}
BENCHMARK(BM_RealiseDefault)->Unit(benchmark::kMillisecond);

// Growth with the angle (degrees).
static void BM_PlanAngle(benchmark::State& state) {
  PlanRequest r;
  r.angle = state.range(0) * std::numbers::pi / 180;
  int reloc = 0;
  for (auto _ : state) reloc = plan_manipulation(egg(), hand4(), r).summary.relocations;
  state.counters["relocations"] = reloc;
}
BENCHMARK(BM_PlanAngle)->Arg(90)->Arg(180)->Arg(360)->Arg(720)->Unit(benchmark::kMillisecond);

// Growth with the number of fingers.
static void BM_PlanFingers(benchmark::State& state) {
  const Hand h = hand_with(static_cast<int>(state.range(0)));
  int reloc = 0;
  for (auto _ : state) reloc = plan_manipulation(egg(), h, PlanRequest{}).summary.relocations;
  state.counters["relocations"] = reloc;
}
BENCHMARK(BM_PlanFingers)->Arg(4)->Arg(5)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
