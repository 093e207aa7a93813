#!/usr/bin/python3
"""The tick's cost from Python against the same tick from C++, side by side in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/tick_cost.py [--scene S] [--ticks N] [--block B]

Two Sessions of the scene go through the same ticks: one from Python, `session.tick(positions)`
timed around the call with time.perf_counter_ns (so with what a Python caller pays: the call,
the sample array's conversion, the commands' array, the timer); the other from C++ on the same
positions (`Session._time_ticks`, the steady clock around each tick() alone). They alternate in
blocks of B ticks so that both see the same machine load. The positions are a recorded run's
device points (its scripted fingers), so the ticks touch, squeeze and lift as the scene does.
Both sessions must end in the same state hash (checked). Prints median and p99 of each and
their differences, in microseconds.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

import graspsim

HERE = pathlib.Path(__file__).resolve().parents[2]


def device_positions(result):
    fingers = [n[: -len(".device_x_m")] for n in result.column_names if n.endswith(".device_x_m")]
    c = result.columns
    return np.ascontiguousarray(
        np.stack([np.stack([c[f + ".device_x_m"], c[f + ".device_y_m"], c[f + ".device_z_m"]], axis=1) for f in fingers], axis=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(HERE / "scenes" / "regression" / "cube_pinch_left.json"))
    ap.add_argument("--ticks", type=int, default=8000)
    ap.add_argument("--block", type=int, default=250)
    a = ap.parse_args()
    scene = graspsim.load_scene(a.scene)
    positions = device_positions(graspsim.run(scene, duration_s=a.ticks * 1e-3))
    ticks = positions.shape[0]
    rows = [positions[k] for k in range(ticks)]  # each tick's (n, 3) array, made before timing
    from_python, from_cpp = graspsim.Session(scene), graspsim.Session(scene)
    py_ns = np.empty(ticks, dtype=np.int64)
    cpp_ns = np.empty(ticks, dtype=np.int64)
    clock = time.perf_counter_ns
    tick = from_python.tick
    for start in range(0, ticks, a.block):
        end = min(ticks, start + a.block)
        for k in range(start, end):
            t0 = clock()
            tick(rows[k])
            py_ns[k] = clock() - t0
        cpp_ns[start:end] = from_cpp._time_ticks(positions[start:end])
    if from_python.state_hash() != from_cpp.state_hash():
        sys.exit("tick_cost: the two sessions ended in different states: the comparison is void")
    py_us, cpp_us = py_ns / 1e3, cpp_ns / 1e3
    med = [np.median(py_us), np.median(cpp_us)]
    p99 = [np.percentile(py_us, 99), np.percentile(cpp_us, 99)]
    print(f"scene {os.path.relpath(a.scene, HERE)}, {ticks} ticks, blocks of {a.block}, load average {os.getloadavg()[0]:.1f}")
    print(f"{'':>12} {'median_us':>10} {'p99_us':>10}")
    print(f"{'from C++':>12} {med[1]:10.2f} {p99[1]:10.2f}")
    print(f"{'from Python':>12} {med[0]:10.2f} {p99[0]:10.2f}")
    print(f"{'difference':>12} {med[0] - med[1]:10.2f} {p99[0] - p99[1]:10.2f}")
    print(f"state hash {from_python.state_hash():016x} (both)")


if __name__ == "__main__":
    main()
