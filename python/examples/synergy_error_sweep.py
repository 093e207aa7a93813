#!/usr/bin/python3
"""Fingertip error against the number of synergies (1 to 15), over many pinch targets and both hands:
`graspsim hand evaluate` as a sweep of scenes (the seed paper's future work, section 5).

Each run is a scene: the hand of scenes/regression/sphere_pinch_{left,right}.json on n_z synergies, its
wrist following the pull as in every scene (gain 4 mm/N a tick; hand evaluate holds the palm still, but a
scene's hand on wrist gain 0 leaves its thumb 11.5 mm from the mean posture's own tip even on 15
synergies, so a still palm measures that offset, not the synergies), the thumb's and index's devices moving in 1 s
(minimum jerk) from the mean posture's tips to a pinch target and staying there 1 s; the error is the
larger of the two fingertips' distances to their proxies at the end (forces.csv's hand_error_m; in free
space a proxy is its device point). The targets are seeded: the pinch's centre within 1.5 cm of the
mean posture's, its aperture 2 to 8 cm along the thumb-index axis, each tip a further 1 cm at random
(hand evaluate draws the tips of random 20-joint postures, which needs the hand model; these are targets
a user gives instead). The right hand's targets are the left's mirrored (x -> -x).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/synergy_error_sweep.py [--targets 40] [--out docs/sweeps]
prints the table and writes OUT/synergy_error.csv and OUT/plots/*.png."""
import argparse
import copy
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
REGRESSION = os.path.join(SOURCE, "scenes", "regression")
CENTRE = (0.0, 0.0, 0.09)   # where sphere_pinch's hand has the midpoint of its mean posture's tips
MEAN_HALF_APERTURE = 0.03   # the mean posture's thumb-index distance is 6.06 cm (graspsim hand pose)
SEED = 20100627             # the seed of hand evaluate
END_S = 2.0


def pinch_targets(count, seed=SEED):
    """[(thumb, index)] in the left hand's world (m)."""
    import numpy as np
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        c = np.array(CENTRE) + rng.uniform(-0.015, 0.015, 3)
        half = rng.uniform(0.01, 0.04)
        thumb = c + [0.0, -half, 0.0] + rng.uniform(-0.01, 0.01, 3)
        index = c + [0.0, half, 0.0] + rng.uniform(-0.01, 0.01, 3)
        out.append(([float(v) for v in thumb], [float(v) for v in index]))
    return out


def base_scene(side):
    """sphere_pinch_<side> without its ball, two keyframes per finger to be set, and two expectations whose
    measures are the final fingertip errors."""
    import graspsim
    path = os.path.join(REGRESSION, f"sphere_pinch_{side}.json")
    d = copy.deepcopy(graspsim.load_scene(path).to_dict())
    d["name"] = f"pinch target, {side} hand"
    d["objects"] = [o for o in d["objects"] if o.get("name") == "table"]
    d["duration_s"] = END_S
    mirror = 1.0 if side == "left" else -1.0
    for f, sign in zip(d["fingers"], (-1.0, 1.0)):
        start = [CENTRE[0] * mirror, sign * MEAN_HALF_APERTURE, CENTRE[2]]
        f["device"]["trajectory"]["keyframes"] = [{"t_s": 0.0, "position_m": start}, {"t_s": 1.0, "position_m": start},
                                                  {"t_s": END_S, "position_m": start}]
    d["expect"] = [{"label": f"{n} fingertip error at the end", "quantity": f"{n}.hand_error_m", "over_s": [1.9, END_S],
                    "statistic": "final", "at_most": 1.0} for n in ("thumb", "index")]
    d.pop("expect_hash", None)
    return d, os.path.dirname(path)


def settings(targets, synergy_counts, side):
    mirror = 1.0 if side == "left" else -1.0
    out = []
    for n in synergy_counts:
        for thumb, index in targets:
            s = {"/hand/synergies": n}
            for f, p in ((0, thumb), (1, index)):
                for k in (1, 2):
                    s[f"/fingers/{f}/device/trajectory/keyframes/{k}/position_m"] = [mirror * p[0], p[1], p[2]]
            out.append(s)
    return out


def evaluate(targets, synergy_counts=range(1, 16), sides=("left", "right"), client=None, workers=0):
    """(rows, table): one row per run (side, synergies, target, thumb/index/max error in m), and per side
    and n_z the mean, median, 95th percentile and max of the max error in mm."""
    import pandas as pd
    from graspsim.sweep import sweep
    runs = []
    for side in sides:
        scene, folder = base_scene(side)
        df = sweep(scene, settings(targets, list(synergy_counts), side), client=client, workers=workers, folder=folder)
        bad = df[df["error"] != ""]
        if len(bad):
            raise RuntimeError(f"{side}: {len(bad)} runs failed, the first: {bad['error'].iloc[0]}")
        part = pd.DataFrame({"side": side, "synergies": df["/hand/synergies"],
                             "target": [k % len(targets) for k in range(len(df))],
                             "thumb_error_m": df["expect.0.measured"], "index_error_m": df["expect.1.measured"]})
        part["error_m"] = part[["thumb_error_m", "index_error_m"]].max(axis=1)
        runs.append(part)
    rows = pd.concat(runs, ignore_index=True)
    g = rows.groupby(["side", "synergies"])["error_m"]
    table = pd.DataFrame({"mean_mm": g.mean() * 1e3, "median_mm": g.median() * 1e3,
                          "p95_mm": g.quantile(0.95) * 1e3, "max_mm": g.max() * 1e3}).reset_index()
    return rows, table


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--targets", type=int, default=40)
    p.add_argument("--out", default=os.path.join(SOURCE, "docs", "sweeps"))
    p.add_argument("--jobs", type=int, default=None, help="workers of the local cluster (default one per core)")
    a = p.parse_args()
    from graspsim.sweep import default_workers, local_cluster
    from graspsim.sweep_plot import make_plots
    cluster, client = local_cluster(a.jobs or default_workers())
    try:
        rows, table = evaluate(pinch_targets(a.targets), client=client)
    finally:
        client.close()
        cluster.close()
    os.makedirs(a.out, exist_ok=True)
    table.to_csv(os.path.join(a.out, "synergy_error.csv"), index=False)
    print(f"{len(rows)} runs ({a.targets} pinch targets x 15 synergy counts x 2 hands); error = max(thumb, index), mm")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    make_plots(table, ["synergies", "side"], a.out, x="synergies", figures=["mean_mm", "median_mm", "p95_mm"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
