#!/usr/bin/python3
"""The slip threshold over a grid of mass x friction, found by bisection, against m g / (2 mu).

A ball of mass m is pinched by thumb and index (the scene scenes/regression/slip_just_above_threshold.json),
lifted with a firm squeeze, then the squeeze is eased to f times F* = m g / (2 mu) per finger: each
contact normal is horizontal, so the two tangential forces carry the weight, m g / 2 each, and a contact
sticks while m g / 2 <= mu F_n. The finger is a spring k on its device point, so the eased squeeze is a
device depth of f F* / k. Per (m, mu) the measured threshold is the f at which the ball stops being held,
found by bisection on f: each round is one sweep of every grid point's midpoint (a list of settings), the
rounds in turn. The ratio f* is 1 when the simulator recovers the closed form.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/slip_threshold_sweep.py [--out docs/sweeps] [--jobs N]
prints the table and writes OUT/slip_threshold.csv and OUT/plots/threshold_ratio.png."""
import argparse
import os
import sys

G = 9.81
K = 1000.0          # the scene's finger stiffness, N/m
HALF_GAP = 0.028    # ball radius + finger radius: the device's distance from the ball's centre at zero squeeze
DYNAMIC_SHARE = 0.875  # mu_d = 0.875 mu_s, as the scene's 0.7 / 0.8
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(SOURCE, "scenes", "regression", "slip_just_above_threshold.json")
LIFTED = {"label": "the ball still 4.5 cm up at the end", "quantity": "ball.lift_m", "over_s": [5.2, 6.5],
          "statistic": "min", "at_least": 0.045}


def base_scene():
    """The scene as a dict, with an expectation more: its "held" (the ball within 0.1 mm of the fingers from
    5.2 s) also passes when the ball has dropped and lies still on the table, so held = that and lifted."""
    import graspsim
    d = graspsim.load_scene(SCENE).to_dict()
    d["expect"].append(LIFTED)
    d.pop("expect_hash", None)
    return d


def held(df):
    """Per row: the scene's "held" and the appended LIFTED (the last expectation) both passed."""
    last = max(int(c.split(".")[1]) for c in df.columns if c.startswith("expect.") and c.endswith(".passed"))
    return list(df["expect.0.passed"].astype(bool) & df[f"expect.{last}.passed"].astype(bool))


def setting(mass, mu, factor):
    """The scene's changes for one point: the mass, both materials' friction (the pair's mu is their
    geometric mean, so both at mu), the firm squeeze 3 F* (keyframes 2-5) and the eased f F* (6-7)."""
    depth = mass * G / (2 * mu) / K
    s = {"/objects/1/mass_kg": mass}
    for m in ("plastic", "skin"):
        s[f"/materials/{m}/static_friction"] = mu
        s[f"/materials/{m}/dynamic_friction"] = DYNAMIC_SHARE * mu
    for finger, side in ((0, -1.0), (1, 1.0)):
        for k in range(2, 8):
            y = HALF_GAP - (3.0 if k < 6 else factor) * depth
            s[f"/fingers/{finger}/device/trajectory/keyframes/{k}/position_m/1"] = side * y
    return s


def find_thresholds(masses, mus, rounds=8, low=0.9, high=1.1, client=None, workers=0, log=None):
    """DataFrame of mass_kg, mu, threshold_ratio (f*, the bracket's midpoint), bracket_width, runs."""
    import pandas as pd
    from graspsim.sweep import sweep
    points = [(m, mu) for m in masses for mu in mus]
    scene, folder = base_scene(), os.path.dirname(SCENE)
    lo, hi = [low] * len(points), [high] * len(points)
    # the bracket: held at `high`, slipped at `low`, at every point
    ends = sweep(scene, [setting(m, mu, f) for f in (low, high) for m, mu in points], client=client, workers=workers,
                 folder=folder)
    if (ends["error"] != "").any():
        raise RuntimeError("a bracketing run failed: " + ends.loc[ends["error"] != "", "error"].iloc[0])
    n = len(points)
    for i in range(n):
        if held(ends)[i] or not held(ends)[n + i]:
            raise RuntimeError(f"point {points[i]}: not bracketed by f = {low} (slips) and {high} (holds)")
    for r in range(rounds):
        mids = [(a + b) / 2 for a, b in zip(lo, hi)]
        df = sweep(scene, [setting(m, mu, f) for (m, mu), f in zip(points, mids)], client=client, workers=workers,
                   folder=folder)
        if (df["error"] != "").any():
            raise RuntimeError("a run failed: " + df.loc[df["error"] != "", "error"].iloc[0])
        for i, h in enumerate(held(df)):
            if h:
                hi[i] = mids[i]
            else:
                lo[i] = mids[i]
        if log:
            print(f"round {r + 1} of {rounds}: bracket width {hi[0] - lo[0]:.2e}", file=log)
    rows = [{"mass_kg": m, "mu": mu, "threshold_ratio": (a + b) / 2, "bracket_width": b - a, "runs": 2 + rounds}
            for (m, mu), a, b in zip(points, lo, hi)]
    return pd.DataFrame(rows)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default=os.path.join(SOURCE, "docs", "sweeps"))
    p.add_argument("--jobs", type=int, default=None, help="workers of the local cluster (default one per core)")
    p.add_argument("--scheduler", default=None, help="a running Dask scheduler's address instead")
    a = p.parse_args()
    from distributed import Client
    from graspsim.sweep import default_workers, local_cluster
    from graspsim.sweep_plot import make_plots
    masses = [round(0.02 * 1.35 ** k, 5) for k in range(8)]   # 20 g to 163 g
    mus = [round(0.3 + 0.1 * k, 2) for k in range(8)]         # 0.3 to 1.0
    cluster = None
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        cluster, client = local_cluster(a.jobs or default_workers())
    try:
        df = find_thresholds(masses, mus, rounds=9, client=client, log=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    os.makedirs(a.out, exist_ok=True)
    df.to_csv(os.path.join(a.out, "slip_threshold.csv"), index=False)
    worst = (df["threshold_ratio"] - 1).abs().max()
    print(df.to_string(index=False))
    print(f"{len(df)} points, {int(df['runs'].sum())} runs: the largest |f* - 1| is {worst:.5f} "
          f"(bracket width {df['bracket_width'].max():.1e})")
    make_plots(df, ["mass_kg", "mu"], a.out, x="mass_kg", figures=["threshold_ratio"])
    return 0 if worst < 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
