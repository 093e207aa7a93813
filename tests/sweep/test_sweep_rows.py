"""graspsim.sweep in this process and on a LocalCluster: the grid, the rows, the errors as rows."""
import math

import pytest

from conftest import need_module, slip_scene_path

need_module()

from graspsim.sweep import sweep  # noqa: E402
from graspsim.sweep_grid import GridError, expand_grid  # noqa: E402

MASS = "/objects/1/mass_kg"
SKIN_MU = "/materials/skin/static_friction"
G, K = 9.81, 1000.0
EASED_N = K * (0.02 + 0.008 - 0.027663)  # the slip scene's eased squeeze per finger, k x depth: 0.337 N


def test_the_product_has_its_first_pointer_slowest_and_a_list_is_taken_as_it_is():
    assert expand_grid({"/a": [1, 2], "/b": ["x", "y", "z"]}) == [
        {"/a": 1, "/b": "x"}, {"/a": 1, "/b": "y"}, {"/a": 1, "/b": "z"},
        {"/a": 2, "/b": "x"}, {"/a": 2, "/b": "y"}, {"/a": 2, "/b": "z"}]
    assert expand_grid([{"/a": 1}, {"/b": [1, 2]}]) == [{"/a": 1}, {"/b": [1, 2]}]


@pytest.mark.parametrize("grid, words", [
    ({}, "no pointer"), ({"/a": []}, "empty list"), ({"a": [1]}, "not a JSON pointer"), ({"/a": 3}, "not a list"),
    ({"/a": [math.nan]}, "not a JSON value"), ([{"/a": 1}, 5], "grid[1]"), ([], "empty list"), ("x", "neither")])
def test_a_grid_that_cannot_be_swept_is_one_line_naming_the_entry(grid, words):
    with pytest.raises(GridError) as e:
        expand_grid(grid)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_each_row_is_the_closed_form_slip_threshold_and_the_same_serially_and_on_one_worker():
    # held iff the eased squeeze F exceeds m g / (2 mu), mu the geometric mean of skin and plastic (0.8)
    grid = {MASS: [0.04, 0.05, 0.06], SKIN_MU: [0.8, 0.9]}
    serial = sweep(slip_scene_path(), grid, workers=0)
    assert list(serial["task"]) == list(range(6)) and list(serial[MASS]) == [0.04, 0.04, 0.05, 0.05, 0.06, 0.06]
    assert (serial["error"] == "").all()
    for _, row in serial.iterrows():
        mu = math.sqrt(row[SKIN_MU] * 0.8)
        threshold = row[MASS] * G / (2 * mu)
        assert abs(EASED_N / threshold - 1) > 0.02  # the grid keeps clear of the threshold itself
        # held: no slip event (the scene's "held" also passes once the ball lies still on the table)
        assert (row["fingers.thumb.slip_events"] == 0) == (EASED_N > threshold), (row[MASS], mu)
    assert serial.groupby(MASS)["state_hash"].first().nunique() == 3  # each mass changed the run
    info = {}
    one = sweep(slip_scene_path(), grid, workers=1, info=info)
    assert info["workers"] == 1
    same = [c for c in serial.columns if c != "wall_s"]
    assert one[same].equals(serial[same])


def test_a_failing_setting_is_a_row_with_its_error_and_the_others_run():
    push = [{"object": "ball", "start_s": 0.0, "end_s": 0.5, "force_n": [1e5, 0, 0]}]  # the ball diverges
    grid = [{MASS: 0.05}, {MASS: -1.0}, {"/objects/1/no_such_field": 1}, {"/forces": push}, {MASS: 0.04}]
    df = sweep(slip_scene_path(), grid, workers=0, duration_s=1.0)
    assert list(df["task"]) == [0, 1, 2, 3, 4]
    assert df.loc[0, "error"] == "" and df.loc[4, "error"] == ""
    assert "mass_kg" in df.loc[1, "error"] and "SceneError" in df.loc[1, "error"]
    assert "no_such_field" in df.loc[2, "error"]
    assert "stopped early" in df.loc[3, "error"] and "diverged" in df.loc[3, "error"]
    assert isinstance(df.loc[3, "state_hash"], str) and len(df.loc[3, "state_hash"]) == 16
    assert df.loc[0, "ticks"] == 1000
