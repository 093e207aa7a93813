"""graspsim.sweep through a real dask-scheduler and two dask-worker processes on 127.0.0.1."""
import os
import signal

from conftest import need_module, slip_scene_path

need_module()

from graspsim.sweep import sweep  # noqa: E402

MASS = "/objects/1/mass_kg"


def _same(a, b):
    cols = [c for c in a.columns if c != "wall_s"]
    return a[cols].equals(b[cols])


def test_two_workers_give_the_serial_rows(dask_processes):
    grid = {MASS: [0.03, 0.045, 0.06, 0.075], "/materials/skin/static_friction": [0.8, 1.0]}
    serial = sweep(slip_scene_path(), grid, workers=0)
    client = dask_processes.client(2)
    try:
        info = {}
        two = sweep(slip_scene_path(), grid, client=client, batch_size=1, info=info)
        assert info["workers"] == 2
        ran_on = client.run(os.getpid)  # both processes of the cluster are there, and ran work
        assert len(ran_on) == 2
    finally:
        client.close()
    assert (serial["error"] == "").all()
    # each mass changes the run; friction only where the ball slides (a stuck contact never reads mu)
    assert serial.groupby(MASS)["state_hash"].first().nunique() == 4
    assert _same(two, serial)


def test_a_worker_killed_mid_sweep_loses_no_finished_row(dask_processes):
    masses = [round(0.03 + 0.001 * k, 4) for k in range(40)]
    grid = [{MASS: m} for m in masses]
    client = dask_processes.client(2)
    victims = [w for w in dask_processes.workers if w.poll() is None]
    seen, killed = [], []

    def on_rows(rows):
        seen.extend(rows)
        if not killed:  # the first batch is back: the other batches are queued or running on both workers
            os.kill(victims[1].pid, signal.SIGKILL)
            killed.append(victims[1].pid)

    try:
        df = sweep(slip_scene_path(), grid, client=client, batch_size=2, on_rows=on_rows)
        left = len(client.scheduler_info()["workers"])
    finally:
        client.close()
    assert killed and victims[1].wait(timeout=10) == -signal.SIGKILL
    assert left == 1
    serial = sweep(slip_scene_path(), grid, workers=0)
    assert len(df) == 40 and (df["error"] == "").all()
    assert _same(df, serial)
