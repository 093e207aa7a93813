"""graspsim.run and graspsim.Result: the summary, expectations, hash and recording, and that they
are what `graspsim run` writes for the same scene, to the bit."""
import gc
import json
import subprocess

import numpy as np
import pytest

import graspsim

DURATION_S = 2.5  # through the squeeze and into the lift


@pytest.fixture(scope="module")
def pinch_result():
    from conftest import PINCH

    return graspsim.run(graspsim.load_scene(str(PINCH)), duration_s=DURATION_S)


def test_full_run_gives_the_scenes_golden_hash(pinch_path):
    with open(pinch_path) as f:
        golden = int(json.load(f)["expect_hash"], 16)
    result = graspsim.run(graspsim.load_scene(pinch_path))
    assert result.state_hash == golden
    assert result.error is None
    assert result.passed
    assert result.ticks == 8000


def test_summary_and_expectations_are_dicts(pinch_result):
    s = pinch_result.summary
    assert isinstance(s, dict)
    assert int(s["state_hash"], 16) == pinch_result.state_hash
    assert isinstance(pinch_result.expectations, list)
    assert s["expectations"] == pinch_result.expectations
    for e in pinch_result.expectations:
        assert {"label", "passed", "measured", "bound"} <= set(e)


def test_columns_are_read_only_views_kept_alive_by_the_result(pinch_path):
    result = graspsim.run(graspsim.load_scene(pinch_path), duration_s=0.2)
    cols = result.columns
    assert list(cols) == result.column_names
    t = cols["t_s"]
    assert t.dtype == np.float64 and t.shape == (result.rows,) and result.rows == 200
    assert not t.flags.owndata and not t.flags.writeable
    with pytest.raises(ValueError):
        t[0] = 1.0
    # every column a view on the same block, one after the other
    first = cols[result.column_names[0]]
    second = cols[result.column_names[1]]
    assert second.__array_interface__["data"][0] - first.__array_interface__["data"][0] == 8 * result.rows
    assert t.base is result  # the view holds the Result, which owns the block
    copy = t.copy()
    del result, cols
    gc.collect()
    assert np.array_equal(t, copy)  # the view keeps the Result's block alive


def test_columns_hold_the_forces_csv_numbers(pinch_result):
    lines = pinch_result.forces_csv().decode().splitlines()
    header = lines[0].split(",")
    assert header == pinch_result.column_names
    rows = [line.split(",") for line in lines[1:]]
    assert len(rows) == pinch_result.rows
    cols = pinch_result.columns
    for j, name in enumerate(header):
        if name.endswith(".touching"):
            continue  # an object's name in the file, its index in the recording
        np.testing.assert_array_equal(cols[name], np.array([float(r[j]) for r in rows]))


def test_python_and_the_program_write_the_same_bytes(pinch_path, program, scratch):
    cli_out, py_out = scratch / "cli", scratch / "py"
    subprocess.run([program, "run", pinch_path, "--no-frames", "--no-plots", "--out", str(cli_out), "--duration",
                    str(DURATION_S)], check=True, capture_output=True)
    result = graspsim.run(graspsim.load_scene(pinch_path), duration_s=DURATION_S, out=str(py_out))
    cli_csv = (cli_out / "forces.csv").read_bytes()
    assert (py_out / "forces.csv").read_bytes() == cli_csv
    assert result.forces_csv_path == str(py_out / "forces.csv")
    assert result.forces_csv() == cli_csv
    cli_summary = json.loads((cli_out / "summary.json").read_text())
    assert int(cli_summary["state_hash"], 16) == result.state_hash
    py_summary = json.loads((py_out / "summary.json").read_text())
    cli_summary.pop("timing", None)
    py_summary.pop("timing", None)
    assert py_summary == cli_summary


