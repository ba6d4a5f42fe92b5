#!/usr/bin/env bash
# Whole-process throughput and peak memory of `strata project` against raw_embree_project (the
# raw-Embree program a user would write instead), on points near armadillo (52k faces).
# The two run alternately, REPS times each, on the same points; every run's wall time and peak
# resident memory (GNU time's %e and %M, and the CPU time %U, %S: on a shared machine the wall time
# depends on the others' load) is printed, then the medians. Not a test: results go into
# benchmarks/RESULTS.md by hand, with the machine and its load.
#   usage: benchmarks/cli_throughput.sh [POINTS (200000)] [REPS (5)] [STRATA_ARGS...]
#   env:   STRATA_BUILD_DIR (build), STRATA_EXE (the strata to time; default $build/app/strata),
#          STRATA_BEFORE (optional: an older strata, timed in the same rotation as "before")
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_BUILD_DIR:-$root/build}
points=${1:-200000}
reps=${2:-5}
shift $(( $# > 2 ? 2 : $# ))
strata=${STRATA_EXE:-$build/app/strata}
raw=$build/benchmarks/raw_embree_project
mesh=$build/data/meshes/armadillo.off
for f in "$strata" "$raw" "$mesh" /usr/bin/time; do
  [[ -e $f ]] || { echo "cli_throughput.sh: $f is missing (build strata and raw_embree_project first)" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Seeded points: a random vertex moved by up to 2 % of the bounding-box diagonal on each axis.
awk -v n="$points" 'NR == 2 { nv = $1 } NR > 2 && NR <= 2 + nv {
    x[NR - 3] = $1; y[NR - 3] = $2; z[NR - 3] = $3
    for (k = 1; k <= 3; ++k) { if (NR == 3 || $k < lo[k]) lo[k] = $k; if (NR == 3 || $k > hi[k]) hi[k] = $k }
  }
  END {
    d = sqrt((hi[1] - lo[1])^2 + (hi[2] - lo[2])^2 + (hi[3] - lo[3])^2) * 0.02
    srand(1); print "x,y,z"
    for (i = 0; i < n; ++i) { v = int(rand() * nv)
      printf "%.17g,%.17g,%.17g\n", x[v] + d * (2 * rand() - 1), y[v] + d * (2 * rand() - 1), z[v] + d * (2 * rand() - 1) }
  }' "$mesh" > "$work/points.csv"

echo "# $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u '+%F %H:%M UTC')"
echo "# $points points near armadillo.off; strata $* ; $reps alternating runs each"
echo "run program seconds peak_rss_kB cpu_user_s cpu_sys_s"
# strata keeps armadillo's disk parameterisation in its cache (STRATA_CACHE_DIR) after the first run:
# run 1 starts from an empty cache and is reported as strata_cold, the others as strata.
export STRATA_CACHE_DIR=$work/cache
for ((r = 1; r <= reps; ++r)); do
  name=$([[ $r == 1 ]] && echo strata_cold || echo strata)
  /usr/bin/time -f "$r $name %e %M %U %S" -o "$work/t" "$strata" project --object "$mesh" --points "$work/points.csv" \
    --out "$work/strata.csv" "$@"
  cat "$work/t"
  /usr/bin/time -f "$r raw_embree %e %M %U %S" -o "$work/t" "$raw" "$mesh" "$work/points.csv" "$work/raw.csv"
  cat "$work/t"
  if [[ -n ${STRATA_BEFORE:-} ]]; then
    # its own cache: the two builds' files differ (another format or fingerprint: each a miss for the other)
    STRATA_CACHE_DIR=$work/cache-before /usr/bin/time -f "$r before %e %M %U %S" -o "$work/t" "$STRATA_BEFORE" \
      project --object "$mesh" --points "$work/points.csv" --out "$work/before.csv" "$@"
    cat "$work/t"
  fi
done | tee "$work/runs"
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
for p in strata_cold strata raw_embree ${STRATA_BEFORE:+before}; do
  echo "median $p $(awk -v p="$p" '$2 == p { print $3 }' "$work/runs" | median) s," \
       "$(awk -v p="$p" '$2 == p { print $4 }' "$work/runs" | median) kB"
done
[[ $(wc -l < "$work/strata.csv") == $((points + 1)) ]] || { echo "strata wrote $(wc -l < "$work/strata.csv") lines" >&2; exit 1; }
if [[ -n ${STRATA_BEFORE:-} ]]; then
  cmp -s "$work/strata.csv" "$work/before.csv" && echo "outputs: strata and before byte-identical" ||
    { echo "outputs: strata and before DIFFER" >&2; exit 1; }
fi
echo "cache: $(du -sh "$work/cache" | cut -f1) ($(ls "$work/cache" | tr '\n' ' '))"
