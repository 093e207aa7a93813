#!/usr/bin/env python3
"""Writes the malformed scenes of the scene-error corpus and errors.txt, the list of what the
one-line error for each must contain. Each case is a small change to one valid scene."""
import copy
import json
import os

here = os.path.dirname(os.path.abspath(__file__))

BASE = {
    "graspsim_scene": 1,
    "duration_s": 0.2,
    "materials": {"rubber": {"static_friction": 0.9, "dynamic_friction": 0.8}},
    "objects": [
        {"name": "table", "shape": {"type": "plane"}},
        {"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "mass_kg": 0.05,
         "pose": {"position_m": [0, 0, 0.02]}, "material": "rubber"},
    ],
    "fingers": [
        {"finger": "index", "radius_m": 0.005,
         "device": {"backend": "scripted", "trajectory": {"keyframes": [{"t_s": 0, "position_m": [0, 0, 0.1]}]}}},
    ],
    "expect": [{"quantity": "ball.z_m", "at_s": 0.1, "at_least": 0.0}],
}


def change(edit):
    s = copy.deepcopy(BASE)
    edit(s)
    return s


def kinematic_without_path(s):
    ball = s["objects"][1]
    ball["motion"] = "kinematic"
    del ball["mass_kg"], ball["pose"]


def mesh(file):
    return change(lambda s: s["objects"].__setitem__(1, {"name": "thing", "shape": {"type": "mesh", "file": file}, "mass_kg": 0.1}))


