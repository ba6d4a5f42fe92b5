"""strata.plan makes the command line's plan: same segments, summary, trajectory and files."""
import json

import numpy as np
import pytest

import strata
from conftest import assert_bits_equal, read_csv, run_cli

# A short task with one relocation (under a second); the egg and default hand as `strata plan`.
GOAL = {"axis": (1, 1, 1), "angle_deg": 45}
CLI_GOAL = ["--axis", "1,1,1", "--angle", "45"]


def without_wall_clock(doc):
    doc = json.loads(json.dumps(doc))
    doc["summary"].pop("planning_time")  # wall clock: differs between any two runs
    return doc


@pytest.fixture(scope="module")
def runs(strata_exe, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("plan")
    r = run_cli(strata_exe, "plan", *CLI_GOAL, "--no-pictures", "--out", str(tmp / "cli"))
    assert r.returncode == 0, r.stderr
    plan = strata.plan(object="egg", **GOAL)
    plan.save(tmp / "py")
    return plan, tmp / "cli", tmp / "py"


def test_plan_matches_cli_json(runs):
    plan, cli, _ = runs
    doc = json.loads((cli / "plan.json").read_text())
    assert plan.segments == doc["segments"] and len(plan.segments) > 0
    assert plan.relocations == doc["relocations"] and len(plan.relocations) == 1
    assert plan.inputs == doc["inputs"]
    assert without_wall_clock({"summary": plan.summary}) == without_wall_clock({"summary": doc["summary"]})


def test_trajectory_arrays_match_cli_csv(runs):
    plan, cli, _ = runs
    csv = read_csv(cli / "trajectory.csv")
    traj = plan.trajectory
    fingers = traj["u"].shape[1]
    assert fingers == 4 and len(traj["t"]) == len(csv["t"]) == plan.summary["samples"]
    assert_bits_equal(traj["t"], csv["t"], "t")
    for k, axis in enumerate("xyz"):
        assert_bits_equal(traj["p"][:, k], csv[f"p_{axis}"], f"p_{axis}")
        assert_bits_equal(traj["phi"][:, k], csv[f"phi_{axis}"], f"phi_{axis}")
    for a in range(3):
        for c in range(3):
            assert_bits_equal(traj["R"][:, a, c], csv[f"r{a + 1}{c + 1}"], f"r{a + 1}{c + 1}")
    for i in range(fingers):
        n = i + 1
        for name in "uvz":
            assert_bits_equal(traj[name][:, i], csv[f"{name}_{n}"], f"{name}_{n}")
        assert (traj["contact"][:, i] == (csv[f"contact_{n}"] == 1)).all()
        for k, axis in enumerate("xyz"):
            assert_bits_equal(traj["tip"][:, i, k], csv[f"tip_{n}_{axis}"], f"tip_{n}_{axis}")
        for j in range(3):
            assert_bits_equal(traj["q"][:, i, j], csv[f"q_{n}_{j + 1}"], f"q_{n}_{j + 1}")


def test_save_writes_the_cli_files(runs):
    _, cli, py = runs
    # The CLI also runs gnuplot on states.gp (states.png); save() writes the data and script only.
    assert sorted(p.name for p in py.iterdir()) == sorted(p.name for p in cli.iterdir() if p.name != "states.png")
    for name in ("trajectory.csv", "hand.json", "states.dat", "states.gp"):
        assert (py / name).read_bytes() == (cli / name).read_bytes(), name
    ours, theirs = (without_wall_clock(json.loads((d / "plan.json").read_text())) for d in (py, cli))
    assert ours == theirs


def test_plan_to_json_is_plan_json(runs):
    plan, _, _ = runs
    assert without_wall_clock(json.loads(plan.to_json())) == without_wall_clock(
        {"inputs": plan.inputs, "segments": plan.segments, "relocations": plan.relocations, "summary": plan.summary})
