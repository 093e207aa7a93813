"""Shared by the sweep tests: the module (skipped when it is not built), the scenes, a Dask cluster of
real processes on 127.0.0.1."""
import os
import signal
import subprocess
import sys
import tempfile
import time

import pytest

SOURCE = os.environ.get("GRASPSIM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
REGRESSION = os.path.join(SOURCE, "scenes", "regression")
# CTest's SKIP_REGULAR_EXPRESSION (tests/sweep/CMakeLists.txt) reads this line: skipped, not failed
NOT_BUILT = "graspsim sweep tests: the Python module is not built (GRASPSIM_PYTHON off, e.g. a sanitized build): skipped"

try:
    import graspsim._core  # noqa: F401
    HAVE_MODULE = True
except ImportError:
    HAVE_MODULE = False


def pytest_terminal_summary(terminalreporter):
    if not HAVE_MODULE:
        terminalreporter.write_line(NOT_BUILT)


def need_module():
    """At the top of each test file: skips the file (not fails it) when the module is not built."""
    if not HAVE_MODULE:
        pytest.skip(NOT_BUILT, allow_module_level=True)


def slip_scene_path():
    return os.path.join(REGRESSION, "slip_just_above_threshold.json")


def _stop(proc, timeout=10):
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=timeout)


class DaskProcesses:
    """dask-scheduler and `workers` dask-worker processes (no nanny: the pid is the worker itself, so
    a test can kill it) on 127.0.0.1, the scheduler's address read from its scheduler file (no port to
    guess)."""

    def __init__(self, workers, folder):
        self.folder = folder
        self.file = os.path.join(folder, "scheduler.json")
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # the workers import graspsim as we do
        self.env = env
        py = sys.executable
        self.scheduler = subprocess.Popen(
            [py, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", self.file], cwd=folder, env=env, stdout=subprocess.DEVNULL, stderr=self._log("scheduler"))
        self.workers = []
        try:
            deadline = time.monotonic() + 60
            while not os.path.exists(self.file):
                if time.monotonic() > deadline or self.scheduler.poll() is not None:
                    raise RuntimeError("dask-scheduler did not start: see " + os.path.join(folder, "scheduler.log"))
                time.sleep(0.1)
            for k in range(workers):
                self.workers.append(subprocess.Popen(
                    [py, "-m", "distributed.cli.dask_worker", "--scheduler-file", self.file, "--nthreads", "1",
                     "--no-nanny", "--no-dashboard", "--host", "127.0.0.1", "--local-directory", folder,
                     "--death-timeout", "30"], cwd=folder, env=env, stdout=subprocess.DEVNULL,
                    stderr=self._log(f"worker{k}")))
        except BaseException:
            self.stop()
            raise

    def _log(self, name):
        return open(os.path.join(self.folder, name + ".log"), "wb")

    def client(self, workers):
        from distributed import Client
        c = Client(scheduler_file=self.file, timeout=60)
        c.wait_for_workers(workers, timeout=60)
        return c

    def stop(self):
        for w in self.workers:
            _stop(w)
        _stop(self.scheduler)


@pytest.fixture(scope="module")
def dask_processes():
    with tempfile.TemporaryDirectory(prefix="graspsim_dask_") as folder:
        procs = DaskProcesses(2, folder)
        try:
            yield procs
        finally:
            procs.stop()
