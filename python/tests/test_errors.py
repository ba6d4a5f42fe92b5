"""Bad input raises strata.Error (a ValueError) with the command line's message, and never
takes the interpreter down."""
import numpy as np
import pytest

import strata
from conftest import cli_error, write_table


def message(call):
    with pytest.raises(strata.Error) as info:
        call()
    return str(info.value)


def test_error_is_a_value_error():
    assert issubclass(strata.Error, ValueError)
    with pytest.raises(ValueError):
        strata.Object("teapot")


@pytest.mark.parametrize("spec", ["teapot", "ellipsoid:1,2", "sphere:-1", "/nonexistent/mesh.off"])
def test_bad_object_spec_has_cli_message(strata_exe, tmp_path, spec):
    write_table(tmp_path / "p.csv", np.zeros((1, 3)))
    expected = cli_error(strata_exe, "project", "--object", spec, "--points", str(tmp_path / "p.csv"))
    assert message(lambda: strata.Object(spec)) == expected


def test_bad_chart_source_has_cli_message(strata_exe, tmp_path):
    write_table(tmp_path / "p.csv", np.zeros((1, 3)))
    expected = cli_error(strata_exe, "project", "--object", "egg", "--chart", "texture", "--points",
                         str(tmp_path / "p.csv"))
    assert message(lambda: strata.Object("egg", chart="texture")) == expected


def test_bad_mode_has_cli_message(strata_exe, tmp_path):
    write_table(tmp_path / "p.csv", np.zeros((1, 3)))
    expected = cli_error(strata_exe, "project", "--object", "egg", "--mode", "nearest", "--points",
                         str(tmp_path / "p.csv"))
    egg = strata.Object("egg")
    assert message(lambda: egg.project(np.zeros((1, 3)), mode="nearest")) == expected
    assert message(lambda: egg.lift(np.zeros((1, 3)), mode="nearest")) == expected


@pytest.mark.parametrize("shape", [(5,), (5, 2), (5, 4), (2, 3, 1)])
def test_wrong_point_shapes(shape):
    text = message(lambda: strata.Object("egg").project(np.zeros(shape)))
    assert text.startswith("points must be an (n, 3) array, got shape ("), text


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 1e19])
def test_non_finite_points_name_the_entry(bad):
    points = np.zeros((4, 3))
    points[2, 1] = bad
    text = message(lambda: strata.Object("egg").project(points))
    assert text.startswith("points[2, 1]: ") and "is not a finite number of magnitude at most 1e18" in text, text


def test_non_numeric_points_raise_instead_of_crashing():
    with pytest.raises((strata.Error, TypeError, ValueError)):
        strata.Object("egg").project([["a", "b", "c"]])


def test_lift_outside_the_chart_has_cli_message(strata_exe, tmp_path):
    coords = np.array([[0.0, 0.0, 0.1], [5.0, 0.0, 0.0]])  # row 2: latitude 5 rad is off the chart
    write_table(tmp_path / "c.csv", coords)
    expected = cli_error(strata_exe, "lift", "--object", "egg", "--coords", str(tmp_path / "c.csv"))
    # The command line names its input file, Python its argument; the rest is the same.
    assert expected.startswith(str(tmp_path / "c.csv") + ": row 2: ")
    text = message(lambda: strata.Object("egg").lift(coords))
    assert text == "coords" + expected[len(str(tmp_path / "c.csv")):]


@pytest.mark.parametrize("chart", [1.0, 0.5, -1.0])
def test_lift_bad_chart_ids(chart):
    text = message(lambda: strata.Object("egg").lift(np.array([[0.0, 0.0, 0.0, chart]])))
    assert text.startswith("coords: row 1: "), text


def test_chart_domain_of_missing_chart():
    assert "chart 3 does not exist" in message(lambda: strata.Object("egg").chart_domain(3))


def test_lift_without_chart(mesh_dir):
    bare = strata.Object(f"{mesh_dir}/armadillo.off", chart="none")
    assert message(lambda: bare.lift(np.zeros((1, 3)))).startswith("coords: row 1: ")


@pytest.mark.parametrize("cli_args, keywords", [
    (["--axis", "0,0,0"], {"axis": (0, 0, 0)}),
    (["--friction", "0"], {"friction": 0.0}),
    (["--angle", "30", "--timing", "linear"], {"angle_deg": 30, "timing": "linear"}),
    (["--object", "teapot"], {"object": "teapot"}),
    (["--hand", "nowhere.json"], {"hand": "nowhere.json"}),
    (["--angle", "30", "--translate", "50,0,0"], {"angle_deg": 30, "translate": (50, 0, 0)}),
    (["--angle", "30", "--max-samples", "100"], {"angle_deg": 30, "max_samples": 100}),
    (["--angle", "30", "--chart", "texture"], {"angle_deg": 30, "chart": "texture"}),
])
def test_bad_plans_have_cli_messages(strata_exe, tmp_path, cli_args, keywords):
    expected = cli_error(strata_exe, "plan", "--no-pictures", "--out", str(tmp_path / "run"), *cli_args, cwd=tmp_path)
    assert message(lambda: strata.plan(**keywords)) == expected


def test_bad_hand_file_has_cli_message(strata_exe, tmp_path):
    hand = tmp_path / "broken.json"
    hand.write_text('{"name": "broken", "fingers": [')
    expected = cli_error(strata_exe, "plan", "--no-pictures", "--hand", str(hand), "--out", str(tmp_path / "run"))
    assert message(lambda: strata.plan(hand=str(hand))) == expected


@pytest.mark.parametrize("axis", [(1, 1), "north", (np.nan, 0, 1)])
def test_bad_axis_values(axis):
    assert message(lambda: strata.plan(axis=axis)).startswith("--axis expects X,Y,Z")


def test_a_search_without_a_plan_is_plan_not_found(strata_exe, tmp_path):
    # The paper's egg with almost no friction: no grasp with a finger away is force closure.
    expected = cli_error(strata_exe, "plan", "--no-pictures", "--out", str(tmp_path / "run"), "--angle", "30",
                         "--friction", "0.02", cwd=tmp_path)
    with pytest.raises(strata.PlanNotFound) as info:
        strata.plan(angle_deg=30, friction=0.02)
    assert isinstance(info.value, strata.Error)
    assert str(info.value) == expected
    assert expected.startswith("no initial grasp")
