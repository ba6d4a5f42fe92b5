"""strata on Dask: projection of large point arrays chunk by chunk, and many plans at once.

The same code runs on a LocalCluster or a real cluster; only the Client changes:

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")     # or Client(LocalCluster(...)), or none: threads
    parts = strata.dask.project("armadillo.off", points)   # dict of dask arrays
    results = strata.dask.plan_many([("egg", {"angle_deg": 30})], client=client)

Workers need the package strata importable (installed, or PYTHONPATH) and the mesh files at
the same paths.
"""
import functools
import os

import numpy as np

import strata

# project()'s packed block: the columns of Object.project's result, in this order.
_FIELDS = (("u", 0, 1), ("v", 1, 2), ("z", 2, 3), ("point", 3, 6), ("normal", 6, 9), ("face", 9, 10),
           ("chart", 10, 11))
_INTEGER_FIELDS = ("face", "chart")


@functools.lru_cache(maxsize=8)
def _object(spec, chart):
    """One Object per (spec, chart) and process: a mesh is loaded and charted once per worker,
    not once per chunk."""
    return strata.Object(spec, chart)


def _project_block(block, spec, chart, mode):
    r = _object(spec, chart).project(block, mode)
    # One float64 block per chunk so that the fields share one projection; face and chart ids are
    # small integers, exact in float64.
    return np.column_stack([r["u"], r["v"], r["z"], r["point"], r["normal"], r["face"], r["chart"]])


def project(obj_spec, points, mode="closest", chart="auto"):
    """Projects a dask.array (n, 3) of points onto Object(obj_spec, chart), one task per chunk
    of rows.

    Returns a dict of dask arrays with Object.project's keys and dtypes (u, v, z, point, normal,
    face, chart), lazily computed; compute them together (dask.compute(*result.values())) so
    that each chunk is projected once. Values equal Object.project's exactly.
    The object is built on the workers only (the mesh file need not exist where this is called), so
    a bad spec raises its strata.Error when the arrays are computed.
    """
    import dask.array as da

    points = da.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise strata.Error(f"points must be an (n, 3) array, got shape {points.shape}")
    points = points.rechunk({1: 3})
    packed = points.map_blocks(_project_block, obj_spec, chart, mode, dtype=np.float64,
                               chunks=(points.chunks[0], (11,)))
    result = {}
    for name, lo, hi in _FIELDS:
        column = packed[:, lo] if hi == lo + 1 else packed[:, lo:hi]
        result[name] = column.astype(np.int32) if name in _INTEGER_FIELDS else column
    return result


def _plan_task(obj_spec, goal, out):
    """One task of plan_many: its summary, or its error. Never raises, so that one bad task
    does not fail the batch."""
    try:
        plan = strata.plan(object=obj_spec, **goal)
        if out is not None:
            plan.save(out)
        return {"object": obj_spec, "goal": goal, "summary": plan.summary, "error": None, "out": out}
    except Exception as e:  # strata.Error, or a TypeError for an unknown keyword
        message = str(e) if isinstance(e, strata.Error) else f"{type(e).__name__}: {e}"
        return {"object": obj_spec, "goal": goal, "summary": None, "error": message, "out": None}


def plan_many(tasks, client=None, out_dir=None):
    """Plans every (object_spec, goal) of `tasks`, one Dask task each.

    goal: a dict of strata.plan keywords, e.g. {"axis": (0, 0, 1), "angle_deg": 30}.
    client: a dask.distributed.Client; None uses the default client if there is one, else plans
      in this process, one task after the other.
    out_dir: if given, task k's files (Plan.save) go to out_dir/task-<k>.
    Returns one dict per task, in order: object, goal, summary (plan.json's, None on failure),
    error (the strata.Error message, None on success) and out (the run directory or None).
    """
    tasks = list(tasks)
    outs = [None if out_dir is None else os.path.join(os.fspath(out_dir), f"task-{k}") for k in range(len(tasks))]
    if client is None:
        try:
            from dask.distributed import default_client
            client = default_client()
        except (ImportError, ValueError):
            return [_plan_task(spec, goal, out) for (spec, goal), out in zip(tasks, outs)]
    futures = [client.submit(_plan_task, spec, goal, out, pure=False) for (spec, goal), out in zip(tasks, outs)]
    return client.gather(futures)
