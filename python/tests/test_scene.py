"""graspsim.load_scene, scene_from_dict, Scene.set/get/to_dict and their errors."""
import json

import pytest

import graspsim


def test_load_scene_reads_the_file(pinch_path):
    scene = graspsim.load_scene(pinch_path)
    with open(pinch_path) as f:
        doc = json.load(f)
    assert scene.to_dict() == doc
    assert list(scene.to_dict()) == list(doc)  # the file's key order is kept
    assert scene.name == doc["name"]
    assert scene.duration_s == doc["duration_s"]
    assert scene.finger_count == len(doc["fingers"])
    assert scene.object_count == len(doc["objects"])


def test_load_scene_missing_file_is_a_scene_error(scratch):
    with pytest.raises(graspsim.SceneError, match="nowhere.json"):
        graspsim.load_scene(str(scratch / "nowhere.json"))


def test_scene_error_is_a_value_error():
    assert issubclass(graspsim.SceneError, ValueError)


def test_scene_from_dict_equals_the_file(pinch_path):
    with open(pinch_path) as f:
        doc = json.load(f)
    scene = graspsim.scene_from_dict(doc)
    assert scene.to_dict() == doc
    assert scene.file == "<scene dict>"


def test_scene_from_dict_names_the_bad_field(pinch_path):
    with open(pinch_path) as f:
        doc = json.load(f)
    doc["objects"][1]["mass_kg"] = -1.0
    with pytest.raises(graspsim.SceneError, match="/objects/1/mass_kg"):
        graspsim.scene_from_dict(doc)


def test_scene_from_dict_refuses_a_value_json_has_not(pinch_path):
    with open(pinch_path) as f:
        doc = json.load(f)
    doc["duration_s"] = object()
    with pytest.raises(TypeError, match="/duration_s"):
        graspsim.scene_from_dict(doc)
    doc["duration_s"] = float("nan")
    with pytest.raises(ValueError, match="/duration_s"):
        graspsim.scene_from_dict(doc)


def test_scene_from_dict_keeps_files_in_its_folder(pinch_path, scratch):
    with open(pinch_path) as f:
        doc = json.load(f)
    doc["objects"][1]["shape"] = {"type": "mesh", "file": "../outside.glb"}
    with pytest.raises(graspsim.SceneError, match="/objects/1/shape/file"):
        graspsim.scene_from_dict(doc, folder=str(scratch))


@pytest.mark.parametrize(
    "pointer, value",
    [
        ("/objects/1/mass_kg", 0.25),
        ("/fingers/0/stiffness_n_per_m", 800.0),
        ("/duration_s", 7.5),
        ("/hand/synergies", 3),
        ("/objects/1/pose/position_m", [0.01, 0.0, 0.02]),
        ("/materials/plastic/static_friction", 0.6),
    ],
)
def test_set_changes_the_field(pinch_path, pointer, value):
    scene = graspsim.load_scene(pinch_path)
    scene.set(pointer, value)
    assert scene.get(pointer) == value
    if pointer == "/duration_s":
        assert scene.duration_s == value


@pytest.mark.parametrize(
    "pointer, value, words",
    [
        ("/objects/1/mass_kg", -0.1, "/objects/1/mass_kg"),
        ("/fingers/0/stiffness_n_per_m", "stiff", "/fingers/0/stiffness_n_per_m"),
        ("/duration_s", -1.0, "/duration_s"),
        ("/duration_s", 0.5, "/expect/0/over_s/1: expected a time within the scene's duration_s"),
        ("/hand/synergies", 0, "/hand/synergies"),
        ("/objects/1/material", "unobtainium", "/objects/1/material"),
        ("/objets/1/mass_kg", 1.0, "no /objets"),
        ("/objects/7/mass_kg", 1.0, "no /objects/7"),
        ("/objects/x", 1.0, "index it by a number"),
        ("objects", 1.0, "not a JSON pointer"),
        ("", 1.0, "the whole scene"),
    ],
)
def test_set_refuses_with_the_loaders_error_and_keeps_the_scene(pinch_path, pointer, value, words):
    scene = graspsim.load_scene(pinch_path)
    before = scene.to_dict()
    with pytest.raises(graspsim.SceneError, match=words) as e:
        scene.set(pointer, value)
    assert "\n" not in str(e.value)  # one line
    assert scene.to_dict() == before


def test_set_error_names_the_file(pinch_path):
    scene = graspsim.load_scene(pinch_path)
    with pytest.raises(graspsim.SceneError, match="cube_pinch_left.json"):
        scene.set("/objects/1/mass_kg", -0.1)


def test_get_missing_field_is_a_key_error(pinch_path):
    with pytest.raises(KeyError):
        graspsim.load_scene(pinch_path).get("/objects/1/no_such_field")


def test_copy_is_independent(pinch_path):
    scene = graspsim.load_scene(pinch_path)
    other = scene.copy()
    other.set("/duration_s", 7.5)
    assert scene.duration_s == 8.0 and other.duration_s == 7.5


def test_a_pickled_scene_runs_as_the_original(pinch_path):
    import pickle

    scene = graspsim.load_scene(pinch_path)
    scene.set("/objects/1/mass_kg", 0.05)
    back = pickle.loads(pickle.dumps(scene))
    assert back.to_dict() == scene.to_dict() and back.file == scene.file and back.folder == scene.folder
    assert graspsim.run(back, duration_s=1.0).state_hash == graspsim.run(scene, duration_s=1.0).state_hash
