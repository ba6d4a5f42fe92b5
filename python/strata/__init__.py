"""strata: projection of points onto objects as surface coordinates (u, v, z), and
finger-gaiting plans for a robot hand.

    import numpy as np, strata
    egg = strata.Object("egg")
    r = egg.project(np.array([[0.0, 0.0, 3.0]]))   # dict: u, v, z, point, normal, face, chart
    back = egg.lift(np.column_stack([r["u"], r["v"], r["z"]]))["point"]
    plan = strata.plan(object="egg", angle_deg=30)   # strata.Plan: segments, summary, trajectory
    plan.save("run")                                 # plan.json, trajectory.csv, ... as `strata plan`

Every bad input raises strata.Error (a ValueError) with the command line's message; a plan
search that ends without a plan raises strata.PlanNotFound, a strata.Error.
strata.dask runs the same work on a Dask cluster.
"""
from ._core import Error, Object, Plan, PlanNotFound, plan

__all__ = ["Error", "Object", "Plan", "PlanNotFound", "plan"]
