"""Parameter sweeps of a scene on Dask distributed: graspsim.sweep(scene, grid, client=None).

Each setting of the grid is one run of the scene with some of its fields changed (JSON pointers,
as Scene.set takes them); the rows come back as a pandas DataFrame, one per setting, in the order
of the grid. A run is deterministic (same inputs, same bits), so a row does not depend on which
worker ran it, on how many there were, or on whether Dask ran it at all (workers=0: in this
process). Settings are sent in batches: Dask's cost per task (scheduling, a round trip, pickling)
is about a millisecond, while a one-second scene runs in a few; a batch holds enough runs that this
cost stays under 5 % of the batch (measured at the start of a sweep whose runs are short enough for it
to matter, see _batch_size and _needs_measuring)."""
import copy
import math
import os
import time

from graspsim.sweep_grid import apply_setting, expand_grid
from graspsim.sweep_rows import error_row, result_row, rows_to_frame

OVERHEAD_SHARE = 0.05  # Dask's cost per batch at most this share of the batch's runs
BALANCE = 4            # batches per worker: the last to finish keeps the others idle for at most a quarter of a share
# More than Dask was ever measured to spend on a task (3 ms on a quiet machine, 13 ms at load average
# 22 on 2 cores): when batches of an even share keep even this under OVERHEAD_SHARE, the sweep does
# not measure Dask's cost. The measurement is some 170 empty tasks on 2 workers: 0.8 s, a sixth of a
# 200-run sweep's wall time on 2 workers, spent before any run.
ASSUMED_TASK_COST_S = 0.03


def _scene_source(scene, folder):
    """(dict, folder) that a worker rebuilds the scene from: a path, a dict or a Scene."""
    import graspsim
    if isinstance(scene, (str, os.PathLike)):
        path = os.fspath(scene)
        d = graspsim.load_scene(path).to_dict()
        return d, folder if folder is not None else os.path.dirname(os.path.abspath(path))
    if isinstance(scene, dict):
        return scene, folder if folder is not None else "."
    d = scene.to_dict()
    return d, folder if folder is not None else getattr(scene, "folder", ".")


def run_setting(scene_dict, folder, index, setting, duration_s=None):
    """One task: the scene with `setting` applied, run offline; its row. A scene error (a value the loader
    refuses, as Scene.set would) or a run that stopped early (a refused tick) is a row with its `error`,
    not an exception."""
    import graspsim
    started = time.perf_counter()
    try:
        # the whole setting into a copy of the dict, read by the scene loader once (apply_setting)
        scene = graspsim.scene_from_dict(apply_setting(copy.deepcopy(scene_dict), setting), folder)
        result = graspsim.run(scene, duration_s=duration_s)
    except Exception as e:  # a row that says why, so that one bad setting does not lose the sweep
        return error_row(index, setting, f"{type(e).__name__}: {e}", time.perf_counter() - started)
    return result_row(index, setting, result, time.perf_counter() - started)


def run_batch(scene_dict, folder, batch, duration_s=None):
    """A Dask task: several settings [(index, setting)], run one after the other."""
    return [run_setting(scene_dict, folder, i, s, duration_s) for i, s in batch]


def _noop(x):
    return x


def _dask_overhead_s(client, workers):
    """What one more task costs the cluster beyond its work: bursts of empty tasks of two sizes, submitted
    at once (as a sweep submits its batches), the difference of their wall times over the difference of
    their sizes, times the workers that shared them (a burst's fixed round trip cancels). The median of
    three."""
    def burst(n, tag):
        started = time.perf_counter()
        client.gather(client.map(_noop, [(tag, i) for i in range(n)], pure=False))
        return time.perf_counter() - started
    small, large = 4 * workers, 24 * workers
    samples = sorted(max(0.0, (burst(large, 2 * t) - burst(small, 2 * t + 1)) / (large - small) * workers) for t in range(3))
    return samples[1]


_DASK_COST_S = {}  # (scheduler address, workers) -> _dask_overhead_s: a cluster's cost per task, timed once


def _dask_cost_s(client, workers):
    """What one more task costs on this cluster of this many workers: timed by the first sweep that needs
    it, kept for the later sweeps on it (the bursts are some 170 empty tasks on 2 workers)."""
    key = (client.scheduler.address, workers)
    if key not in _DASK_COST_S:
        _DASK_COST_S[key] = _dask_overhead_s(client, workers)
    return _DASK_COST_S[key]


def _batch_size(task_s, overhead_s, count, workers):
    """Runs per batch: enough that overhead_s <= 5 % of the batch, and no fewer than an even share into
    BALANCE batches per worker (fewer tasks cost the one-process scheduler less; more would not balance
    better, the runs of a sweep taking much the same time); but never so many that a worker gets none."""
    need = math.ceil(overhead_s / (OVERHEAD_SHARE * max(task_s, 1e-6)))
    return max(1, min(max(need, _share(count, workers)), math.ceil(count / max(workers, 1))))


def _share(count, workers):
    """An even share of `count` runs into BALANCE batches per worker."""
    return math.ceil(count / (BALANCE * max(workers, 1)))


def _needs_measuring(task_s, count, workers):
    """Whether Dask's cost could decide the batch size: not when even ASSUMED_TASK_COST_S stays within
    OVERHEAD_SHARE of a batch of an even share."""
    return ASSUMED_TASK_COST_S > OVERHEAD_SHARE * task_s * _share(count, workers)


# Dask's periodic work that a sweep does not need, turned down in the LocalCluster sweep() starts: the
# workers' statistical profiler (a stack sample every 10 ms), the memory and system monitors (every
# 100 and 500 ms) and the event loops' health check (20 ms). Measured idle on a LocalCluster of 2: this
# process (scheduler and nannies) 27.5 -> 11.6 ms of CPU per second, the two workers 42.0 -> 8.3 ms,
# CPU the workers' runs get back on a 2-core machine.
QUIET_DASK = {
    "distributed.worker.profile.enabled": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.tick.interval": "500ms",
}


