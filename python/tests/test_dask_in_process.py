"""strata.dask.plan_many without any Dask client plans in this process, with the same contract."""
import pytest

import strata
import strata.dask


def test_plan_many_without_client_runs_in_process():
    results = strata.dask.plan_many([("egg", {"angle_deg": 10, "axis": (0, 0, 1)}), ("teapot", {})])
    assert results[0]["error"] is None and results[0]["summary"]["segments"] > 0
    assert results[1]["error"] == str(pytest.raises(strata.Error, strata.Object, "teapot").value)
