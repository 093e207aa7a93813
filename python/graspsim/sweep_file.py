"""SWEEP.json, the file `graspsim sweep` reads: the scene to sweep, the grid and what to plot.

    {"graspsim_sweep": 1,
     "scene": "slip.json",                                  # relative to this file, inside its folder
     "grid": {"/objects/1/mass_kg": [0.05, 0.1, 0.2]},       # or a list of settings
     "duration_s": 2.0,                                      # optional: every run's duration
     "plot": {"x": "/objects/1/mass_kg", "figures": ["objects.ball.max_lift_m"]}}   # optional

Every mistake is one line naming the file, the field and the fix (SweepFileError)."""
import json
import math
import os

from graspsim.sweep_grid import GridError, expand_grid

KEYS = {"graspsim_sweep", "scene", "grid", "duration_s", "plot", "description"}


class SweepFileError(ValueError):
    pass


def _fail(path, field, why):
    raise SweepFileError(f"{path}: {field}: {why}")


def scene_path(path, name):
    """The scene file `name` of the sweep file `path`: relative to its folder and inside it (by its real
    path, links resolved), as a scene's own files are kept to the scene's folder."""
    if not isinstance(name, str) or not name:
        _fail(path, "scene", "give the scene file's name, relative to this file's folder (e.g. \"slip.json\")")
    if "\0" in name:
        _fail(path, "scene", "a NUL byte in the name: give a plain relative file name")
    if os.path.isabs(name):
        _fail(path, "scene", f"{name!r} is an absolute path: name the scene relative to this file's folder")
    folder = os.path.realpath(os.path.dirname(os.path.abspath(path)))
    full = os.path.realpath(os.path.join(folder, name))
    if os.path.commonpath([folder, full]) != folder:
        _fail(path, "scene", f"{name!r} is outside this file's folder: put the scene beside the sweep file or below it")
    if not os.path.isfile(full):
        _fail(path, "scene", f"{name!r}: no such file in {folder}: check the name")
    return full


def read_sweep_file(path):
    """{"scene": real path, "settings": [...], "grid": ..., "duration_s": float or None, "plot": {...}}."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read(16 << 20)
    except OSError as e:
        raise SweepFileError(f"{path}: cannot read it: {e.strerror}") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        raise SweepFileError(f"{path}:{e.lineno}:{e.colno}: not JSON: {e.msg}") from None
    except UnicodeDecodeError:
        raise SweepFileError(f"{path}: not UTF-8 text: save it as UTF-8 JSON") from None
    if not isinstance(d, dict):
        raise SweepFileError(f"{path}: not a sweep: write an object {{\"graspsim_sweep\": 1, \"scene\": ..., \"grid\": ...}}")
    if d.get("graspsim_sweep") != 1:
        _fail(path, "graspsim_sweep", "missing or not 1: write \"graspsim_sweep\": 1 (the version of this format)")
    for key in d:
        if key not in KEYS:
            _fail(path, key, f"not a field of a sweep file: the fields are {', '.join(sorted(KEYS))}")
    scene = scene_path(path, d.get("scene"))
    if "grid" not in d:
        _fail(path, "grid", "missing: give {\"/pointer\": [values]} or [{\"/pointer\": value}, ...]")
    try:
        settings = expand_grid(d["grid"])
    except GridError as e:
        raise SweepFileError(f"{path}: {e}") from None
    duration = d.get("duration_s")
    if duration is not None and (not isinstance(duration, (int, float)) or isinstance(duration, bool)
                                 or not math.isfinite(duration) or duration <= 0):
        _fail(path, "duration_s", f"{duration!r} is not a positive number of seconds: give e.g. 1.0, or leave it out")
    plot = d.get("plot", {})
    if not isinstance(plot, dict):
        _fail(path, "plot", "write {\"x\": \"/pointer\", \"figures\": [\"column\", ...]} or leave it out")
    for key in plot:
        if key not in ("x", "figures"):
            _fail(path, f"plot.{key}", "not a field of plot: its fields are x and figures")
    pointers = list(settings[0]) if settings else []
    if "x" in plot and plot["x"] not in {p for s in settings for p in s}:
        _fail(path, "plot.x", f"{plot['x']!r} is not a pointer of the grid: give one of {', '.join(pointers)}")
    figures = plot.get("figures")
    if figures is not None and (not isinstance(figures, list) or not all(isinstance(f, str) and f for f in figures)):
        _fail(path, "plot.figures", "write a list of result columns, e.g. [\"objects.ball.max_lift_m\"]")
    return {"scene": scene, "settings": settings, "duration_s": duration, "plot": plot}
