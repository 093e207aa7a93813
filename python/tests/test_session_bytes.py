"""Session.save() bytes restore in another process: a Session saved half-way in one python, restored in
a new Session of the same scene in another, makes the rest of the run's rows (forces.csv's numbers) to
the bit; bytes of another scene, another version or cut short are refused in one line."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import graspsim

TICKS = 1500
HALF = 700

# Saves a Session of the scene at tick HALF, in a python of its own: argv scene.json folder positions.npy half out
CHILD = """
import json, sys
import numpy as np
import graspsim
scene = graspsim.scene_from_dict(json.load(open(sys.argv[1])), folder=sys.argv[2])
positions = np.load(sys.argv[3])
session = graspsim.Session(scene)
for k in range(int(sys.argv[4])):
    session.tick(positions[k])
open(sys.argv[5], "wb").write(session.save())
"""


def scene_of(kind):
    from conftest import SOURCE
    if kind == "pinch":
        return graspsim.load_scene(str(SOURCE / "scenes" / "regression" / "cube_pinch_left.json"))
    scene = graspsim.load_scene(str(SOURCE / "scenes" / "regression" / "sphere_pinch_left.json"))
    scene.set("/hand/contact", "whole")  # the whole hand's state is part of the save
    return scene


def device_points(result):
    fingers = [n[: -len(".device_x_m")] for n in result.column_names if n.endswith(".device_x_m")]
    c = result.columns
    return np.stack([np.stack([c[f + ".device_x_m"], c[f + ".device_y_m"], c[f + ".device_z_m"]], axis=1) for f in fingers],
                    axis=1)


@pytest.fixture(scope="module", params=["pinch", "whole_hand"])
def uninterrupted(request):
    scene = scene_of(request.param)
    result = graspsim.run(scene, duration_s=TICKS * 1e-3)
    assert result.error is None
    return scene, result, device_points(result)


def save_in_another_process(scene, positions, scratch):
    scene_file, points, out = scratch / "scene.json", scratch / "positions.npy", scratch / "saved.bin"
    scene_file.write_text(json.dumps(scene.to_dict()))
    np.save(points, positions)
    subprocess.run([sys.executable, "-c", CHILD, str(scene_file), scene.folder, str(points), str(HALF), str(out)],
                   check=True, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    return out.read_bytes()


def test_bytes_saved_in_one_process_continue_in_another(uninterrupted, scratch):
    scene, result, positions = uninterrupted
    saved = save_in_another_process(scene, positions, scratch)
    session = graspsim.Session(graspsim.scene_from_dict(scene.to_dict(), folder=scene.folder))
    session.restore(saved)
    assert session.tick_index == HALF
    for k in range(HALF, TICKS):
        session.tick(positions[k])
    rows = session.columns
    for name in result.column_names:  # every number of forces.csv's rows after the save, to the bit
        np.testing.assert_array_equal(rows[name], result.columns[name][HALF:], err_msg=name)
    assert session.state_hash() == result.state_hash


def test_restored_bytes_hash_as_saved(uninterrupted):
    scene, _, positions = uninterrupted
    a, b = graspsim.Session(scene), graspsim.Session(scene)
    for k in range(HALF):
        a.tick(positions[k])
    b.restore(a.save())
    assert b.state_hash() == a.state_hash() and b.tick_index == a.tick_index == HALF


def test_restore_refuses_bytes_of_another_scene(uninterrupted):
    scene = uninterrupted[0]
    other = scene.copy()
    other.set("/objects/1/mass_kg", 0.123)
    with pytest.raises(ValueError, match="another scene"):
        graspsim.Session(scene).restore(graspsim.Session(other).save())


def test_restore_refuses_another_version_and_cut_bytes(uninterrupted):
    session = graspsim.Session(uninterrupted[0])
    saved = session.save()
    version = bytearray(saved)
    version[8] ^= 0x7f  # the version follows the 8-byte magic
    with pytest.raises(ValueError, match="format version"):
        session.restore(bytes(version))
    with pytest.raises(ValueError, match="truncated"):
        session.restore(saved[:-8])
    with pytest.raises(ValueError, match="not a saved graspsim session"):
        session.restore(b"not a save at all, but long enough to hold a header's forty bytes")
    damaged = bytearray(saved)
    damaged[80] ^= 0x01  # in sim's section: the first body's x (header 40, length 8, sim's magic, count, step, time)
    with pytest.raises(ValueError, match="damaged"):
        session.restore(bytes(damaged))
    assert session.state_hash() == graspsim.Session(uninterrupted[0]).state_hash()  # left as it was
