#!/usr/bin/env python3
"""Timing of the Python package (never a unit test): strata.Object.project on 200k points from
NumPy against the C++ closest_all / project_all on the same points (bench_python_baseline), and
strata.dask.project and plan_many on a LocalCluster against the single-process calls.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_projection.py build [--skip-dask]

Python and C++ are timed in alternating rounds (the machine may be shared), each call both by wall
clock and by the CPU time of its whole process (all threads); the figures are the minima over rounds.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def timed(call):
    """(wall, process CPU) seconds of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    call()
    return time.perf_counter() - w0, time.process_time() - c0


def cpp_times(build, spec, points_file, repeats):
    """{name: [(wall, process CPU)]} of single closest_all / project_all calls (bench_python_baseline)."""
    env = dict(os.environ, STRATA_BENCH_OBJECT=spec, STRATA_BENCH_POINTS=points_file)
    out = subprocess.run([os.path.join(build, "benchmarks", "bench_python_baseline"), "--benchmark_format=json",
                          f"--benchmark_repetitions={repeats}"], env=env, check=True, capture_output=True,
                         text=True).stdout
    times = {}
    for row in json.loads(out)["benchmarks"]:
        if row.get("run_type") == "iteration":  # ms -> s
            times.setdefault(row["run_name"].split("/")[0], []).append((row["real_time"] / 1e3, row["cpu_time"] / 1e3))
    return times


def best(samples):
    return min(s[0] for s in samples), min(s[1] for s in samples)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build", help="the build directory (bench_python_baseline, data/meshes)")
    parser.add_argument("--points", type=int, default=200_000)
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=5, help="calls per round")
    parser.add_argument("--skip-dask", action="store_true")
    args = parser.parse_args()

    import strata
    spec = os.path.join(args.build, "data", "meshes", "armadillo.off")
    obj = strata.Object(spec)
    lo, hi = (np.array(b) for b in obj.bounds)
    pad = 0.3 * (hi - lo)
    points = np.random.default_rng(1).uniform(lo - pad, hi + pad, size=(args.points, 3))
    obj.project(points[:1000])  # first-call costs (TBB arena) out of the timing

    py, cpp = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        points_file = os.path.join(tmp, "points.bin")
        points.astype("<f8").tofile(points_file)
        for _ in range(args.rounds):
            py += [timed(lambda: obj.project(points)) for _ in range(args.repeats)]
            for name, samples in cpp_times(args.build, spec, points_file, args.repeats).items():
                cpp.setdefault(name, []).extend(samples)
    py_best = best(py)
    print(f"{args.points} points on {obj.name}, {os.cpu_count()} cpus, load average {os.getloadavg()[0]:.1f}")
    print("  seconds per call (min over rounds)     wall     process CPU")
    for label, samples in (("C++ MeshProjector::closest_all", cpp["closest_all"]),
                           ("C++ Object::project_all", cpp["project_all"]), ("Python Object.project", py)):
        wall, cpu = best(samples)
        print(f"  {label:38s} {wall:.4f}   {cpu:.4f}")
    for name in ("closest_all", "project_all"):
        wall, cpu = best(cpp[name])
        print(f"  ratio Python / {name:23s} {py_best[0] / wall:.3f}    {py_best[1] / cpu:.3f}")
    if args.skip_dask:
        return

    import dask
    import dask.array as da
    from dask.distributed import Client, LocalCluster

    import strata.dask
    # plan_many: eight short egg plans, in this process (no client yet) and then on the cluster.
    tasks = [("egg", {"axis": (1, k % 3, k // 3), "angle_deg": 45}) for k in range(8)]
    plan_local = timed(lambda: strata.dask.plan_many(tasks))[0]
    with tempfile.TemporaryDirectory() as tmp, \
            LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None,
                         local_directory=tmp) as cluster, Client(cluster):
        for chunk in (25_000, 100_000):
            lazy_points = da.from_array(points, chunks=(chunk, 3))

            def run():
                lazy = strata.dask.project(spec, lazy_points)
                dask.compute(*lazy.values())
            run()  # the workers load and chart the mesh once (cached per process)
            wall = min(timed(run)[0] for _ in range(args.repeats))
            print(f"  dask LocalCluster(2 processes x 1 thread), chunks of {chunk}: {wall:.4f} s wall "
                  f"= {wall / py_best[0]:.2f}x single-process Object.project")
        client = Client.current()
        strata.dask.plan_many(tasks[:2], client=client)  # workers import strata
        plan_cluster = min(timed(lambda: strata.dask.plan_many(tasks, client=client))[0] for _ in range(3))
        print(f"  plan_many, 8 egg plans (45 deg): in process {plan_local:.3f} s, LocalCluster {plan_cluster:.3f} s "
              f"= {plan_cluster / plan_local:.2f}x")


if __name__ == "__main__":
    sys.exit(main())