def local_cluster(workers):
    """(LocalCluster, Client): `workers` processes of one thread each, and no dashboard (its web
    server's periodic updates run in this process, on the cores the workers run on). Without distributed's
    MALLOC_TRIM_THRESHOLD_: its nanny sets it (65536) in every worker's environment, which fixes glibc's
    thresholds, so a run's recording buffers are mapped and unmapped anew on every run: a one-second
    scene took twice as long on a worker as in this process (sweep_throughput.py). The thread counts it
    sets (OMP, MKL, OpenBLAS at 1) stay. Dask's periodic work turned down (QUIET_DASK)."""
    import dask
    from distributed import Client, LocalCluster
    environ = {k: v for k, v in dask.config.get("distributed.nanny.pre-spawn-environ", {}).items()
               if k != "MALLOC_TRIM_THRESHOLD_"}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ, **QUIET_DASK}):
        # its HTTP server (health, metrics) on a free port, without the dashboard's pages
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               scheduler_kwargs={"dashboard": False})
    return cluster, Client(cluster)


def default_workers():
    """One worker per core this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def sweep(scene, grid, client=None, *, workers=None, duration_s=None, folder=None, batch_size=None, on_rows=None,
          info=None):
    """Runs `scene` once per setting of `grid` and returns a DataFrame, one row per setting.

    scene: a Scene, a scene dict (folder: where its files are, default ".") or a scene file's path.
    grid: {pointer: [values]} (the product of the lists, the first pointer varying slowest) or
      [{pointer: value, ...}, ...] (those settings). A pointer is a JSON pointer into the scene
      ("/objects/1/mass_kg", "/hand/synergies"), applied as Scene.set applies it (the whole setting,
      then the scene loader once): a bad field or value is that row's `error`.
    client: a distributed.Client (e.g. Client("tcp://host:8786")) to run on; None starts a
      LocalCluster of `workers` processes with one thread each (default one per core) and closes it.
    workers: with no client, the LocalCluster's size; 0 runs every setting here, one after the other.
    duration_s: overrides every run's duration.
    batch_size: runs per Dask task (default: measured, see the module's doc).
    on_rows(rows): called with each batch's rows as it arrives (progress, tests).
    info: a dict that receives what the sweep measured (task_s, overhead_s, batch_size, workers, wall_s).

    Columns: `task` (the setting's index), one per pointer, `error` (empty when the run completed),
    `state_hash` (16 hex digits, as expect_hash), `wall_s`, the summary's figures flattened with dots
    (`fingers.thumb.max_normal_force_n`, `objects.ball.max_lift_m`, `ticks`, `stopped.reason`), and per
    expectation k `expect.k.passed`, `expect.k.measured` (and `expect.k.measured_rad`), with
    `passed` (all of them); the labels are in df.attrs["expectations"]."""
    settings = expand_grid(grid)
    scene_dict, folder = _scene_source(scene, folder)
    tasks = list(enumerate(settings))
    started = time.perf_counter()
    measured = {"tasks": len(tasks)}
    if client is None and workers == 0:
        rows = []
        for i, s in tasks:
            rows.append(run_setting(scene_dict, folder, i, s, duration_s))
            if on_rows:
                on_rows(rows[-1:])
        measured.update(workers=0, batch_size=1, wall_s=time.perf_counter() - started)
        if info is not None:
            info.update(measured)
        return rows_to_frame(rows, settings)
    own = None
    if client is None:
        own = local_cluster(workers or default_workers())
        client = own[1]
    try:
        rows = _run_on(client, scene_dict, folder, tasks, duration_s, batch_size, on_rows, measured)
    finally:
        if own is not None:
            own[1].close()
            own[0].close()
    measured["wall_s"] = time.perf_counter() - started
    if info is not None:
        info.update(measured)
    return rows_to_frame(rows, settings)


def _run_on(client, scene_dict, folder, tasks, duration_s, batch_size, on_rows, measured):
    from distributed import as_completed
    workers = max(1, len(client.scheduler_info()["workers"]))
    rows = []
    if not tasks:
        return rows
    if batch_size is None:
        # the first setting, run here, times a task (and is the first row: the same bits as on a worker)
        first = run_setting(scene_dict, folder, *tasks[0], duration_s)
        rows.append(first)
        if on_rows:
            on_rows([first])
        tasks = tasks[1:]
        task_s = first["wall_s"]
        overhead_s = _dask_cost_s(client, workers) if _needs_measuring(task_s, len(tasks), workers) else None
        batch_size = _batch_size(task_s, overhead_s or 0.0, len(tasks), workers)
        measured.update(task_s=task_s, overhead_s=overhead_s)
    measured.update(workers=workers, batch_size=batch_size)
    [source] = client.scatter([scene_dict], broadcast=True, hash=False)
    batches = [tasks[k:k + batch_size] for k in range(0, len(tasks), batch_size)]
    # pure=False: every batch is its own task; a worker that dies takes none of the gathered rows with
    # it, and the scheduler runs its unfinished batches again elsewhere (distributed's allowed-failures)
    futures = {client.submit(run_batch, source, folder, b, duration_s, pure=False): b for b in batches}
    for future in as_completed(futures):
        batch = futures[future]
        try:
            got = future.result()
        except Exception as e:  # the batch failed on every try (e.g. it killed its worker each time)
            got = [error_row(i, s, f"{type(e).__name__}: {e}", 0.0) for i, s in batch]
        future.release()
        rows.extend(got)
        if on_rows:
            on_rows(got)
    return rows
