"""Shared by the graspsim tests: where the repository and the program are, and a short scene.

CTest sets PYTHONPATH to build/python and GRASPSIM_PROGRAM to build/scenes/graspsim
(python/CMakeLists.txt); run by hand, the build tree beside the sources is used.
"""
import os
import pathlib
import sys
import tempfile

import pytest

SOURCE = pathlib.Path(os.environ.get("GRASPSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD = SOURCE / "build"
if "GRASPSIM_PROGRAM" not in os.environ and str(BUILD / "python") not in sys.path:
    sys.path.insert(0, str(BUILD / "python"))

# Two fingers pinching a cube: contact, friction and the hand in well under a second of run.
PINCH = SOURCE / "scenes" / "regression" / "cube_pinch_left.json"


@pytest.fixture
def program():
    return os.environ.get("GRASPSIM_PROGRAM", str(BUILD / "scenes" / "graspsim"))


@pytest.fixture
def pinch_path():
    return str(PINCH)


@pytest.fixture
def scratch():
    """A folder of its own for each test (mkdtemp: never one an earlier run left files in)."""
    with tempfile.TemporaryDirectory(prefix="graspsim_py_") as d:
        yield pathlib.Path(d)
