"""`graspsim sweep SWEEP.json`: results.csv, the plots, and one line naming the field for each mistake."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import need_module, slip_scene_path

need_module()

import pandas as pd  # noqa: E402

from graspsim.sweep import sweep  # noqa: E402

MASS = "/objects/1/mass_kg"


def command():
    program = os.environ.get("GRASPSIM_PROGRAM")
    return [program, "sweep"] if program else [sys.executable, "-m", "graspsim.sweep_cli"]


def write_sweep(folder, body):
    shutil.copy(slip_scene_path(), os.path.join(folder, "slip.json"))
    path = os.path.join(folder, "sweep.json")
    with open(path, "w") as f:
        f.write(body if isinstance(body, str) else json.dumps(body))
    return path


def test_it_writes_the_rows_of_graspsim_sweep_and_a_plot_per_swept_figure(tmp_path):
    grid = {MASS: [0.04, 0.05, 0.06], "/materials/skin/static_friction": [0.8, 1.0]}
    path = write_sweep(tmp_path, {"graspsim_sweep": 1, "scene": "slip.json", "grid": grid, "duration_s": 6.5,
                                  "plot": {"figures": ["fingers.thumb.contact_s", "expect.1.measured"]}})
    out = tmp_path / "out"
    run = subprocess.run(command() + [path, "--out", str(out), "--jobs", "0"], capture_output=True, text=True, timeout=120)
    assert run.returncode in (0, 1), run.stderr  # 1: a row whose ball slipped fails the scene's expectation
    df = pd.read_csv(out / "results.csv", keep_default_na=False)
    direct = sweep(slip_scene_path(), grid, workers=0)
    assert list(df["state_hash"]) == list(direct["state_hash"])
    assert list(df[MASS]) == [0.04, 0.04, 0.05, 0.05, 0.06, 0.06]
    assert df["fingers.thumb.contact_s"].tolist() == direct["fingers.thumb.contact_s"].tolist()
    labels = pd.read_csv(out / "expectations.csv")
    assert labels["label"].iloc[0].startswith("ball moves < 0.1 mm")
    for name in ("fingers.thumb.contact_s", "expect.1.measured"):
        table = (out / "plots" / f"{name}.dat").read_text()
        assert table.count('"/objects/1/mass_kg"') == 2  # a line per friction, mass along x
        if shutil.which("gnuplot"):
            assert (out / "plots" / f"{name}.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("body, words", [
    ("{", "not JSON"),
    ({"scene": "slip.json", "grid": {MASS: [1]}}, "graspsim_sweep: missing or not 1"),
    ({"graspsim_sweep": 1, "scene": "../slip.json", "grid": {MASS: [1]}}, "scene: '../slip.json' is outside"),
    ({"graspsim_sweep": 1, "scene": "/etc/passwd", "grid": {MASS: [1]}}, "is an absolute path"),
    ({"graspsim_sweep": 1, "scene": "nope.json", "grid": {MASS: [1]}}, "no such file"),
    ({"graspsim_sweep": 1, "scene": "slip.json"}, "grid: missing"),
    ({"graspsim_sweep": 1, "scene": "slip.json", "grid": {MASS: []}}, "an empty list"),
    ({"graspsim_sweep": 1, "scene": "slip.json", "grid": {MASS: [1]}, "duration_s": -1}, "duration_s: -1 is not"),
    ({"graspsim_sweep": 1, "scene": "slip.json", "grid": {MASS: [1]}, "plot": {"x": "/m"}}, "plot.x: '/m' is not"),
    ({"graspsim_sweep": 1, "scene": "slip.json", "grid": {MASS: [1]}, "grdi": 1}, "grdi: not a field"),
])
def test_a_mistake_in_the_sweep_file_is_one_line_naming_the_field(tmp_path, body, words):
    path = write_sweep(tmp_path, body)
    run = subprocess.run(command() + [path, "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "sweep.json" in lines[0], run.stderr
    assert not (tmp_path / "out").exists()  # refused before anything was written or run
