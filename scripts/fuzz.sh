#!/usr/bin/env bash
# Fuzzes every parser a user can feed (mesh files OFF/OBJ/PLY/STL, point CSV, hand JSON, the
# command line's values) with libFuzzer + ASan + UBSan, each for a fixed budget.
#   bash scripts/fuzz.sh                  # every target, 60 s each
#   STRATA_FUZZ_SECONDS=600 bash scripts/fuzz.sh mesh_off point_csv
# Needs clang-14 and libfuzzer-14-dev (installed here, not by setup-debian.sh: only developers
# who fuzz need them). Builds in build-fuzz (STRATA_FUZZ_BUILD_DIR). The seed corpus is
# tests/fuzz/corpus/<target>; the grown corpus stays in the build dir. A crash leaves its input
# in build-fuzz/findings/<target>/; copy it to tests/fuzz/regressions/<target>/ (replayed by
# strata_fuzz_tests in the normal suite) once fixed. Exit status 1 if any target found something.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${STRATA_FUZZ_SECONDS:-60}
jobs=${STRATA_JOBS:-2}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(mesh_off mesh_obj mesh_ply mesh_stl point_csv hand_json cli_values)

bash "$root/scripts/setup-debian.sh"
need=()
for p in clang-14 libfuzzer-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
flags+=" -fsanitize-ignorelist=$root/tests/fuzz/ubsan_ignorelist.txt"  # UB inside CGAL's headers, see the file
nice -n 10 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" -DSTRATA_BUILD_FUZZERS=ON \
  -DSTRATA_BUILD_BENCHMARKS=OFF -DSTRATA_BUILD_APP=OFF >/dev/null
nice -n 10 cmake --build "$build" -j "$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")

status=0
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=0:detect_leaks=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  cp -n "$root/tests/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null || true
  # -rss_limit_mb / -malloc_limit_mb: a header that makes a reader allocate gigabytes is a finding.
  if nice -n 10 "$build/tests/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
       -timeout=20 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$build/fuzz_$t.log" 2>&1; then
    echo "fuzz $t: clean, $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$t.log" | grep -o '[0-9]*$') runs in ${seconds} s"
  else
    status=1
    echo "fuzz $t: FOUND a problem, input in $findings; log: $build/fuzz_$t.log"
    grep -m3 -E "ERROR|SUMMARY|runtime error" "$build/fuzz_$t.log" || true
  fi
done
exit $status
