"""Object.project and Object.lift give the command line's numbers bit for bit."""
import os

import numpy as np
import pytest

import strata
from conftest import assert_bits_equal, read_csv, run_cli, write_table


def cli_table(exe, command, spec, rows, tmp_path, *options):
    """`strata project --points` or `strata lift --coords` on `rows`, its CSV as columns."""
    flag = {"project": "--points", "lift": "--coords"}[command]
    write_table(tmp_path / "in.csv", rows)
    r = run_cli(exe, command, "--object", spec, flag, str(tmp_path / "in.csv"), "--out", str(tmp_path / "out.csv"),
                *options)
    assert r.returncode == 0, r.stderr
    return read_csv(tmp_path / "out.csv")


def project_with_cli(exe, spec, points, tmp_path, *options):
    return cli_table(exe, "project", spec, points, tmp_path, *options)


def lift_with_cli(exe, spec, coords, tmp_path, *options):
    return cli_table(exe, "lift", spec, coords, tmp_path, *options)


def assert_projection_equals_cli(ours, cli):
    assert_bits_equal(ours["u"], cli["u"], "u")
    assert_bits_equal(ours["v"], cli["v"], "v")
    assert_bits_equal(ours["z"], cli["z"], "z")
    assert_bits_equal(ours["point"], np.column_stack([cli["cx"], cli["cy"], cli["cz"]]), "point")
    assert_bits_equal(ours["normal"], np.column_stack([cli["nx"], cli["ny"], cli["nz"]]), "normal")
    assert_bits_equal(ours["face"], cli["face"], "face")
    # The command line leaves the chart empty where there is none; the arrays say -1.
    assert_bits_equal(ours["chart"], np.where(np.isnan(cli["chart"]), -1, cli["chart"]), "chart")


def points_around(obj, n, seed):
    lo, hi = (np.array(b) for b in obj.bounds)
    pad = 0.3 * (hi - lo)
    return np.random.default_rng(seed).uniform(lo - pad, hi + pad, size=(n, 3))


@pytest.mark.parametrize("mode", ["closest", "smooth"])
def test_egg_project_and_lift_equal_cli(strata_exe, tmp_path, mode):
    egg = strata.Object("egg")
    points = points_around(egg, 3000, seed=1)
    ours = egg.project(points, mode=mode)
    assert ours["u"].dtype == np.float64 and ours["face"].dtype == np.int32
    assert_projection_equals_cli(ours, project_with_cli(strata_exe, "egg", points, tmp_path, "--mode", mode))

    coords = np.column_stack([ours["u"], ours["v"], ours["z"]])
    lifted = egg.lift(coords, mode=mode)
    cli = lift_with_cli(strata_exe, "egg", coords, tmp_path, "--mode", mode)
    assert_bits_equal(lifted["point"], np.column_stack([cli["x"], cli["y"], cli["z"]]), "lifted point")
    assert_bits_equal(lifted["normal"], np.column_stack([cli["nx"], cli["ny"], cli["nz"]]), "lifted normal")
    # Not only equal to the CLI but right: lift inverts project near the surface.
    near = np.abs(ours["z"]) < 0.2
    assert np.allclose(lifted["point"][near], points[near], atol=1e-9)


def test_armadillo_project_and_lift_equal_cli(strata_exe, mesh_dir, tmp_path):
    path = os.path.join(mesh_dir, "armadillo.off")
    armadillo = strata.Object(path)
    points = points_around(armadillo, 70_000, seed=2)  # several of the CLI's chunks (16384), one Python call
    ours = armadillo.project(points)
    assert (ours["face"] >= 0).all()
    assert_projection_equals_cli(ours, project_with_cli(strata_exe, path, points, tmp_path))

    if armadillo.has_chart:
        coords = np.column_stack([ours["u"], ours["v"], np.zeros(len(points)), ours["chart"]])
        lifted = armadillo.lift(coords)
        cli = lift_with_cli(strata_exe, path, coords, tmp_path)
        assert_bits_equal(lifted["point"], np.column_stack([cli["x"], cli["y"], cli["z"]]), "lifted point")


def test_mesh_without_chart_reports_nan_and_minus_one(strata_exe, mesh_dir, tmp_path):
    path = os.path.join(mesh_dir, "armadillo.off")
    bare = strata.Object(path, chart="none")
    assert not bare.has_chart and bare.chart_count == 0
    points = points_around(bare, 200, seed=3)
    ours = bare.project(points)
    assert np.isnan(ours["u"]).all() and np.isnan(ours["v"]).all() and (ours["chart"] == -1).all()
    assert_projection_equals_cli(ours, project_with_cli(strata_exe, path, points, tmp_path, "--chart", "none"))


def test_project_accepts_non_contiguous_and_integer_arrays():
    egg = strata.Object("egg")
    points = points_around(egg, 100, seed=4)
    wide = np.zeros((100, 6))
    wide[:, ::2] = points
    assert_bits_equal(egg.project(wide[:, ::2])["z"], egg.project(points)["z"], "strided")
    ints = np.array([[0, 0, 5], [3, 0, 0]])
    assert_bits_equal(egg.project(ints)["z"], egg.project(ints.astype(np.float64))["z"], "int input")
    assert egg.project(np.zeros((0, 3)))["u"].shape == (0,)


def test_project_and_lift_read_misaligned_arrays_as_aligned_ones():
    # Float64 data starting at an odd byte, as np.frombuffer at an offset (or a dask chunk rebuilt
    # on a worker) gives: the bindings copy it to an aligned array rather than read doubles at an
    # odd address (undefined behaviour; scripts/sanitize.sh's UBSan reported it, this build would not).
    egg = strata.Object("egg")
    points = points_around(egg, 100, seed=6)
    raw = bytearray(points.nbytes + 1)
    odd = np.frombuffer(raw, dtype=np.float64, offset=1, count=points.size).reshape(points.shape)
    odd[...] = points
    assert not odd.flags.aligned
    ours, expected = egg.project(odd), egg.project(points)
    for name in expected:
        assert_bits_equal(ours[name], expected[name], name)
    coords = np.column_stack([expected["u"], expected["v"], expected["z"]])
    raw = bytearray(coords.nbytes + 3)
    odd = np.frombuffer(raw, dtype=np.float64, offset=3, count=coords.size).reshape(coords.shape)
    odd[...] = coords
    assert not odd.flags.aligned
    assert_bits_equal(egg.lift(odd)["point"], egg.lift(coords)["point"], "lift point")