CASES = [
    # (file, scene dict or raw text, expected text in the error)
    ("empty.json", "", "the file is empty"),
    ("not_json.json", '{"objects": [\n  {"name": "ball",\n}', "line 3, column 1: not valid JSON"),
    ("nan_literal.json", '{"objects": [], "duration_s": NaN}', "line 1, column 31: not valid JSON"),
    ("top_is_array.json", "[]", "/: expected an object"),
    ("missing_objects.json", {"duration_s": 1}, '/: missing key "objects"'),
    ("misspelt_key.json", change(lambda s: s.__setitem__("materails", s.pop("materials"))),
     '/materails: unknown key "materails" (did you mean "materials"?)'),
    ("string_radius.json", change(lambda s: s["objects"][1]["shape"].__setitem__("radius_m", "2 cm")),
     '/objects/1/shape/radius_m: expected a radius from 1e-5 to 10 m, found the string "2 cm"'),
    ("negative_mass.json", change(lambda s: s["objects"][1].__setitem__("mass_kg", -0.05)),
     "/objects/1/mass_kg: expected a mass from 1e-6 to 1e4 kg, found -0.05"),
    ("infinite_time_step.json", json.dumps(change(lambda s: s.__setitem__("time_step_s", 1e999))).replace("Infinity", "1e999"),
     "not valid JSON: number overflow parsing '1e999'"),
    ("unknown_shape.json", change(lambda s: s["objects"][1]["shape"].__setitem__("type", "sphear")),
     '"sphear" is not one of sphere, box, capsule, hull, plane, mesh (did you mean "sphere"?)'),
    ("unknown_material.json", change(lambda s: s["objects"][1].__setitem__("material", "rubbr")),
     '/objects/1/material: no material named "rubbr" (did you mean "rubber"?)'),
    ("duplicate_object.json", change(lambda s: s["objects"].append(copy.deepcopy(s["objects"][1]))),
     '/objects/2/name: a second object named "ball"'),
    ("object_named_like_a_finger.json", change(lambda s: s["objects"][1].__setitem__("name", "thumb")),
     'an object is named "thumb" like a finger'),
    ("flat_hull.json", change(lambda s: s["objects"][1].__setitem__(
        "shape", {"type": "hull", "points_m": [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]]})),
     '/objects/1 ("ball")'),
    ("too_few_hull_points.json", change(lambda s: s["objects"][1].__setitem__(
        "shape", {"type": "hull", "points_m": [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0]]})),
     "/objects/1/shape/points_m: expected an array of at least 4 points"),
    ("bad_quaternion.json", change(lambda s: s["objects"][1]["pose"].__setitem__("orientation", {"quaternion_wxyz": [1, 1, 0, 0]})),
     "/objects/1/pose/orientation/quaternion_wxyz: expected a unit quaternion"),
    ("dynamic_plane.json", change(lambda s: s["objects"][0].__setitem__("motion", "dynamic")),
     "/objects/0/motion: a plane is always static"),
    ("kinematic_without_path.json", change(kinematic_without_path),
     'missing key "path": a kinematic object moves along keyframes'),
    ("backwards_keyframes.json", change(lambda s: s["fingers"][0]["device"]["trajectory"]["keyframes"].append({"t_s": 0, "position_m": [0, 0, 0]})),
     "/fingers/0/device/trajectory/keyframes/1/t_s: expected a time later than the keyframe before"),
    ("missing_trajectory.json", change(lambda s: s["fingers"][0]["device"].pop("trajectory")),
     'missing key "trajectory": a scripted device needs one'),
    ("unknown_builtin_trajectory.json", change(lambda s: s["fingers"][0]["device"].__setitem__("trajectory", "zigzag")),
     "/fingers/0/device/trajectory: expected a built-in trajectory (still, press, square)"),
    ("duplicate_finger.json", change(lambda s: s["fingers"].append(copy.deepcopy(s["fingers"][0]))),
     '/fingers/1/finger: a second "index"'),
    ("unknown_finger.json", change(lambda s: s["fingers"][0].__setitem__("finger", "indx")),
     '"indx" is not one of thumb, index, middle, ring, pinky (did you mean "index"?)'),
    ("unknown_backend.json", change(lambda s: s["fingers"][0].__setitem__("device", {"backend": "falcn"})),
     '/fingers/0/device/backend: no backend "falcn" (did you mean "falcon"?)'),
    ("unknown_device_option.json", change(lambda s: s["fingers"][0].__setitem__("device", {"backend": "replay", "options": {"fiel": "x.gslog"}})),
     "/fingers/0/device/options/fiel: unknown option 'fiel' for backend replay (did you mean 'file'?)"),
    ("operator_options_on_scripted.json", change(lambda s: s["fingers"][0]["device"].__setitem__("operator", {"mass_kg": 0.1})),
     "/fingers/0/device/operator: \"operator\" (the virtual finger's impedance) is for the operator backend only"),
    ("expectation_unknown_quantity.json", change(lambda s: s["expect"][0].__setitem__("quantity", "ball.hieght_m")),
     '"ball" has no quantity "hieght_m"'),
    ("expectation_hand_share_without_whole.json", change(lambda s: s["expect"][0].__setitem__("quantity", "ball.hand_weight_share")),
     '"ball" has no quantity "hand_weight_share"'),
    ("expectation_unknown_subject.json", change(lambda s: s["expect"][0].__setitem__("quantity", "bal.z_m")),
     '"bal.z_m" names no haptic finger or object of this scene (did you mean "ball"?)'),
    ("expectation_hand_segment_without_whole_hand.json", change(lambda s: s["expect"][0].__setitem__("quantity", "hand.palm.depth_m")),
     '"hand.palm.depth_m": the hand\'s segments are recorded with whole-hand contact: add "hand": {"contact": "whole"}'),
    ("expectation_after_the_end.json", change(lambda s: s["expect"].__setitem__(0, {"held": "ball", "over_s": [0.1, 5]})),
     "/expect/0/over_s/1: expected a time within the scene's duration_s"),
    ("expectation_without_bound.json", change(lambda s: s["expect"][0].pop("at_least")),
     'missing key "at_least" or "at_most"'),
    ("scene_version_2.json", change(lambda s: s.__setitem__("graspsim_scene", 2)),
     "/graspsim_scene: expected the scene format version, 1, found 2"),
    ("simulation_unknown_solver.json", change(lambda s: s.__setitem__("simulation", {"contact_solver": "soft"})),
     '/simulation/contact_solver: "soft" is not one of rigid, soft_step (did you mean "soft_step"?)'),
    ("simulation_zero_iterations.json", change(lambda s: s.__setitem__("simulation", {"velocity_iterations": 0})),
     "/simulation/velocity_iterations: expected a count of velocity passes from 1 to 1000 (default 10), found 0"),
    ("simulation_substeps_with_rigid.json", change(lambda s: s.__setitem__("simulation", {"substeps": 8})),
     '/simulation/substeps: "substeps" is soft_step\'s: add "contact_solver": "soft_step"'),
    ("simulation_iterations_with_soft_step.json",
     change(lambda s: s.__setitem__("simulation", {"contact_solver": "soft_step", "velocity_iterations": 20})),
     '/simulation/velocity_iterations: "velocity_iterations" is the rigid solver\'s'),
    ("simulation_negative_static_speed.json", change(lambda s: s.__setitem__("simulation", {"static_friction_speed_m_per_s": -1e-3})),
     "/simulation/static_friction_speed_m_per_s: expected a sliding speed from 0 to 1 m/s (default 0.001), found -0.001"),
    ("simulation_coarse_tessellation.json", change(lambda s: s.__setitem__("simulation", {"tessellation_error_m": 0.01})),
     "/simulation/tessellation_error_m: spheres and capsules are felt on their exact surfaces, by contact and sim alike, so no tessellation error applies: remove the key"),
    ("contacts_unknown_object.json", change(lambda s: s.__setitem__("outputs", {"contacts": [["ball", "tabel"]]})),
     '/outputs/contacts/0/1: no object named "tabel" (did you mean "table"?)'),
    ("contacts_not_a_pair.json", change(lambda s: s.__setitem__("outputs", {"contacts": [["ball"]]})),
     "/outputs/contacts/0: expected a pair of object names"),
    ("contacts_with_itself.json", change(lambda s: s.__setitem__("outputs", {"contacts": [["ball", "ball"]]})),
     "/outputs/contacts/0/1: expected another object than the first"),
    ("contacts_twice.json", change(lambda s: s.__setitem__("outputs", {"contacts": [["ball", "table"], ["table", "ball"]]})),
     "/outputs/contacts/1: this pair is recorded already"),
    ("contacts_not_recorded.json", change(lambda s: s["expect"][0].__setitem__("quantity", "ball/table.normal_force_n")),
     '"ball/table" is no recorded contact: add ["ball", "table"] to "outputs"'),
    ("friction_cone_before_clamp_not_bool.json", change(lambda s: s["expect"].__setitem__(0, {"friction_cone": "all", "before_clamp": 1})),
     "/expect/0/before_clamp: expected true or false"),
    ("hand_contact_unknown.json", change(lambda s: s.__setitem__("hand", {"contact": "wholes"})),
     '/hand/contact: "wholes" is not one of fingertips, whole (did you mean "whole"?)'),
    ("hand_stiffness_without_whole.json", change(lambda s: s.__setitem__("hand", {"joint_stiffness_n_m_per_rad": 1.0})),
     '/hand/joint_stiffness_n_m_per_rad: "joint_stiffness_n_m_per_rad" is for "contact": "whole": add it, or remove the key'),
    ("hand_force_limit_zero.json", change(lambda s: s.__setitem__("hand", {"contact": "whole", "segment_force_limit_n": 0})),
     "/hand/segment_force_limit_n: expected a force from 0.01 to 1000 N, found 0"),
    ("hand_friction_negative.json", change(lambda s: s.__setitem__("hand", {"contact": "whole", "segment_friction": -0.1})),
     "/hand/segment_friction: expected a friction coefficient from 0 to 2, found -0.1"),
    ("hand_start_z_out_of_range.json", change(lambda s: s.__setitem__("hand", {"synergies": 6, "start": {"z": [3, 0, 0, 0, 0, 0]}})),
     "/hand/start/z puts joint thumb_tm_flex at"),
    ("expect_hash_upper_case.json", change(lambda s: s.__setitem__("expect_hash", "0123456789ABCDEF")),
     '/expect_hash: expected 16 lower-case hex digits, the state_hash of summary.json'),
    ("expect_hash_too_short.json", change(lambda s: s.__setitem__("expect_hash", "123abc")),
     '/expect_hash: expected 16 lower-case hex digits'),
    ("expect_hash_a_number.json", change(lambda s: s.__setitem__("expect_hash", 1234567890123456)),
     '/expect_hash: expected 16 lower-case hex digits'),
    ("mesh_missing.json", mesh("no_such_mesh.glb"), "no_such_mesh.glb': cannot open: No such file or directory"),
    ("mesh_is_a_directory.json", mesh("."), "is a directory, not a file"),
    # files a scene names stay in its folder (an absolute /dev/zero is refused before it is opened)
    ("mesh_is_dev_zero.json", mesh("/dev/zero"),
     "/objects/1/shape/file: the path \"/dev/zero\" is an absolute path: name the file relative to the scene's folder"),
    ("mesh_outside.json", mesh("../gltf_hostile/mesh/box_ok.glb"),
     "the path \"../gltf_hostile/mesh/box_ok.glb\" leaves the scene's folder"),
    ("mesh_symlink_outside.json", mesh("link_outside.glb"),
     "the path \"link_outside.glb\" leaves the scene's folder (through a symbolic link)"),
    ("parts_outside.json", change(lambda s: s["objects"].__setitem__(1, {"name": "thing", "mass_kg": 0.1, "shape": {
        "type": "mesh", "file": "good_box.glb", "convex_parts": "./../parts.json"}})),
     "/objects/1/shape/convex_parts: the path \"./../parts.json\" leaves the scene's folder"),
    ("trajectory_nul.json", change(lambda s: s["fingers"][0]["device"].__setitem__("trajectory", "tap\u0000.csv")),
     "/fingers/0/device/trajectory: the path \"tap?.csv\" holds a NUL byte"),
    ("replay_absolute.json", change(lambda s: s["fingers"][0].__setitem__("device", {"backend": "replay", "options": {"file": "/etc/passwd"}})),
     "/fingers/0/device/options/file: the path \"/etc/passwd\" is an absolute path"),
    ("mesh_empty.json", mesh("empty.glb"), "the mesh file is empty"),
    ("mesh_truncated.json", mesh("truncated.glb"),
     "truncated.glb: the .glb header gives a length of 848 bytes, the file has 748 (a truncated or padded file?)"),
    ("mesh_corrupt.json", mesh("corrupt.glb"), "corrupt.glb: a .glb of version 2052403211: only glTF 2.0 (.glb version 2) is read"),
    ("mesh_open.json", mesh("open_box.glb"), "open_box.glb: the mesh is not a closed surface"),
    ("mesh_flat.json", mesh("flat.glb"), "flat.glb: the mesh encloses no volume"),
    ("mesh_inside_out.json", mesh("inside_out.glb"), "inside_out.glb: the mesh is wound inside out"),
    ("wrist_unknown_key.json", change(lambda s: s.__setitem__("hand", {"wrist": {"rotation_gain": 0.5}})),
     '/hand/wrist/rotation_gain: unknown key "rotation_gain" (did you mean "rotation_gain_rad_per_n_m"?)'),
    ("wrist_twist_backwards.json", change(lambda s: s.__setitem__("hand", {"wrist": {"range_deg": {"twist": [30, 80]}}})),
     "/hand/wrist/range_deg/twist/0: expected a least twist from -180 to 0 deg"),
    ("wrist_negative_gain.json", change(lambda s: s.__setitem__("hand", {"wrist": {"rotation_gain_rad_per_n_m": -1}})),
     "/hand/wrist/rotation_gain_rad_per_n_m: expected a wrist rotation gain from 0 to 10"),
]


def main():
    # a link inside the corpus to a mesh outside it: the scene naming it must not open it
    link = os.path.join(here, "link_outside.glb")
    if os.path.lexists(link):
        os.remove(link)
    os.symlink("../gltf_hostile/mesh/box_ok.glb", link)
    lines = ["# The scene-error corpus (make_bad_scenes.py writes it): each argument given to",
             "# `graspsim run` must fail with exit status 2 and one line of error containing the text.",
             "# argument<TAB>expected text"]
    for name, scene, expected in CASES:
        with open(os.path.join(here, name), "w") as f:
            f.write(scene if isinstance(scene, str) else json.dumps(scene, indent=1) + "\n")
        lines.append(f"{name}\t{expected}")
    lines.append(f".\tis a directory, not a file")
    lines.append(f"/dev/zero\tscene file '/dev/zero': is not a regular file")
    with open(os.path.join(here, "errors.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")


main()
