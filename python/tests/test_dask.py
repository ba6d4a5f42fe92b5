"""strata.dask on a LocalCluster of two worker processes gives the single-process results exactly."""
import json
import os

import dask
import dask.array as da
import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import strata
import strata.dask
from conftest import assert_bits_equal


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None,
                           local_directory=str(tmp_path_factory.mktemp("dask")))
    with Client(cluster) as c:
        yield c
    cluster.close()


def worker_pids(client):
    return set(client.run(os.getpid).values())


@pytest.mark.parametrize("spec", ["egg", "armadillo"])
def test_project_on_cluster_equals_single_process(client, mesh_dir, spec):
    spec = os.path.join(mesh_dir, "armadillo.off") if spec == "armadillo" else spec
    obj = strata.Object(spec)
    lo, hi = (np.array(b) for b in obj.bounds)
    points = np.random.default_rng(5).uniform(lo - 0.2 * (hi - lo), hi + 0.2 * (hi - lo), size=(6000, 3))
    lazy = strata.dask.project(spec, da.from_array(points, chunks=(1000, 3)))
    assert isinstance(lazy["u"], da.Array) and lazy["point"].shape == (6000, 3)
    computed = dict(zip(lazy, dask.compute(*lazy.values())))
    expected = obj.project(points)
    assert len(worker_pids(client)) == 2
    for name in expected:
        assert computed[name].dtype == expected[name].dtype, name
        assert_bits_equal(computed[name], expected[name], name)


def test_project_rejects_wrong_shapes():
    with pytest.raises(strata.Error):
        strata.dask.project("egg", da.zeros((10, 2), chunks=5))


def test_bad_spec_raises_its_error_from_the_workers(client):
    lazy = strata.dask.project("/nonexistent/mesh.off", da.zeros((10, 3), chunks=5))
    with pytest.raises(strata.Error) as info:
        lazy["z"].compute()
    assert str(info.value) == str(pytest.raises(strata.Error, strata.Object, "/nonexistent/mesh.off").value)


def test_objects_are_cached_per_process():
    strata.dask._object.cache_clear()
    strata.dask._project_block(np.zeros((2, 3)), "egg", "auto", "closest")
    strata.dask._project_block(np.ones((2, 3)), "egg", "auto", "closest")
    info = strata.dask._object.cache_info()
    assert info.misses == 1 and info.hits == 1


def comparable(summary):
    summary = dict(summary)
    summary.pop("planning_time")  # wall clock
    return summary


TASKS = [("egg", {"axis": (0, 0, 1), "angle_deg": 30}),
         ("egg", {"axis": (1, 0, 0), "angle_deg": -20}),
         ("egg", {"axis": (0, 0, 0)}),           # planted bad task: zero axis
         ("sphere:1.2", {"angle_deg": 15, "axis": (0, 1, 0)})]


def test_plan_many_on_cluster_equals_single_process(client, tmp_path):
    results = strata.dask.plan_many(TASKS, client=client, out_dir=tmp_path)
    assert [r["object"] for r in results] == [t[0] for t in TASKS]

    bad = results[2]
    assert bad["summary"] is None and bad["out"] is None
    assert bad["error"] == "--axis must not be the zero vector"

    for k, (spec, goal) in enumerate(TASKS):
        if k == 2:
            continue
        r = results[k]
        assert r["error"] is None, r["error"]
        expected = strata.plan(object=spec, **goal).summary
        assert comparable(r["summary"]) == comparable(expected)
        saved = json.loads((tmp_path / f"task-{k}" / "plan.json").read_text())
        assert comparable(saved["summary"]) == comparable(expected)
