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


def test_dask_is_timed_only_when_its_cost_could_set_the_batch():
    from graspsim.sweep import ASSUMED_TASK_COST_S, OVERHEAD_SHARE, _batch_size, _needs_measuring
    # 199 runs on 2 workers: batches of an even share hold ceil(199 / 8) = 25 runs
    assert not _needs_measuring(0.050, 199, 2)  # 30 ms <= 5 % of 25 x 50 ms = 62.5 ms: no bursts of empty tasks
    assert _needs_measuring(0.002, 199, 2)      # 5 % of 25 x 2 ms = 2.5 ms: Dask's cost may decide
    edge = ASSUMED_TASK_COST_S / (OVERHEAD_SHARE * 25)  # the run time at which an even share just suffices
    assert not _needs_measuring(edge * 1.01, 199, 2) and _needs_measuring(edge * 0.99, 199, 2)
    assert _batch_size(0.050, 0.0, 199, 2) == 25 and _batch_size(0.002, 0.01, 199, 2) == 100


def test_dask_is_timed_once_per_cluster_not_once_per_sweep(monkeypatch):
    import importlib
    from graspsim.sweep import local_cluster
    module = importlib.import_module("graspsim.sweep")  # the module: graspsim.sweep is also the function
    timed = []
    real = module._dask_overhead_s
    monkeypatch.setattr(module, "_dask_overhead_s", lambda client, workers: timed.append(workers) or real(client, workers))
    cluster, client = local_cluster(1)
    try:
        infos = [{}, {}]
        for info in infos:  # 3 runs after the first in batches of 1: Dask's cost may decide, so it is needed
            sweep(slip_scene_path(), {MASS: [0.04, 0.05, 0.06, 0.07]}, client=client, duration_s=0.1, info=info)
    finally:
        client.close()
        cluster.close()
    assert timed == [1]  # the second sweep on the cluster reused the first one's timing
    assert infos[0]["overhead_s"] == infos[1]["overhead_s"] is not None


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
