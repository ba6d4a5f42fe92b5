#!/usr/bin/env bash
# Quick start, main job: builds strata and runs it on the built-in default.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_BUILD_DIR:-$root/build}
STRATA_BUILD_DIR=$build bash "$root/scripts/build.sh" >&2
exec "$build/app/strata" demo "$@"
