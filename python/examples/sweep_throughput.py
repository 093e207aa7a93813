#!/usr/bin/python3
"""Throughput of graspsim.sweep: 200 one-second scenes on 1 worker and on 2, side by side.

The scene is scenes/regression/sphere_pinch_left.json cut to 1 s (the hand, two fingers, a ball and the
table), its ball's mass varied over 200 values so that every run differs. Each trial runs the sweep on a
LocalCluster of 1 worker, then of 2 (the clusters are started before the clock and kept over the trials),
and in this process without Dask; the medians over the trials are printed with the load average.
Per-task overhead = (a sweep's wall time x its workers - the sum of its runs' own times) / runs, against
the median run's time. The CPU seconds each kind of process spent in a sweep (this one, which holds the
LocalCluster's scheduler and nannies; the workers) say where the time went whatever the load: this
process's CPU takes a core's share from the workers.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/sweep_throughput.py [--trials 3] [--tasks 200]
    (docs/sweeps.md: on a machine shared through the kernel's autogroups, nice within a group does not
    give the sweep the cores; it measures the share its group gets)"""
import argparse
import os
import resource
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scenes", "regression", "sphere_pinch_left.json")


def _cpu_s():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _cpu_of(client):
    """CPU seconds so far: (this process, the workers summed)."""
    if client is None:
        return _cpu_s(), 0.0
    return _cpu_s(), sum(client.run(_cpu_s).values())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=3)
    p.add_argument("--tasks", type=int, default=200)
    a = p.parse_args()
    from graspsim.sweep import local_cluster, sweep
    grid = {"/objects/1/mass_kg": [round(0.03 + 0.0002 * k, 6) for k in range(a.tasks)]}
    clusters = {}
    for n in (1, 2):
        clusters[n] = local_cluster(n)
    walls, overheads, cpus = {0: [], 1: [], 2: []}, {1: [], 2: []}, {0: [], 1: [], 2: []}
    task_s, batches, dask_s = [], {}, {}
    reference = None
    load_before = os.getloadavg()
    try:
        sweep(SCENE, {"/objects/1/mass_kg": [0.05, 0.06]}, client=clusters[1][1], duration_s=1.0)  # warm the workers
        sweep(SCENE, {"/objects/1/mass_kg": [0.05, 0.06]}, client=clusters[2][1], duration_s=1.0)
        for _ in range(a.trials):
            for n in (1, 2, 0):
                info = {}
                client = clusters[n][1] if n else None
                before = _cpu_of(client)
                df = sweep(SCENE, grid, client=client, workers=n, duration_s=1.0, info=info)
                after = _cpu_of(client)
                walls[n].append(info["wall_s"])
                cpus[n].append([b - a for a, b in zip(before, after)] + [df["wall_s"].sum()])
                if n:
                    overheads[n].append((info["wall_s"] * n - df["wall_s"].sum()) / len(df))
                    batches[n], dask_s[n] = info["batch_size"], info["overhead_s"]
                task_s.append(df["wall_s"].median())
                hashes = list(df["state_hash"])
                assert reference is None or hashes == reference, "a sweep's hashes differ from the first's"
                reference = hashes
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    load = os.getloadavg()
    med = {n: statistics.median(v) for n, v in walls.items()}
    t = statistics.median(task_s)
    print(f"{a.tasks} one-second scenes ({os.path.basename(SCENE)} cut to 1 s), median of {a.trials} trials, "
          f"nice {os.nice(0)}, {os.cpu_count()} cores; load average before {load_before[0]:.2f} {load_before[1]:.2f}, "
          f"after {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(f"  serial (no Dask): {med[0]:.3f} s; 1 worker: {med[1]:.3f} s; 2 workers: {med[2]:.3f} s; "
          f"speed-up 2 vs 1 workers: {med[1] / med[2]:.2f} x (trials: 1 worker {', '.join(f'{w:.3f}' for w in walls[1])}; "
          f"2 workers {', '.join(f'{w:.3f}' for w in walls[2])})")
    print(f"  a run: median {t * 1e3:.2f} ms; batches of {batches[1]} (1 worker) and {batches[2]} (2 workers)")
    for n in (1, 2):
        o = statistics.median(overheads[n])
        cost = "not measured (an even share suffices)" if dask_s[n] is None else f"{dask_s[n] * 1e3:.2f} ms"
        print(f"  {n} worker(s): overhead per task {o * 1e3:.3f} ms = {o / t * 100:.1f} % of a run "
              f"(an empty Dask task: {cost})")
    for n in (0, 1, 2):
        here, workers, runs = (statistics.median(c[k] for c in cpus[n]) for k in range(3))
        print(f"  CPU s per sweep, {n} worker(s): this process {here:.3f}, workers {workers:.3f}; "
              f"the runs' own wall time {runs:.3f}")
    print("  every sweep gave the same state hashes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
