#!/usr/bin/env bash
# Fetches the headers of FCPW (rohan-sawhney/fcpw, MIT licence) and of the Enoki it vendors
# (BSD-3) for the optional FCPW rows of bench_projection (issue #15). Nothing is built: FCPW is
# header-only; bench_projection uses the system Eigen, not FCPW's Eigen submodule.
#
#   bash benchmarks/fetch-fcpw.sh [DIR]        # default DIR: build/fcpw-src
#   cmake -S . -B build -DSTRATA_FCPW_DIR=$PWD/build/fcpw-src
#
# Environment: FCPW_GIT (default https://github.com/rohan-sawhney/fcpw.git; a local clone or bare
# mirror works too), FCPW_COMMIT (default the commit the RESULTS.md runs used), ENOKI_GIT (only
# needed if the FCPW commit has deps/enoki as a submodule, as older ones did; default
# https://github.com/mitsuba-renderer/enoki.git).
set -euo pipefail
dir=${1:-build/fcpw-src}
fcpw_git=${FCPW_GIT:-https://github.com/rohan-sawhney/fcpw.git}
fcpw_commit=${FCPW_COMMIT:-61814ff0c7b69d61dac3b9725cda1541b1b3ec4f}
enoki_git=${ENOKI_GIT:-https://github.com/mitsuba-renderer/enoki.git}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
git clone --quiet --bare --filter=blob:none "$fcpw_git" "$tmp/fcpw.git" 2>/dev/null || git clone --quiet --bare "$fcpw_git" "$tmp/fcpw.git"
mkdir -p "$dir"
git --git-dir="$tmp/fcpw.git" archive "$fcpw_commit" include LICENSE | tar -x -C "$dir"
# deps/enoki is a plain directory in recent FCPW and a submodule (a gitlink) in older commits.
if [ "$(git --git-dir="$tmp/fcpw.git" ls-tree "$fcpw_commit" deps/enoki | awk '{print $2}')" = tree ]; then
  git --git-dir="$tmp/fcpw.git" archive "$fcpw_commit" deps/enoki/include deps/enoki/LICENSE | tar -x -C "$dir"
else
  enoki_commit=$(git --git-dir="$tmp/fcpw.git" ls-tree "$fcpw_commit" deps/enoki | awk '{print $3}')
  git clone --quiet --bare "$enoki_git" "$tmp/enoki.git"
  mkdir -p "$dir/deps/enoki"
  git --git-dir="$tmp/enoki.git" archive "$enoki_commit" include LICENSE | tar -x -C "$dir/deps/enoki"
fi
echo "$fcpw_commit" > "$dir/FCPW_COMMIT"
test -f "$dir/include/fcpw/fcpw.h" && test -f "$dir/deps/enoki/include/enoki/array.h"
echo "FCPW $fcpw_commit headers in $dir; configure with -DSTRATA_FCPW_DIR=$(cd "$dir" && pwd)"