def test_a_scene_from_a_dict_runs_as_its_file(pinch_path, pinch_result):
    with open(pinch_path) as f:
        doc = json.load(f)
    from_dict = graspsim.run(graspsim.scene_from_dict(doc), duration_s=DURATION_S)
    assert from_dict.state_hash == pinch_result.state_hash
    assert from_dict.forces_csv() == pinch_result.forces_csv()


def test_a_changed_field_changes_the_run(pinch_path, pinch_result):
    scene = graspsim.load_scene(pinch_path)
    scene.set("/objects/1/mass_kg", 0.03)
    assert graspsim.run(scene, duration_s=DURATION_S).state_hash != pinch_result.state_hash


def test_write_gives_the_same_files(pinch_result, scratch):
    pinch_result.write(str(scratch))
    assert (scratch / "forces.csv").read_bytes() == pinch_result.forces_csv()
    assert int(json.loads((scratch / "summary.json").read_text())["state_hash"], 16) == pinch_result.state_hash


@pytest.mark.parametrize("duration", [-1.0, float("nan"), float("inf")])
def test_run_refuses_a_bad_duration(pinch_path, duration):
    with pytest.raises(graspsim.SceneError, match="duration_s"):
        graspsim.run(graspsim.load_scene(pinch_path), duration_s=duration)


def test_run_refuses_a_bad_log_every(pinch_path):
    with pytest.raises(graspsim.SceneError, match="log_every"):
        graspsim.run(graspsim.load_scene(pinch_path), duration_s=0.1, log_every=0)


def test_run_into_a_file_is_an_os_error(pinch_path, scratch):
    blocker = scratch / "file"
    blocker.write_text("")
    with pytest.raises(OSError, match="out"):
        graspsim.run(graspsim.load_scene(pinch_path), duration_s=0.1, out=str(blocker))


def test_run_takes_only_a_scene():
    with pytest.raises(TypeError):
        graspsim.run("scenes/regression/cube_pinch_left.json")


def test_run_releases_the_gil(pinch_path):
    import threading
    import time

    scene = graspsim.load_scene(pinch_path)
    span = {}

    def run():
        span["start"] = time.monotonic()
        graspsim.run(scene, duration_s=2.0)
        span["end"] = time.monotonic()

    runner = threading.Thread(target=run)
    seen = []
    runner.start()
    while runner.is_alive():
        seen.append(time.monotonic())
    runner.join()
    start, end = span["start"], span["end"]
    middle = [t for t in seen if start + 0.25 * (end - start) < t < start + 0.75 * (end - start)]
    # with the GIL held through the run, this thread could not run in its middle half at all
    assert middle


def diverging(pinch_path):
    """The pinch with a push no grasp survives: 1e5 N on the 60 g cube from 0.1 s."""
    scene = graspsim.load_scene(pinch_path)
    scene.set("/forces", [{"object": "cube", "start_s": 0.1, "end_s": 0.2, "force_n": [1e5, 0, 0]}])
    return scene


def test_a_run_that_stops_early_says_why_as_the_program_does(pinch_path, program, scratch):
    scene = diverging(pinch_path)
    result = graspsim.run(scene, duration_s=0.5)
    assert result.ticks == 101  # the tick at 0.1 s saw the cube leave at 1667 m/s
    assert "\"cube\") diverged" in result.error
    path = scratch / "diverging.json"
    path.write_text(json.dumps(scene.to_dict()))
    cli = subprocess.run([program, "run", str(path), "--no-frames", "--no-plots", "--out", str(scratch / "out"), "--duration", "0.5"],
                         capture_output=True, text=True)
    assert cli.returncode == 1
    assert result.error in cli.stderr


def test_a_session_tick_that_diverges_raises(pinch_path):
    session = graspsim.Session(diverging(pinch_path))
    far = np.array([[0.0, -0.045, 0.09], [0.0, 0.045, 0.09]])  # the fingers above, touching nothing
    for _ in range(100):
        session.tick(far)
    with pytest.raises(graspsim.SessionError, match="diverged"):
        session.tick(far)
    assert session.tick_index == 101
