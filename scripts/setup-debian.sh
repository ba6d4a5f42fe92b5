#!/usr/bin/env bash
# Installs the Debian 12 packages strata needs (as root, or with sudo). Idempotent:
# does nothing when everything is present. STRATA_BENCH_DEPS=1 adds the packages
# that only the benchmarks' comparisons need (Open3D, KDL).
set -euo pipefail
# libcgal-demo ships CGAL's mesh data set (/usr/share/doc/libcgal-dev/data.tar.gz), which the
# tests and benchmarks read; libcgal-dev alone does not have it.
# libjs-three is inlined into viewer.html; chromium-headless-shell renders that page (software GL)
# into the snapshots, fig3.png and `strata render`, and runs the viewer's browser test;
# libpng-dev lets that test read the pictures back.
# The Python package (python/) is built with pybind11 for Debian's /usr/bin/python3; its tests
# need NumPy, pytest and Dask (dask.array, dask.distributed).
packages=(cmake g++ make pkg-config git
  libcgal-dev libcgal-demo libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libembree-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libqhull-dev
  gnuplot-nox libjs-three chromium-headless-shell libpng-dev
  python3 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dask python3-distributed)
if [ "${STRATA_BENCH_DEPS:-0}" = 1 ]; then
  # libopen3d-dev (0.16) brings libfmt-dev and libeigen3-dev, which its CMake config needs;
  # it links the same system libembree3. Without it the Open3D rows are simply not built.
  packages+=(libopen3d-dev liborocos-kdl-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "setup: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
