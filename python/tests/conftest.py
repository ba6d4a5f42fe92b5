"""Shared helpers: the strata executable (STRATA_EXE) and the CGAL meshes (STRATA_MESH_DIR),
both set by CTest (python/CMakeLists.txt)."""
import os
import subprocess

import numpy as np
import pytest


def environment_path(name, exists, what):
    path = os.environ.get(name)
    if not path or not exists(path):
        pytest.fail(f"{name} must name {what} (run these tests through ctest)")
    return path


@pytest.fixture(scope="session")
def strata_exe():
    return environment_path("STRATA_EXE", os.path.exists, "the strata executable")


@pytest.fixture(scope="session")
def mesh_dir():
    return environment_path("STRATA_MESH_DIR", os.path.isdir, "the CGAL mesh directory")


def run_cli(exe, *args, cwd=None):
    """Runs `strata args...`; returns the CompletedProcess (text)."""
    return subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True)


def cli_error(exe, *args, cwd=None):
    """The message `strata args...` prints when it fails (without the 'strata: ' prefix)."""
    r = run_cli(exe, *args, cwd=cwd)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    line = r.stderr.strip()
    assert line.startswith("strata: "), line
    return line[len("strata: "):]


def write_table(path, rows):
    """Rows at round-trip precision, as the command line reads them back exactly."""
    np.savetxt(path, rows, fmt="%.17g", delimiter=",")


def read_csv(path):
    """A CSV the command line wrote, as a dict column -> float64 array (empty cells NaN)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=np.float64, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


def assert_bits_equal(actual, expected, what):
    """Exact equality, bit for bit (so -0.0 != 0.0); NaN equals NaN."""
    actual = np.ascontiguousarray(actual, dtype=np.float64)
    expected = np.ascontiguousarray(expected, dtype=np.float64)
    assert actual.shape == expected.shape, (what, actual.shape, expected.shape)
    same = (actual.view(np.int64) == expected.view(np.int64)) | (np.isnan(actual) & np.isnan(expected))
    if not same.all():
        i = np.flatnonzero(~same.ravel())[0]
        pytest.fail(f"{what}: {np.count_nonzero(~same)} entries differ, first at flat index {i}: "
                    f"{actual.ravel()[i]!r} != {expected.ravel()[i]!r}")
