#!/usr/bin/env bash
# Quick start, tests: builds strata and runs the whole test suite with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_BUILD_DIR:-$root/build}
STRATA_BUILD_DIR=$build bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j "${STRATA_JOBS:-$(nproc)}" "$@"
