#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer + UndefinedBehaviorSanitizer (GCC, build
# dir build-asan or STRATA_ASAN_BUILD_DIR) and runs it; any sanitizer report fails the test that
# caused it. Extra arguments go to ctest (e.g. -LE sweep_plan to leave out the plan sweep).
# A full rebuild: ~20+ min on 2 free cores. STRATA_ASAN_TARGETS="strata strata_geometry_tests"
# builds only those (then pass ctest a matching -L, e.g. -L geometry).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${STRATA_JOBS:-2}
bash "$root/scripts/setup-debian.sh"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1"
nice -n 10 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" -DSTRATA_BUILD_BENCHMARKS=OFF >/dev/null
if [ -n "${STRATA_ASAN_TARGETS:-}" ]; then
  nice -n 10 cmake --build "$build" -j "$jobs" --target $STRATA_ASAN_TARGETS
else
  nice -n 10 cmake --build "$build" -j "$jobs"
fi
cd "$build"
# detect_leaks=0: TBB's and Embree's thread-local caches live until exit and read as leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The planner tests' long mesh plans get 10x the 120 s search limit (tests/planner/time_limit.hpp):
# instrumented, on shared cores, cow.off 360 deg ran past the plain limit.
export STRATA_TEST_TIME_SCALE=${STRATA_TEST_TIME_SCALE:-10}
nice -n 10 ctest --output-on-failure -j "$jobs" --timeout 3000 "$@"
