"""A sweep's rows: one run's result (or its error) as a flat dict, and the rows as a DataFrame."""
import json

from graspsim.sweep_grid import pointer_columns

# summary keys that are not figures of the run: its wall time differs on every run, the rest is the
# same for every row (or, the expectations, has columns of its own)
_NOT_FIGURES = {"timing", "file", "scene", "expectations", "state_hash"}


def _flatten(prefix, value, out):
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else str(k), v, out)
    elif isinstance(value, list):
        if all(isinstance(v, (str, int, float, bool)) for v in value):
            out[prefix] = ";".join(str(v) for v in value)  # e.g. the objects a finger touched
    else:
        out[prefix] = value


def _cell(value):
    # a parameter that is a list or dict (a keyframe array) as its JSON text: one CSV cell, and equal
    # settings compare equal
    return json.dumps(value, sort_keys=True) if isinstance(value, (list, dict)) else value


def _base(index, setting, wall_s):
    row = {"task": index}
    for p, v in setting.items():
        row[p] = _cell(v)
    row["wall_s"] = wall_s
    return row


def error_row(index, setting, error, wall_s):
    row = _base(index, setting, wall_s)
    row["error"] = error
    return row


def run_error(summary):
    """Why a run stopped before its duration (a refused tick, a diverging body), or ""."""
    stopped = summary.get("stopped", {})
    reason, session = stopped.get("reason", "requested"), stopped.get("session", "")
    if reason == "requested" and not session:
        return ""
    return f"stopped early ({reason}): " + "; ".join(m for m in (stopped.get("message", ""), session) if m)


def result_row(index, setting, result, wall_s):
    summary = result.summary
    row = _base(index, setting, wall_s)
    row["error"] = run_error(summary)
    row["state_hash"] = f"{result.state_hash:016x}"
    figures = {}
    _flatten("", {k: v for k, v in summary.items() if k not in _NOT_FIGURES}, figures)
    row.update(figures)
    expectations = result.expectations
    row["passed"] = all(e.get("passed", False) for e in expectations)
    for k, e in enumerate(expectations):
        row[f"expect.{k}.passed"] = bool(e.get("passed", False))
        for key in ("measured", "measured_rad"):
            if key in e:
                row[f"expect.{k}.{key}"] = e[key]
    row["_labels"] = [e.get("label", "") for e in expectations]
    return row


def rows_to_frame(rows, settings):
    """The rows in task order; columns: task, the pointers, error, state_hash, then the figures."""
    import pandas as pd
    rows = sorted(rows, key=lambda r: r["task"])
    labels = next((r["_labels"] for r in rows if "_labels" in r), [])
    clean = [{k: v for k, v in r.items() if k != "_labels"} for r in rows]
    df = pd.DataFrame(clean)
    first = ["task"] + pointer_columns(settings) + ["error", "state_hash", "passed"]
    for c in first:
        if c not in df.columns:
            df[c] = "" if c in ("error", "state_hash") else None
    df["error"] = df["error"].fillna("")
    df = df[first + [c for c in df.columns if c not in first]]
    df.attrs["expectations"] = labels
    return df
