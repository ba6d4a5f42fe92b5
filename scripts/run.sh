#!/usr/bin/env bash
# Quick start, main job: builds strata and plans the paper's default task (section 5):
# the egg rotated 360 degrees about [1 1 1] by finger relocation, into strata-run/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${STRATA_BUILD_DIR:-$root/build}
STRATA_BUILD_DIR=$build bash "$root/scripts/build.sh" >&2
exec "$build/app/strata" plan "$@"
