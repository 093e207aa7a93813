"""graspsim.Session: compiled once, ticked from Python; the same ticks as graspsim.run for the same
device samples, and save/restore/hash."""
import numpy as np
import pytest

import graspsim

TICKS = 1500


@pytest.fixture(scope="module")
def recorded():
    """A run of the pinch and each tick's device positions (its scripted fingers: their map is the
    identity, so the recorded world points are the samples)."""
    from conftest import PINCH

    scene = graspsim.load_scene(str(PINCH))
    result = graspsim.run(scene, duration_s=TICKS * 1e-3)
    fingers = [n[: -len(".device_x_m")] for n in result.column_names if n.endswith(".device_x_m")]
    c = result.columns
    positions = np.stack([np.stack([c[f + ".device_x_m"], c[f + ".device_y_m"], c[f + ".device_z_m"]], axis=1) for f in fingers],
                         axis=1)
    forces = np.stack([np.stack([c[f + ".force_x_n"], c[f + ".force_y_n"], c[f + ".force_z_n"]], axis=1) for f in fingers], axis=1)
    return scene, result, positions, forces


def test_ticks_from_python_are_the_runs_ticks(recorded):
    scene, result, positions, forces = recorded
    session = graspsim.Session(scene)
    assert session.finger_count == positions.shape[1] == 2
    for k in range(TICKS):
        commands = session.tick(positions[k])
        assert commands.shape == (2, 3) and commands.dtype == np.float64
        np.testing.assert_array_equal(commands, forces[k])
    assert session.tick_index == TICKS
    assert session.state_hash() == result.state_hash


def test_session_records_what_it_ticked(recorded):
    scene, result, positions, _ = recorded
    session = graspsim.Session(scene)
    for k in range(100):
        session.tick(positions[k].tolist())  # a list works as an array does
    cols = session.columns
    assert list(cols) == result.column_names
    for name in result.column_names:
        np.testing.assert_array_equal(cols[name], result.columns[name][:100])
    assert not cols["t_s"].flags.writeable
    assert cols["t_s"].base is session  # a view on the session's recording, which it keeps alive


def test_save_restore_gives_the_uninterrupted_hash(recorded):
    scene, result, positions, _ = recorded
    session = graspsim.Session(scene)
    half = TICKS // 2
    for k in range(half):
        session.tick(positions[k])
    saved = session.save()
    assert isinstance(saved, bytes)
    hash_at_save = session.state_hash()
    for k in range(half, TICKS):
        session.tick(positions[k])
    assert session.state_hash() == result.state_hash
    session.restore(saved)
    assert session.tick_index == half and session.state_hash() == hash_at_save
    for k in range(half, TICKS):
        session.tick(positions[k])
    assert session.state_hash() == result.state_hash


def test_reset_goes_back_to_the_start(recorded):
    scene, _, positions, _ = recorded
    session = graspsim.Session(scene)
    start = session.state_hash()
    session.tick(positions[0])
    assert session.state_hash() != start
    session.reset()
    assert session.tick_index == 0


def test_restore_refuses_other_bytes(recorded):
    session = graspsim.Session(recorded[0])
    with pytest.raises(ValueError, match="not a saved graspsim session"):
        session.restore(b"not a save")


@pytest.mark.parametrize("bad", [np.zeros((3, 3)), np.zeros((2, 2)), np.zeros(6), [[0.0, 0.0, 0.0]]])
def test_tick_refuses_a_wrong_shape(recorded, bad):
    session = graspsim.Session(recorded[0])
    with pytest.raises(ValueError, match=r"\(2, 3\)"):
        session.tick(bad)
    assert session.tick_index == 0


def test_tick_refuses_what_is_not_numbers(recorded):
    session = graspsim.Session(recorded[0])
    with pytest.raises((TypeError, ValueError)):
        session.tick([["a", "b", "c"], ["d", "e", "f"]])


def test_tick_refuses_wrong_buttons(recorded):
    session = graspsim.Session(recorded[0])
    with pytest.raises(ValueError, match="button masks"):
        session.tick(np.zeros((2, 3)), buttons=[0])


def test_a_refused_tick_raises_session_error(recorded):
    session = graspsim.Session(recorded[0])
    bad = np.zeros((2, 3))
    bad[1, 2] = np.nan
    with pytest.raises(graspsim.SessionError):
        session.tick(bad)
    assert issubclass(graspsim.SessionError, RuntimeError)


def test_session_refuses_what_is_not_a_scene():
    with pytest.raises(TypeError):
        graspsim.Session({"graspsim_scene": 1})


def _wrist_scene():
    """The index on a scripted device and the palm on a wrist device ("wrist_from": {"device"})."""
    return {"graspsim_scene": 1, "duration_s": 0.1, "gravity_m_per_s2": [0, 0, 0], "objects": [],
            "hand": {"side": "right", "synergies": 6,
                     "wrist_from": {"device": {"backend": "scripted", "trajectory": "still",
                                               "map": {"scale": 2.0, "offset_m": [0.0, 0.0, 0.1]}}}},
            "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "still"}}]}


def test_a_wrist_device_is_one_more_row_of_the_ticks_samples_and_commands():
    session = graspsim.Session(graspsim.scene_from_dict(_wrist_scene()))
    assert session.finger_count == 1 and session.device_count == 2
    commands = session.tick([[0.0, 0.1, 0.05], [0.01, 0.0, 0.0]])
    assert commands.shape == (2, 3)
    np.testing.assert_array_equal(commands[1], [0.0, 0.0, 0.0])  # the wrist is sent no force
    # the wrist's row moves the palm, so the hand and the hash: another row, another state
    same = graspsim.Session(graspsim.scene_from_dict(_wrist_scene()))
    same.tick([[0.0, 0.1, 0.05], [0.01, 0.0, 0.0]])
    other = graspsim.Session(graspsim.scene_from_dict(_wrist_scene()))
    other.tick([[0.0, 0.1, 0.05], [0.02, 0.0, 0.0]])
    assert same.state_hash() == session.state_hash() != other.state_hash()
    with pytest.raises(ValueError, match=r"the scene has 2 devices \(the haptic fingers, then the wrist\)"):
        session.tick([[0.0, 0.1, 0.05]])
