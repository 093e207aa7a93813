"""`cmake --install --component python` gives a package that imports and runs outside the build."""
import os
import pathlib
import subprocess
import sys

import pytest

BUILD = os.environ.get("GRASPSIM_BUILD_DIR")
INSTALL_DIR = os.environ.get("GRASPSIM_PYTHON_INSTALL_DIR")


@pytest.mark.skipif(not BUILD or not INSTALL_DIR, reason="run by CTest, which names the build tree")
def test_installed_package_imports_and_runs(scratch, pinch_path):
    env = dict(os.environ, DESTDIR=str(scratch))
    subprocess.run(["cmake", "--install", BUILD, "--component", "python"], check=True, capture_output=True, env=env)
    site = scratch / pathlib.Path(INSTALL_DIR).relative_to("/")
    installed = {p.name.split(".")[0] for p in (site / "graspsim").iterdir() if p.suffix in (".py", ".so")}
    assert {"__init__", "_core", "sweep", "sweep_cli"} <= installed, installed
    code = ("import graspsim, sys; r = graspsim.run(graspsim.load_scene(sys.argv[1]), duration_s=0.1); "
            "print(graspsim.__file__); print(r.state_hash)")
    out = subprocess.run([sys.executable, "-c", code, pinch_path], check=True, capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=str(site)), cwd=str(scratch)).stdout.split()
    assert out[0] == str(site / "graspsim" / "__init__.py")
    import graspsim

    assert int(out[1]) == graspsim.run(graspsim.load_scene(pinch_path), duration_s=0.1).state_hash
