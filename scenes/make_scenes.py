#!/usr/bin/env python3
"""Writes the scene library: examples/paper_demo_{left,right}.json (the built-in default) and every
scene of regression/, which `graspsim check scenes/regression` runs in the test suite. Each scene
is a small story with expectations whose bounds come from closed-form answers (the slip threshold
m g / (2 mu), the torsional limit sum(gamma f_n) with gamma = (2/3) mu a). Edit the numbers here
and run: python3 scenes/make_scenes.py"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
G = 9.81
MU = 0.8                 # plastic on skin: both 0.8, so the pair's mu (geometric mean) is 0.8
K = 1000.0               # coupling stiffness, N/m
FINGER_R = 0.008         # proxy radius: a fingertip pad
PATCH_A = 0.005          # soft-finger patch radius (uniform pressure): gamma = (2/3) mu a

MATERIALS = {
    "table": {"static_friction": 0.5, "dynamic_friction": 0.4},
    "plastic": {"static_friction": MU, "dynamic_friction": 0.7},
    "skin": {"static_friction": MU, "dynamic_friction": 0.7, "torsion_patch": {"pressure": "uniform", "radius_m": PATCH_A}},
}
TABLE = {"name": "table", "shape": {"type": "plane", "half_size_m": 1.0}, "material": "table", "colour": "#8a6f4e"}


def finger(name, keyframes, damping=8.0, torsion_damping=0.0002):
    return {"finger": name, "radius_m": FINGER_R, "stiffness_n_per_m": K, "damping_ns_per_m": damping, "material": "skin",
            "torsion": {"stiffness_n_m_per_rad": 0.05, "damping_n_m_s_per_rad": torsion_damping},
            "device": {"backend": "scripted", "trajectory": {"interpolation": "minimum_jerk", "keyframes": keyframes}}}


def keyframes(path, side, mirror=1.0):
    """path: [(t, x, z, half_gap)]; the finger on `side` (-1 thumb, +1 index) at y = side * half_gap."""
    return [{"t_s": round(t, 4), "position_m": [round(mirror * x, 6), round(side * h, 6), round(z, 6)]} for t, x, z, h in path]


def pinch_path(t0, x, half, squeeze_m, lift, hold_s, z_centre=None, open_gap=0.045, above=0.09, release=True):
    """Approach from above, squeeze the object of half width `half` at height z_centre, lift, hold."""
    zc = half if z_centre is None else z_centre
    apart = half + FINGER_R - squeeze_m
    p = [(t0, x, above, open_gap), (t0 + 1.0, x, zc, open_gap), (t0 + 1.8, x, zc, apart), (t0 + 2.3, x, zc, apart),
         (t0 + 3.5, x, zc + lift, apart), (t0 + 3.5 + hold_s, x, zc + lift, apart)]
    if release:
        t = t0 + 3.5 + hold_s
        p += [(t + 1.2, x, zc, apart), (t + 1.7, x, zc, open_gap), (t + 2.5, x, above, open_gap)]
    return p


def hand(side, start_xz):
    # the palm frame in the world: the mean posture's thumb-to-index direction along world +y
    # (left hand: q below; the right hand is its mirror image, conjugated by x -> -x)
    q = [0.9463566870790335, -0.24277856632729794, -0.052986589063905916, -0.2065429977806816]
    mirror = 1.0 if side == "left" else -1.0
    if side == "right":
        q = [q[0], q[1], -q[2], -q[3]]
    offset = [-0.0826, -0.0011, 0.0884]  # wrist minus the midpoint of the tips at the mean posture
    wrist = [mirror * (start_xz[0] + offset[0]), offset[1], start_xz[1] + offset[2]]
    return {"side": side, "synergies": 6, "gains": {"wrist_gain_m_per_n": 0.004},
            "start": {"wrist": {"position_m": [round(w, 6) for w in wrist], "orientation": {"quaternion_wxyz": q}}}}


def ball(x=0.0, mass=0.05, r=0.02, name="ball", colour="#e8702a"):
    return {"name": name, "shape": {"type": "sphere", "radius_m": r}, "mass_kg": mass, "pose": {"position_m": [x, 0, r]},
            "material": "plastic", "colour": colour}


def cube(x=0.0, mass=0.06, half=0.02, name="cube"):
    return {"name": name, "shape": {"type": "box", "size_m": [2 * half] * 3}, "mass_kg": mass, "pose": {"position_m": [x, 0, half]},
            "material": "plastic", "colour": "#3a7bd5"}


def held(name, t_from, t_to, tol=1e-5):
    return {"label": f"{name} moves < {tol * 1000:g} mm relative to the fingers from {t_from:g} to {t_to:g} s", "held": name,
            "over_s": [t_from, t_to], "tolerance_m": tol}


def lifted(name, t_from, t_to, at_least=0.05):
    return {"label": f"{name} lifted at least {at_least * 100:g} cm from {t_from:g} to {t_to:g} s", "quantity": f"{name}.lift_m",
            "over_s": [t_from, t_to], "statistic": "min", "at_least": at_least}


ALWAYS = [
    {"label": "|F_t| <= mu_s F_n at every tick of every finger", "friction_cone": "all"},
    {"label": "no proxy ever inside an object", "no_penetration": "all", "tolerance_m": 2e-5},
]


def scene(name, description, duration, objects, fingers, expect, hand_desc=None, forces=None, camera=None, gravity=True):
    s = {"graspsim_scene": 1, "name": name, "description": description,
         "gravity_m_per_s2": [0, 0, -G if gravity else 0], "time_step_s": 0.001, "duration_s": round(duration, 4),
         "materials": MATERIALS, "objects": objects}
    if hand_desc:
        s["hand"] = hand_desc
    s["fingers"] = fingers
    if forces:
        s["forces"] = forces
    if camera:
        s["camera"] = camera
    s["expect"] = expect + ALWAYS
    return s


def paper_demo(side):
    mirror = 1.0 if side == "left" else -1.0
    ball_x, cube_x = 0.0, 0.12
    first = pinch_path(0.0, ball_x, 0.02, 0.001, 0.10, 2.0, release=True)[:-1]
    path = first + [(8.0, ball_x, 0.09, 0.045), (9.2, cube_x, 0.09, 0.045)] + pinch_path(9.2, cube_x, 0.02, 0.001, 0.10, 2.0)[1:]
    objects = [TABLE, ball(mirror * ball_x), cube(mirror * cube_x)]
    fingers = [finger("thumb", keyframes(path, -1, mirror)), finger("index", keyframes(path, 1, mirror))]
    expect = [lifted("ball", 3.5, 5.5), held("ball", 4.0, 5.5), lifted("cube", 12.7, 14.7), held("cube", 13.2, 14.7)]
    return scene(f"paper demo ({side} hand): pinch, lift and hold a sphere, then a cube",
                 "The seed paper's demo: thumb and index devices pinch a 4 cm sphere on a table, lift it 10 cm, hold it "
                 "2 s and put it down, then the same with a 4 cm cube.", path[-1][0] + 0.3, objects, fingers, expect,
                 hand(side, (mirror * path[0][1], path[0][2])),
                 camera={"position_m": [mirror * 0.06, -0.42, 0.30], "target_m": [mirror * 0.06, 0, 0.06]})


def single_pinch(side, shape):
    mirror = 1.0 if side == "left" else -1.0
    path = pinch_path(0.0, 0.0, 0.02, 0.001, 0.10, 2.0)
    obj = ball() if shape == "sphere" else cube()
    fingers = [finger("thumb", keyframes(path, -1, mirror)), finger("index", keyframes(path, 1, mirror))]
    n = obj["name"]
    return scene(f"{shape} pinch, {side} hand", f"Thumb and index pinch a 4 cm {shape} with 1 N each, lift it 10 cm, hold it 2 s.",
                 path[-1][0], [TABLE, obj], fingers, [lifted(n, 3.5, 5.5, 0.095), held(n, 4.0, 5.5)], hand(side, (0.0, 0.09)))


def graded_pinch():
    """The sphere pinch with its grasp graded (Ferrari & Canny's epsilon, 4 cone edges, every 50th
    tick: a hull in 6-D per evaluation). Two soft fingers all but antipodal on the ball:
    epsilon_L1 = 1 / sqrt(max(2 / k^2 + 1 / g^2, 1 + 4 / k^2)), k = mu sqrt2 cos(pi / 4),
    g = gamma / rho, gamma = (2/3) mu a, rho the ball's radius."""
    s = single_pinch("left", "sphere")
    k = MU * math.sqrt(2.0) * math.cos(math.pi / 4)
    g = (2.0 / 3.0) * MU * PATCH_A / 0.02
    eps = 1.0 / math.sqrt(max(2.0 / k ** 2 + 1.0 / g ** 2, 1.0 + 4.0 / k ** 2))
    graded = {"label": f"the pinch's grasp epsilon at least 0.95 of the antipodal closed form {eps:.4f} while held",
              "grasp_quality": "ball", "at_least": round(0.95 * eps, 4), "over_s": [4.0, 5.5]}
    return with_grade(s, graded, "sphere pinch, left hand, its grasp quality graded",
                      " The grasp's Ferrari-Canny epsilon is recorded every 50 ticks.")


def with_grade(s, graded, name, more_description):
    """The scene s with its object graded (4 cone edges, every 50th tick; "outputs" before
    "expect", the graded expectation first)."""
    out = {}
    for key, value in s.items():
        if key == "expect":
            out["outputs"] = {"grasp_quality": [graded["grasp_quality"]], "grasp_quality_edges": 4, "grasp_quality_every": 50}
        out[key] = value
    out["name"] = name
    out["description"] = s["description"] + more_description
    out["expect"] = [graded] + s["expect"]
    return out


def graded_whole_hand_pinch():
    """The cube pinch with whole-hand contact, its grasp graded (4 cone edges, every 50th tick):
    the thumb's proximal phalanx rests on the cube's upper edge, and the grasp wrench space of the
    two soft fingers and that hard contact (mu the segments' 0.6) has epsilon_L1 0.0468 where the
    two fingers alone have 0.0389 (grasp_columns_test.cpp); the bound between them fails without
    the segment. The segment's friction holds the cube back while it is lifted, so the cube hangs
    6 mm lower than the fingers alone hold it and the lift bound of the fingertip pinch is
    lowered here to 9.3 cm; held, it moves less than 0.01 mm, as with the fingertips."""
    s = single_pinch("left", "cube")
    s["hand"]["contact"] = "whole"
    for e in s["expect"]:
        if e.get("quantity") == "cube.lift_m":
            e["label"], e["at_least"] = "cube lifted at least 9.3 cm from 3.5 to 5.5 s (the thumb's phalanx holds it back)", 0.093
    graded = {"label": "the whole hand's grasp epsilon at least 0.045 while held (its two fingers alone: 0.039)",
              "grasp_quality": "cube", "at_least": 0.045, "over_s": [4.0, 5.5]}
    return with_grade(s, graded, "cube pinch, left hand, whole-hand contact, its grasp quality graded",
                      " Every segment touches; the thumb's proximal phalanx rests on the cube and joins the grasp's wrench space.")


def slip_threshold(factor):
    """Held in the air with a firm squeeze, then the squeeze eased to factor * m g / (2 mu)."""
    mass = 0.05
    threshold_m = mass * G / (2 * MU) / K     # the depth at which each finger just holds half the weight
    firm = 3.0 * threshold_m
    eased = factor * threshold_m
    half = 0.02
    path = pinch_path(0.0, 0.0, half, firm, 0.05, 0.5, release=False)
    t = path[-1][0]
    zc = half + 0.05
    # ease the squeeze over 1 s, then hold 1.5 s
    path += [(t + 1.0, 0.0, zc, half + FINGER_R - eased), (t + 2.5, 0.0, zc, half + FINGER_R - eased)]
    fingers = [finger("thumb", keyframes(path, -1)), finger("index", keyframes(path, 1))]
    end = path[-1][0]
    word = "above" if factor > 1 else "below"
    expect = [held("ball", t + 1.2, end, 1e-4)] if factor > 1 else [
        {"label": "ball slips out while the squeeze eases (more than 5 mm relative to the fingers)", "slipped": "ball",
         "over_s": [t, end],
         "tolerance_m": 0.005}]
    return scene(f"slip just {word} m g / (2 mu)",
                 f"A 50 g ball held in the air, the squeeze eased to {factor:g} times the slip force m g / (2 mu) = "
                 f"{mass * G / (2 * MU):.4f} N per finger: it {'holds' if factor > 1 else 'slips'}.",
                 end, [TABLE, ball(mass=mass)], fingers, expect)


def torsion(factor):
    """A torque about the grasp axis (y) at factor * sum(gamma f_n) on a ball held in the air."""
    squeeze = 0.001                         # F_n = 1 N per finger
    fn = K * squeeze
    limit = 2 * (2.0 / 3.0) * MU * PATCH_A * fn   # sum over the two fingers of gamma f_n
    half = 0.02
    path = pinch_path(0.0, 0.0, half, squeeze, 0.05, 3.0, release=False)
    t_on = 4.0
    # critical torsional damping of the pair: c = 2 sqrt(2 k_r I), I = (2/5) m r^2, half per finger
    inertia = 0.4 * 0.05 * half * half
    c = math.sqrt(2 * 0.05 * inertia)
    fingers = [finger("thumb", keyframes(path, -1), torsion_damping=c), finger("index", keyframes(path, 1), torsion_damping=c)]
    end = path[-1][0]
    forces = [{"object": "ball", "start_s": t_on, "end_s": end, "torque_n_m": [0, factor * limit, 0]}]
    if factor < 1:
        elastic = factor * limit / (2 * 0.05)   # the twist of two torsional springs k_r holding the torque
        expect = [{"label": f"the ball turns by the springs' elastic twist {elastic:.4f} rad (within 10 %) and no more",
                   "quantity": "ball.rotation_about_rad", "axis": [0, 1, 0], "over_s": [t_on, end], "statistic": "max",
                   "at_least": 0.9 * elastic, "at_most": 1.1 * elastic}]
    else:
        expect = [{"label": "the ball spins about the grasp axis (more than 1 rad)", "quantity": "ball.rotation_about_rad",
                   "axis": [0, 1, 0], "over_s": [t_on, end], "statistic": "final", "at_least": 1.0}]
    word = "held" if factor < 1 else "slipping"
    return scene(f"torsion {word}",
                 f"A 50 g ball pinched with 1 N per finger, twisted about the grasp axis at {factor:g} times the soft "
                 f"fingers' limit sum(gamma f_n) = {limit:.5f} N m (gamma = (2/3) mu a, a = {PATCH_A * 1000:g} mm).",
                 end, [TABLE, ball()], fingers, expect, forces=forces)


def heavy_object():
    path = pinch_path(0.0, 0.0, 0.02, 0.001, 0.10, 1.0, release=False)
    fingers = [finger("thumb", keyframes(path, -1)), finger("index", keyframes(path, 1))]
    # 2 mu F_n = 1.6 N holds 163 g at most: a 300 g ball stays on the table
    return scene("a heavy object slips out of a weak grasp",
                 "Thumb and index squeeze a 300 g ball with 1 N each (2 mu F_n = 1.6 N < m g = 2.9 N) and lift: it stays.",
                 path[-1][0], [TABLE, ball(mass=0.3)], fingers,
                 [{"label": "the ball is not lifted (below 1 cm)", "quantity": "ball.lift_m", "over_s": [3.5, path[-1][0]],
                   "statistic": "max", "at_most": 0.01},
                  {"label": "the ball slips (more than 5 cm relative to the fingers)", "slipped": "ball", "over_s": [2.3, path[-1][0]],
                   "tolerance_m": 0.05}])


def thin_plate():
    # a 4 mm plate standing on its 10 cm edge, pinched on its faces 1 cm below its top edge
    h, w, t = 0.08, 0.10, 0.004
    plate = {"name": "plate", "shape": {"type": "box", "size_m": [w, t, h]}, "mass_kg": 0.05,
             "pose": {"position_m": [0, 0, h / 2]}, "material": "plastic", "colour": "#7fb069"}
    z = h - 0.01
    path = pinch_path(0.0, 0.0, t / 2, 0.001, 0.05, 1.5, z_centre=z, above=h + 0.03, release=False)
    fingers = [finger("thumb", keyframes(path, -1)), finger("index", keyframes(path, 1))]
    return scene("a thin plate lifted by its edge",
                 "A 4 mm plate standing on its edge is pinched on its faces near the top and lifted 5 cm: the proxies, "
                 "8 mm in radius, never pass through it.", path[-1][0], [TABLE, plate], fingers,
                 [lifted("plate", 3.5, 5.0, 0.045), held("plate", 4.0, 5.0, 1e-4)])


def mug():
    # the index dips into the mug and presses its inner bottom (only a concave surface lets it
    # get there), then thumb and index pinch its body and lift it
    bottom_z = 0.006 + FINGER_R
    dip = [(0.0, 0.0, 0.15, 0.0), (1.0, 0.0, 0.15, 0.0), (2.0, 0.0, bottom_z - 0.001, 0.0), (2.5, 0.0, bottom_z - 0.001, 0.0),
           (3.5, 0.0, 0.15, 0.0)]
    half = 0.04
    # over the rim and down outside, never through the wall: the scripted point would drag the
    # proxy down on the rim and tip the mug over
    pinch = [(t + 4.3, x, z, g) for t, x, z, g in pinch_path(0.0, 0.0, half, 0.003, 0.05, 1.5, z_centre=0.05, open_gap=0.07,
                                                                above=0.15, release=False)]
    thumb = [(0.0, 0.0, 0.15, 0.07)] + pinch
    index = dip + pinch
    # a marble dropped in at the start rests on the inside bottom: the dynamics use the mug's
    # convex parts, not its hull (on the hull it would rest on top, at 10 cm)
    marble = {"name": "marble", "shape": {"type": "sphere", "radius_m": 0.01}, "mass_kg": 0.01,
              "pose": {"position_m": [0.02, 0.0, 0.12]}, "material": "plastic", "colour": "#4a4a9a"}
    mug_obj = {"name": "mug", "shape": {"type": "mesh", "file": "meshes/mug.glb",
                                        "convex_parts": "meshes/mug_parts.json"},
               "mass_kg": 0.2, "material": "plastic", "colour": "#d9d4c7"}
    # about critical torsional damping for the mug swinging about the grasp axis (I ~ 3e-4 kg m^2,
    # k_r of both fingers and its pendulum stiffness m g d ~ 0.12 N m/rad)
    fingers = [finger("thumb", keyframes(thumb, -1), torsion_damping=0.006), finger("index", keyframes(index, 1), torsion_damping=0.006)]
    end = pinch[-1][0]
    return scene("a concave mesh: a mug", "A marble is dropped into a mug (a concave glTF mesh made by "
                 "meshes/make_mug.py, its dynamics by its convex parts); the index presses the inside bottom, "
                 "then thumb and index pinch the mug and lift it 5 cm.", end, [TABLE, mug_obj, marble], fingers,
                 [{"label": "the marble rests on the inside bottom (its centre 6 mm + its radius up)", "quantity": "marble.z_m",
                   "at_s": 1.5, "at_least": 0.0155, "at_most": 0.0165},
                  {"label": "the index reaches the inside bottom (proxy below 1.6 cm)", "quantity": "index.proxy_z_m",
                   "over_s": [2.2, 2.5], "statistic": "max", "at_most": 0.016},
                  {"label": "pressing the inside bottom pushes down (F_n over 0.5 N)", "quantity": "index.normal_force_n",
                   "over_s": [2.3, 2.5], "statistic": "min", "at_least": 0.5},
                  lifted("mug", 7.8, end, 0.045), held("mug", 8.3, end, 1e-4)])


def knocked_stack():
    boxes = [{"name": f"box{i}", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": 0.05,
              "pose": {"position_m": [0, 0, 0.02 + 0.04 * i]}, "material": "plastic", "colour": c}
             for i, c in enumerate(["#3a7bd5", "#e8702a", "#7fb069"])]
    # the index comes from -y at the top box's height and pushes through where the stack was
    z = 0.10
    path = [(0.0, 0.0, z, 0.08), (1.0, 0.0, z, 0.05), (2.0, 0.0, z, -0.06), (3.0, 0.0, z, -0.06)]
    fingers = [finger("index", keyframes(path, -1))]
    return scene("a stack knocked over by a finger", "Three 4 cm boxes stacked; the index pushes the top one off.", 3.0,
                 [TABLE] + boxes, fingers,
                 [{"label": "the top box falls (below 6 cm)", "quantity": "box2.z_m", "at_s": 3.0, "at_most": 0.06},
                  {"label": "the bottom box stays (moves less than 2 cm up)", "quantity": "box0.z_m", "at_s": 3.0, "at_most": 0.04}])


def moving_platform():
    # a kinematic platform slides 10 cm along x and back (minimum jerk, 2 s each way: peak 0.29 m/s^2,
    # far below mu g), carrying a box; the index rests on the box with 0.5 N all along
    plat = {"name": "platform", "motion": "kinematic", "shape": {"type": "box", "size_m": [0.2, 0.2, 0.02]},
            "material": "plastic", "colour": "#999999",
            "path": {"interpolation": "minimum_jerk", "keyframes": [
                {"t_s": 1.0, "position_m": [0, 0, 0.05]}, {"t_s": 3.0, "position_m": [0.1, 0, 0.05]},
                {"t_s": 5.0, "position_m": [0, 0, 0.05]}]}}
    box = {"name": "box", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": 0.1,
           "pose": {"position_m": [0, 0, 0.08]}, "material": "plastic", "colour": "#3a7bd5"}
    top = 0.10 + FINGER_R
    press = top - 0.0005
    path = [(0.0, 0.0, top + 0.02, 0.0), (0.8, 0.0, press, 0.0)]
    for t, x in ((1.0, 0.0), (3.0, 0.1), (5.0, 0.0), (5.5, 0.0)):
        path.append((t, x, press, 0.0))
    fingers = [finger("index", [{"t_s": t, "position_m": [x, 0, z]} for t, x, z, _ in path])]
    fingers[0]["device"]["trajectory"]["interpolation"] = "minimum_jerk"
    return scene("an object on a moving platform", "A kinematic platform carries a box 10 cm and back; the index rests on "
                 "the box all the way (the proxy rides on the moving body).", 5.5, [TABLE, plat, box], fingers,
                 [{"label": "the box is carried to x = 10 cm (within 2 mm)", "quantity": "box.x_m", "at_s": 3.0,
                   "at_least": 0.098, "at_most": 0.102},
                  {"label": "and back (within 2 mm)", "quantity": "box.x_m", "at_s": 5.5, "at_least": -0.002, "at_most": 0.002},
                  {"label": "the index keeps pressing (F_n over 0.3 N)", "quantity": "index.normal_force_n", "over_s": [1.0, 5.5],
                   "statistic": "min", "at_least": 0.3}])


def rolling_ball():
    # a 2 cm ball rolling without slip at 3.26 m/s (163 rad/s) on the table, no finger: it should
    # turn by distance / r. A first-order rotation turns (w dt)^2 / 12 = 0.22 % less.
    r, v = 0.02, 3.26
    b = ball(-0.8, r=r)
    b["velocity_m_per_s"] = [v, 0, 0]
    b["angular_velocity_rad_per_s"] = [0, v / r, 0]
    t0, t1 = 0.1, 0.4
    turn, dist = v / r * (t1 - t0), v * (t1 - t0)
    s = scene("a rolling ball", "A 2 cm ball rolls without slip at 163 rad/s: omega r = v, so it turns by the distance "
              "over its radius.", 0.5, [TABLE, b], [], [])
    s["expect"] = [
        {"label": f"it turns {turn:g} rad about y from {t0:g} to {t1:g} s (distance / r, within 1e-4)",
         "quantity": "ball.rotation_about_rad", "axis": [0, 1, 0], "over_s": [t0, t1], "statistic": "final",
         "at_least": turn * (1 - 1e-4), "at_most": turn * (1 + 1e-4)},
        {"label": f"while it rolls {dist:g} m (v held within 1e-5)", "quantity": "ball.x_m", "over_s": [t0, t1],
         "statistic": "drift", "at_least": dist * (1 - 1e-5), "at_most": dist * (1 + 1e-5)}]
    return s


def realtime_two_falcons():
    # each Falcon's workspace (x, y about 0 +- 3 cm, z 0.095 to 0.175 m, y up and z towards the
    # user) mapped 1.5 times larger about the ball: device y -> world z, device z -> world -y
    # (Rx(90)); its centre (0, 0, 0.135) lands on the finger's side of the ball
    scale = 1.5
    def falcon(index, y_side):
        centre = [0.0, y_side * 0.03, 0.05]
        offset = [centre[0], centre[1] + scale * 0.135, centre[2]]
        return {"backend": "falcon", "index": index, "options": {"firmware": "falcon_firmware.bin"},
                "map": {"scale": scale, "orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": offset}}
    fingers = []
    for name, index, side in (("thumb", 0, -1), ("index", 1, 1)):
        f = finger(name, [])
        f["stiffness_n_per_m"] = 800   # below the Falcon's usable 3000 N/m, with room for its damping
        f["damping_ns_per_m"] = 2
        f["device"] = falcon(index, side)
        fingers.append(f)
    s = scene("real time: two Novint Falcons pinch a ball",
              "A template for graspsim run --realtime with two Falcons (falcon:0 the thumb, falcon:1 the index): copy "
              "Novint's firmware file beside this scene as falcon_firmware.bin (a file elsewhere needs "
              "--allow-outside-paths), or drop options.firmware when the firmware is loaded. No expectations: "
              "this scene is driven by a person.", 60.0, [TABLE, ball(0.0)], fingers, [], hand("right", (0.0, 0.05)))
    s["expect"] = []
    return s


def realtime_falcons_glove():
    # the two Falcons of realtime_two_falcons as thumb and index, and the middle, ring and pinky
    # of an OpenGloves glove: each glove finger's device point is its fingertip in the palm frame
    # (in the posture its curls give), so its map is the avatar's palm: the start wrist's
    # orientation and position
    s = realtime_two_falcons()
    h = s["hand"]
    wrist = h["start"]["wrist"]
    for name in ("middle", "ring", "pinky"):
        f = finger(name, [])
        f["stiffness_n_per_m"] = 800
        f["damping_ns_per_m"] = 2
        f["device"] = {"backend": "glove", "options": {"port": "/dev/ttyUSB0", "baud": 115200},
                       "map": {"orientation": {"quaternion_wxyz": wrist["orientation"]["quaternion_wxyz"]},
                               "offset_m": wrist["position_m"]}}
        s["fingers"].append(f)
    s["name"] = "real time: two Novint Falcons and a force-feedback glove grasp a ball"
    s["description"] = (
        "A template for graspsim run --realtime mixing backends: falcon:0 the thumb, falcon:1 the index (set up as in "
        "realtime_two_falcons.json), and the middle, ring and pinky of an OpenGloves glove (LucidGloves) on "
        "/dev/ttyUSB0 at 115200 baud (options.port: its path or a /dev/serial/by-id name; graspsim devices lists the "
        "ports). Each glove finger feels its force as its brake. It needs the hardware: graspsim check leaves it out "
        "(no expectations), and the test RealtimeFalcons.TwoFalconsAndAGloveRunTwoSecondsAndReadBack "
        "(tests/scenes/hw/realtime_falcons_test.cpp, ctest -L scenes) runs the same mix for 2 s against emulators: two Falcons under umockdev and "
        "a glove on a pseudo-terminal. No expectations: driven by a person.")
    return s


def glove_wrist_falcon():
    # the five fingers of an OpenGloves glove, the palm on a Falcon (the wrist point): each glove
    # finger's point is its fingertip in the palm frame, mapped each tick by the palm the Falcon
    # gives ("wrist_from": {"device"}), so its map keeps only a scale. The Falcon's workspace
    # (y up, z towards the user) is mapped 1.5 times larger, its y onto world z (Rx(90)), its
    # centre (0, 0, 0.135) onto realtime_falcons_glove's start wrist; the palm keeps that wrist's
    # orientation. The grip's button 0 (bit 0 of the Falcon's buttons) is the clutch: held, the palm stays put
    # while the handle moves (re-centring the workspace).
    scale = 1.5
    start = realtime_two_falcons()["hand"]["start"]["wrist"]
    centre = start["position_m"]
    offset = [centre[0], round(centre[1] + scale * 0.135, 6), centre[2]]
    wrist = {"backend": "falcon", "index": 0, "options": {"firmware": "falcon_firmware.bin"}, "clutch_button": 0,
             "map": {"scale": scale, "orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": offset}}
    fingers = []
    for name in ("thumb", "index", "middle", "ring", "pinky"):
        f = finger(name, [])
        f["stiffness_n_per_m"] = 800
        f["damping_ns_per_m"] = 2
        f["device"] = {"backend": "glove", "options": {"port": "/dev/ttyUSB0", "baud": 115200}}
        fingers.append(f)
    hand_desc = {"side": "right", "synergies": 6, "start": {"wrist": {"orientation": start["orientation"]}},
                 "wrist_from": {"device": wrist}}
    s = scene("real time: a force-feedback glove, its wrist on a Novint Falcon, grasps a ball",
              "A template for graspsim run --realtime: the five fingers of an OpenGloves glove (LucidGloves) on /dev/ttyUSB0 "
              "at 115200 baud, and the palm on falcon:0 held as the wrist point (\"wrist_from\": {\"device\"}; copy "
              "Novint's firmware beside this scene as falcon_firmware.bin, or drop options.firmware when it is loaded). "
              "The glove's fingertips, in the palm frame, move with the Falcon; the Falcon gets zero force; its grip "
              "button 0 is the clutch. It needs the hardware: graspsim check leaves it out (no expectations), and "
              "GloveFalconWrist.TheExampleRunsUnderTheEmulators (tests/scenes/hw/glove_wrist_test.cpp, ctest -L scenes) "
              "runs this file for 1 s against a glove on a pseudo-terminal and a Falcon under umockdev, records it, and "
              "replays the log to the same bits. No expectations: driven by a person.", 60.0,
              [TABLE, ball(0.0)], fingers, [], hand_desc)
    s["expect"] = []
    return s


def realtime_spacemouse():
    # the SpaceMouse's cap, in position mode, moves the index's point within 5 cm of the ball
    f = finger("index", [])
    f["device"] = {"backend": "spacemouse", "index": 0, "options": {"control": "position", "range_m": 0.05},
                   "map": {"offset_m": [0, 0, 0.06]}}
    s = scene("real time: a SpaceMouse pushes a ball", "A template for graspsim run --realtime with a 3Dconnexion "
              "SpaceMouse (input only: no force comes back). No expectations: driven by a person.", 60.0,
              [TABLE, ball(0.0)], [f], [])
    s["expect"] = []
    return s


def tracked_wrist():
    # the example recording in a Z-up world: OpenXR's +Y up turned onto +Z (and its -Z forward onto
    # +Y), the recorded wrist at (0.15, 1.0, -0.3) m put 15 cm above the table's origin
    rec = "tracked/grasp_and_turn.csv"
    world = {"orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": [-0.15, -0.3, -0.85]}
    fingers = []
    for name, joint in (("thumb", "thumb_tip"), ("index", "index_tip"), ("middle", "middle_tip"), ("ring", "ring_tip"),
                        ("pinky", "little_tip")):
        f = finger(name, [])
        f["device"] = {"backend": "tracked_hand", "options": {"file": rec, "joint": joint}, "map": world}
        fingers.append(f)
    hand_desc = {"side": "right", "synergies": 10, "wrist_from": {"tracked_hand": rec, "map": world}}
    # measured 4.99 mm (thumb) and 0.93 mm (index) with 10 synergies: the bounds leave room
    expect = [{"label": f"{f} tip within {mm:g} mm of its tracked tip once the grasp closed", "quantity": f"{f}.hand_error_m",
               "over_s": [1.5, 2.0], "statistic": "max", "at_most": mm * 1e-3} for f, mm in (("thumb", 6.0), ("index", 1.5))]
    s = scene("tracked hand: a recorded grasp and wrist turn drive the avatar",
              "Recorded hand tracking (OpenXR joints, 30 Hz) replayed: the five fingertips are haptic fingers on the "
              "recording's tips, and the palm is set every tick from its wrist joint (\"wrist_from\"), moving 7 cm and "
              "turning 35 deg about the forearm while the hand closes; 10 synergies.", 2.0, [TABLE], fingers, expect, hand_desc)
    return s


def steady(quantity, t_from, t_to, tol):
    return {"label": f"{quantity} steady within {tol:g} N from {t_from:g} to {t_to:g} s (no buzz)", "quantity": quantity,
            "over_s": [t_from, t_to], "statistic": "drift", "at_most": tol}

def ping_pong(side):
    mirror = 1.0 if side == "left" else -1.0
    path = pinch_path(0.0, 0.0, 0.02, 0.001, 0.10, 2.0)
    obj = ball(mass=0.0027, colour="#f4f1e8")
    fingers = [finger("thumb", keyframes(path, -1, mirror)), finger("index", keyframes(path, 1, mirror))]
    expect = [lifted("ball", 3.5, 5.5, 0.095), held("ball", 4.0, 5.5),
              steady("thumb.force_z_n", 4.0, 5.5, 1e-6), steady("index.force_z_n", 4.0, 5.5, 1e-6),
              {"label": "thumb F_n never beyond 1.1 N (the squeeze is 1 N)", "quantity": "thumb.normal_force_n",
               "over_s": [0, path[-1][0]], "statistic": "max", "at_most": 1.1},
              {"label": "the ball never faster than 0.5 m/s", "quantity": "ball.speed_m_per_s",
               "over_s": [0, path[-1][0]], "statistic": "max", "at_most": 0.5}]
    return scene(f"ping-pong ball pinch, {side} hand",
                      "Thumb and index pinch a 2.7 g ball of radius 2 cm (a ping-pong ball's weight) with 1 N each, lift it "
                      "10 cm and hold it 2 s: the coupling is solved with the ball's response, so it neither buzzes nor is "
                      "squeezed out.", path[-1][0], [TABLE, obj], fingers, expect, hand(side, (0.0, 0.09)))

TRIPOD = (("thumb", 270.0), ("index", 30.0), ("middle", 150.0))


def ring_fingers(times, digits=6):
    """Thumb, index and middle at 120 degrees about the vertical through the origin; times: [(t, z, distance from it)].
    digits: a device position rounded to 1 um is up to 0.12 % of a 0.4 mm squeeze depth; a threshold scene keeps 1 nm."""
    fingers = []
    for name, a_deg in TRIPOD:
        a = math.radians(a_deg)
        kf = [{"t_s": t, "position_m": [round(c, digits) for c in (d * math.cos(a), d * math.sin(a), z)]} for t, z, d in times]
        fingers.append(finger(name, kf))
    return fingers


def tripod_threshold(factor, side=None):
    """A tripod holds a ball in the air with a firm squeeze, then eases it to factor * m g / (3 mu); with a hand
    on `side`, its avatar follows the three proxies (it does not push back: the forces are those without it)."""
    r, mass = 0.03, 0.1
    threshold = mass * G / (3 * MU)            # F_n* per finger: the three tangential forces carry m g
    depth = threshold / K
    open_r, lift = r + FINGER_R + 0.02, 0.05
    firm, eased = r + FINGER_R - 3.0 * depth, r + FINGER_R - factor * depth
    times = [(0.0, 2 * r + 0.03, open_r), (1.0, r, open_r), (1.8, r, firm), (2.3, r, firm), (3.5, r + lift, firm),
             (4.0, r + lift, firm), (5.0, r + lift, eased), (6.5, r + lift, eased)]
    end = times[-1][0]
    expect = [held("ball", 5.2, end, 1e-4)] if factor > 1 else [
        {"label": "ball slips out while the squeeze eases (more than 5 mm relative to the fingers)", "slipped": "ball",
         "over_s": [4.0, end], "tolerance_m": 0.005}]
    word = "holds" if factor > 1 else "slips"
    hand_desc, who = None, "no hand"
    if side:
        # 15 synergies: with 6 the least-squares fit of three tips leaves the middle 16 mm off its proxy
        hand_desc, who = hand(side, (0.0, times[0][1])), f"the {side} hand's avatar following them (15 synergies)"
        hand_desc["synergies"] = 15
        expect += [{"label": f"the {n} fingertip within 1 mm of its proxy from 2.5 s on", "quantity": f"{n}.hand_error_m",
                    "over_s": [2.5, end], "statistic": "max", "at_most": 0.001} for n, _ in TRIPOD]
    return scene(f"tripod {word} at {factor:g} m g / (3 mu)" + (f", {side} hand" if side else ""),
                 f"Thumb, index and middle at 120 degrees in the equatorial plane of a {mass * 1000:g} g sphere of radius "
                 f"{r * 100:g} cm, {who}. Each contact normal is horizontal, so the weight m g is carried by the three "
                 f"tangential forces alone, m g / 3 each by symmetry; a contact sticks while m g / 3 <= mu F_n, so the "
                 f"squeeze per finger must be at least F_n* = m g / (3 mu) = {threshold:.5f} N (mu = {MU:g}), a device "
                 f"depth d = F_n / k = {depth * 1000:.5f} mm (k = {K:g} N/m). Lifted {lift * 100:g} cm with 3 F_n*, the "
                 f"squeeze is eased to {factor:g} F_n* over 1 s: it {word}.", end, [TABLE, ball(mass=mass, r=r, colour="#9fd356")],
                 ring_fingers(times, digits=9), expect, hand_desc)


def five_fingers_box():
    """Thumb on one face of a 10 cm box, the four fingers on the other, lift it 5 cm and hold it 2 s."""
    mass, half, f = 0.1, 0.02, 0.5             # F_n of each finger; the thumb balances all four: 4 f
    box = {"name": "box", "shape": {"type": "box", "size_m": [0.1, 2 * half, 2 * half]}, "mass_kg": mass,
           "pose": {"position_m": [0, 0, half]}, "material": "plastic", "colour": "#3a7bd5"}
    fingers = [finger("thumb", keyframes(pinch_path(0.0, 0.0, half, 4 * f / K, 0.05, 2.5, release=False), -1))]
    for name, x in (("index", 0.03), ("middle", 0.01), ("ring", -0.01), ("pinky", -0.03)):
        fingers.append(finger(name, keyframes(pinch_path(0.0, x, half, f / K, 0.05, 2.5, release=False), 1)))
    end = fingers[0]["device"]["trajectory"]["keyframes"][-1]["t_s"]
    expect = [lifted("box", 4.0, end, 0.045), held("box", 4.0, end, 1e-4)]
    # torque about x (the long axis): the two faces carry m g / 2 each; the four fingers share theirs
    for name, fn, ft in [("thumb", 4 * f, mass * G / 2)] + [(n, f, mass * G / 8) for n in ("index", "middle", "ring", "pinky")]:
        expect += [{"label": f"{name} F_n {fn:g} N (within 1 %) while held", "quantity": f"{name}.normal_force_n",
                    "over_s": [4.0, end], "statistic": st, "at_least" if st == "min" else "at_most": fn * b}
                   for st, b in (("min", 0.99), ("max", 1.01))]
        expect.append({"label": f"{name} |F_t| {ft:.5f} N on average (within 1 %) while held", "quantity": f"{name}.tangential_force_n",
                       "over_s": [4.0, end], "statistic": "mean", "at_least": 0.99 * ft, "at_most": 1.01 * ft})
    return scene("five fingers hold a box",
                 f"Thumb on one face of a {mass * 1000:g} g box 10 cm long, index, middle, ring and pinky 2 cm apart on "
                 f"the other, no hand; each finger squeezes {f:g} N, the thumb {4 * f:g} N (the box settles where they "
                 "balance). Lifted 5 cm and held 2 s. The weight is shared by the tangential forces: the torque about the "
                 "box's long axis gives each face m g / 2, the thumb alone and the four fingers m g / 8 each.",
                 end, [TABLE, box], fingers, expect)


def tripod():
    """Three fingers at 120 degrees in a horizontal ring squeeze a 30 g sphere of radius 3 cm, lift and hold it."""
    r, mass = 0.03, 0.03
    squeeze = 0.5  # N each, 4 x the slip squeeze m g / (3 mu)
    apart = r + FINGER_R - squeeze / K
    open_r = r + FINGER_R + 0.02
    times = [(0.0, 0.09, open_r), (1.0, r, open_r), (1.8, r, apart), (2.3, r, apart), (3.5, r + 0.1, apart), (5.5, r + 0.1, apart),
             (6.7, r, apart), (7.2, r, open_r), (8.0, 0.09, open_r)]
    fingers = ring_fingers(times)
    obj = ball(mass=mass, r=r, colour="#9fd356")
    expect = [lifted("ball", 3.5, 5.5, 0.095), held("ball", 4.0, 5.5)]
    expect += [steady(f"{n}.force_z_n", 4.0, 5.5, 1e-6) for n in ("thumb", "index", "middle")]
    expect += [{"label": "the ball turns less than 1e-4 rad about the vertical while held", "quantity": "ball.rotation_about_rad",
                "axis": [0, 0, 1], "over_s": [4.0, 5.5], "statistic": "max", "at_most": 1e-4}]
    return scene("light sphere held by three fingers",
                      "Thumb, index and middle at 120 degrees squeeze a 30 g sphere of radius 3 cm with 0.5 N each (4 x "
                      "m g / (3 mu)), lift it 10 cm and hold it 2 s. Its turning mode has 3 b dt / (I / R^2) = 2, the "
                      "explicit coupling's limit: solved with the sphere's response it stays still.",
                      times[-1][0], [TABLE, obj], fingers, expect)


def tower(n, masses, name, description):
    # boxes of 4 cm resting face on face on the table, on the soft step (sim/README.md): each
    # must stay within 1 mm of where it was placed for 10 s (the rigid solver drops both towers)
    material = {"box": {"static_friction": 0.6, "dynamic_friction": 0.6}}
    table = {"name": "table", "shape": {"type": "plane", "half_size_m": 1.0}, "material": "box", "colour": "#8a6f4e"}
    colours = ["#3a7bd5", "#e8702a", "#7fb069"]
    boxes = [{"name": f"box{i}", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": masses(i),
              "pose": {"position_m": [0, 0, round(0.02 + 0.04 * i, 4)]}, "material": "box", "colour": colours[i % 3]}
             for i in range(n)]
    expect = [{"label": f"box{i} stays within 1 mm for 10 s", "quantity": f"box{i}.position_m", "over_s": [0, 10],
               "statistic": "drift", "at_most": 0.001} for i in range(n)]
    top = 0.04 * n
    return {"graspsim_scene": 1, "name": name, "description": description,
            "gravity_m_per_s2": [0, 0, -G], "time_step_s": 0.001, "duration_s": 10,
            "materials": material, "objects": [table] + boxes, "fingers": [],
            "camera": {"position_m": [0.5 * top + 0.2, -0.6 * top - 0.3, 0.6 * top], "target_m": [0, 0, 0.5 * top]},
            "simulation": {"contact_solver": "soft_step"}, "expect": expect}


def squeeze_3cm():
    """Thumb and index squeeze a 3 cm sphere resting on the table for 1 N each: felt on its exact surface, F_n = k d."""
    r, force = 0.03, 1.0
    path = pinch_path(0.0, 0.0, r, force / K, 0.0, 2.0, release=False)
    fingers = [finger("thumb", keyframes(path, -1)), finger("index", keyframes(path, 1))]
    expect = []
    for name in ("thumb", "index"):
        q = f"{name}.normal_force_n"
        expect += [{"label": f"{name} F_n at least 0.999 N while squeezed for 1 N", "quantity": q, "over_s": [2.5, 5.5],
                    "statistic": "min", "at_least": force * (1 - 1e-3)},
                   {"label": f"{name} F_n at most 1.001 N while squeezed for 1 N", "quantity": q, "over_s": [2.5, 5.5],
                    "statistic": "max", "at_most": force * (1 + 1e-3)}]
    return scene("a 3 cm sphere squeezed for 1 N",
                 "Thumb and index squeeze a sphere of radius 3 cm resting on the table, each device 1 mm inside its "
                 "surface (k = 1000 N/m): the sphere is felt on its exact surface, so F_n is 1 N within 0.1 % (a "
                 "tessellation 15 um outside it gave 1.2 % more).", path[-1][0], [TABLE, ball(r=r, colour="#5aa9e6")],
                 fingers, expect)


# ---- wrist rotation: the hand from above, its long axis (the palm frame's +y) pointing down, so
# that a turn about the vertical is the forearm's pronation/supination (avatar/README.md)

def qmul(a, b):
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]]


def qrot(q, v):
    w, x, y, z = q
    r = qmul(qmul(q, [0.0] + list(v)), [w, -x, -y, -z])
    return r[1:]


def mat_to_quat(m):
    """Rows m[i][j] of a rotation matrix to (w, x, y, z), w >= 0 (Shepperd's method)."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2 * math.sqrt(1 + tr)
        q = [s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s]
    else:
        i = max(range(3), key=lambda k: m[k][k])
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * math.sqrt(1 + m[i][i] - m[j][j] - m[k][k])
        q = [0.0] * 4
        q[0] = (m[k][j] - m[j][k]) / s
        q[1 + i] = s / 4
        q[1 + j] = (m[j][i] + m[i][j]) / s
        q[1 + k] = (m[k][i] + m[i][k]) / s
    return q if q[0] >= 0 else [-c for c in q]


def hand_from_above(side, tips_centre, wrist_settings):
    """The left hand's palm frame (the mirror image for the right) with its +y pointing down and the
    mean posture's thumb-to-index direction, less its part along +y, along world +y; the wrist placed
    so that the mean posture's tip midpoint is at tips_centre."""
    q0 = [0.9463566870790335, -0.24277856632729794, -0.052986589063905916, -0.2065429977806816]
    inv = [q0[0], -q0[1], -q0[2], -q0[3]]
    d = qrot(inv, [0, 1, 0])                       # thumb to index, palm frame (hand() puts it on world +y)
    mid = qrot(inv, [0.0826, 0.0011, -0.0884])     # the tips' midpoint from the wrist, palm frame
    d_perp = [d[0], 0.0, d[2]]
    n = math.hypot(d_perp[0], d_perp[2])
    d_perp = [c / n for c in d_perp]
    third = [d_perp[1] * 0 - d_perp[2] * 1, d_perp[2] * 0 - d_perp[0] * 0, d_perp[0] * 1 - d_perp[1] * 0]  # d_perp x y
    palm = [d_perp, [0.0, 1.0, 0.0], third]        # palm-frame vectors ...
    world = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]]  # ... and their world images (a x b kept)
    m = [[sum(world[k][i] * palm[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    q = mat_to_quat(m)
    wrist = [tips_centre[i] - c for i, c in enumerate(qrot(q, mid))]
    if side == "right":
        q = [q[0], q[1], -q[2], -q[3]]
        wrist[0] = -wrist[0]
    h = {"side": side, "synergies": 6, "gains": {"wrist_gain_m_per_n": 0.004}}
    if wrist_settings:
        h["wrist"] = wrist_settings
    h["start"] = {"wrist": {"position_m": [round(w, 6) for w in wrist], "orientation": {"quaternion_wxyz": q}}}
    return h


def prism(name, r, height, mass, colour, sides=32):
    """A cylinder as a convex prism of `sides` faces standing on the table (sim has no cylinder), turned by
    half a face so that a pinch along y presses on the middle of two faces, not on an edge (where which
    face is touched is a tie)."""
    pts = [[round(r * math.cos(2 * math.pi * (k + 0.5) / sides), 7), round(r * math.sin(2 * math.pi * (k + 0.5) / sides), 7), z]
           for z in (-height / 2, height / 2) for k in range(sides)]
    return {"name": name, "shape": {"type": "hull", "points_m": pts}, "mass_kg": mass,
            "pose": {"position_m": [0, 0, height / 2]}, "material": "plastic", "colour": colour}


WRIST_TURN = {"rotation_gain_rad_per_n_m": 0.3, "rotation_stiffness_n_m_per_rad": 0.001}


def turn_path(r, zc, lift, turn_deg, t_turn, step_deg=3.0, squeeze_m=0.001):
    """Per finger (thumb -1, index +1) world keyframes: approach from above, squeeze a cylinder of
    radius r at height zc, lift it, then orbit its (vertical) axis by turn_deg over t_turn s, hold."""
    apart, open_gap, above = r + FINGER_R - squeeze_m, r + 0.025, zc + 0.06
    plain = [(0.0, above, open_gap), (1.0, zc, open_gap), (1.8, zc, apart), (2.3, zc, apart), (3.3, zc + lift, apart)]
    t0 = 3.8
    frames = {}
    for side, name in ((-1, "thumb"), (1, "index")):
        k = [{"t_s": t, "position_m": [0.0, round(side * h, 6), round(z, 6)]} for t, z, h in plain]
        n = int(round(abs(turn_deg) / step_deg))
        for i in range(n + 1):
            a = math.radians(turn_deg) * i / n
            k.append({"t_s": round(t0 + t_turn * i / n, 4),
                      "position_m": [round(-side * apart * math.sin(a), 7), round(side * apart * math.cos(a), 7), round(zc + lift, 6)]})
        k.append({"t_s": round(t0 + t_turn + 1.0, 4), "position_m": k[-1]["position_m"]})
        frames[name] = k
    return frames, t0, t0 + t_turn


def turn_fingers(frames):
    out = []
    for name in ("thumb", "index"):
        f = finger(name, frames[name])
        f["device"]["trajectory"]["interpolation"] = "linear"
        out.append(f)
    return out


def error_bound(name, t_from, t_to, at_most):
    return {"label": f"{name} fingertip within {at_most * 1000:g} mm of its proxy from {t_from:g} to {t_to:g} s",
            "quantity": f"{name}.hand_error_m", "over_s": [t_from, t_to], "statistic": "max", "at_most": at_most}


def turned(name, t_from, t_to, deg, within_deg=5.0):
    lo, hi = sorted((math.radians(deg - within_deg), math.radians(deg + within_deg)))
    return {"label": f"{name} turned {deg:g} deg about the vertical within {within_deg:g} deg from {t_from:g} to {t_to:g} s",
            "quantity": f"{name}.rotation_about_rad", "axis": [0, 0, 1], "over_s": [t_from, t_to], "statistic": "final",
            "at_least": round(lo, 6), "at_most": round(hi, 6)}


def turn_scene(title, text, obj, frames, t0, t1, deg, side, tips_centre, settings, extra=()):
    """The device points orbit the object's vertical axis by deg from t0 to t1: the avatar's tips stay
    within 2 mm of their proxies and the object turns with them."""
    expect = [error_bound(n, t0, t1 + 1.0, 0.002) for n in ("thumb", "index")]
    expect += [turned(obj["name"], t0, t1 + 1.0, deg)] + list(extra)
    return scene(title, text, t1 + 1.0, [TABLE, obj], turn_fingers(frames), expect, hand_from_above(side, tips_centre, settings))


def wrist_turn_held_cylinder():
    frames, t0, t1 = turn_path(0.02, 0.035, 0.03, 90.0, 3.0)
    return turn_scene("wrist turn: a held cylinder turned 90 deg, left hand",
                      "Thumb and index pinch a 4 cm cylinder (a 32-sided prism) from above, lift it 3 cm and orbit its "
                      "axis by 90 deg in 3 s: the wrist turns with them (k_r 0.3 rad per N m per tick), so the avatar's "
                      "fingertips stay within 2 mm of their proxies over the turn (without wrist rotation they do not). "
                      "The hand starts 30 deg pronated, so 110 deg of the forearm's 80 + 80 deg are left for supination "
                      "(a left hand's negative twist).", prism("cylinder", 0.02, 0.05, 0.05, "#5aa9e6"), frames, t0, t1,
                      90.0, "left", [0.0, 0.0, 0.06], dict(WRIST_TURN, range_deg={"twist": [-110, 50]}))


def wrist_turn_knob():
    # 2 N a finger (2 mm): mu F_n r = 0.064 N m at the two pads against the table's friction torque
    # on the knob's base, about mu_table m g r = 0.015 N m
    frames, t0, t1 = turn_path(0.02, 0.02, 0.0, -90.0, 3.0, squeeze_m=0.002)
    stays = {"label": "the knob stays on its spot (within 3 mm)", "quantity": "knob.position_m", "over_s": [0.0, t1 + 1.0],
             "statistic": "drift", "at_most": 0.003}
    return turn_scene("wrist turn: a knob turned 90 deg, right hand",
                      "A knob (a 4 cm, 150 g cylinder, a 32-sided prism, standing on the table, whose friction resists "
                      "its turn: sim has no hinge) pinched from above by thumb and index (2 N each) and turned 90 deg "
                      "clockwise in 3 s. The proxies turn it; the wrist turns with them (k_r 0.3 rad per N m per tick), "
                      "so the avatar's fingertips stay within 2 mm of their proxies. The hand starts 30 deg pronated, so "
                      "110 deg of the forearm's 80 + 80 deg are left for supination.",
                      prism("knob", 0.02, 0.03, 0.15, "#c0392b"), frames, t0, t1, -90.0, "right", [0.0, 0.0, 0.05],
                      dict(WRIST_TURN, range_deg={"twist": [-50, 110]}), [stays])


SEGMENTS = [f"{f}.{b}" for f in ("thumb", "index", "middle", "ring", "pinky") for b in ("mc", "pp", "mp", "dp")
            if not (f == "thumb" and b == "mp")] + ["palm"]


def whole(h, **extra):
    """A hand description with whole-hand contact (every segment touches)."""
    return dict(h, contact="whole", **extra)


def segments_shallow(t_to, at_most=0.001, leave=("thumb.dp", "index.dp")):
    return [{"label": f"hand.{n} never more than {at_most * 1000:g} mm in anything", "quantity": f"hand.{n}.depth_m",
             "over_s": [0.0, t_to], "statistic": "max", "at_most": at_most} for n in SEGMENTS if n not in leave]


def paper_demo_whole_hand(side="right"):
    s = paper_demo(side)
    s["name"] = f"paper demo ({side} hand) with whole-hand contact"
    s["description"] += (" Every segment of the hand touches (\"contact\": \"whole\"): the free fingers rest on the "
                         "table and the objects instead of passing through, none more than 2 mm in, and the thumb's proximal "
                         "phalanx presses the held objects, which still move less than 0.01 mm against the devices while "
                         "held, as with the fingertips alone.")
    s["hand"] = whole(s["hand"])
    s["expect"] = s["expect"][:-len(ALWAYS)] + segments_shallow(s["duration_s"], at_most=0.002) + ALWAYS
    return s


CRADLE = [0.045, -0.0125, 0.0545]  # the ball's centre from the wrist, world (palm up): 1 to 2 mm above the hollow
PALM_UP = [0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0]  # palm +x, +y, +z on world +y, +x, -z: the fingers along +x, palm up


def palm_frame_tips(side):
    """The mean posture's thumb and index tips in the palm frame (m), from hand()'s placement."""
    q0 = [0.9463566870790335, -0.24277856632729794, -0.052986589063905916, -0.2065429977806816]
    inv = [q0[0], -q0[1], -q0[2], -q0[3]]
    mid, d = qrot(inv, [0.0826, 0.0011, -0.0884]), qrot(inv, [0, 1, 0])
    tips = [[m + sgn * 0.045 * c for m, c in zip(mid, d)] for sgn in (-1, 1)]
    if side == "right":
        tips = [[-t[0], t[1], t[2]] for t in tips]
    return tips


def held_still(name, t, wrist, tip):
    at = [round(wrist[i] + c, 6) for i, c in enumerate(qrot(PALM_UP, tip))]
    return finger(name, [{"t_s": 0.0, "position_m": at}, {"t_s": t, "position_m": at}])


def cradled_ball_in_palm():
    """The right hand palm up, an 80 g ball let go just above the hollow of its palm: the hand's
    segments there (the palm and the metacarpals under it) carry its whole weight, by their
    normal forces and friction, and the haptic fingertips never touch it."""
    r, mass, t = 0.02, 0.08, 3.0
    wrist = [0.0, 0.0, 0.15]
    thumb, index = palm_frame_tips("right")
    fingers = [held_still("thumb", t, wrist, thumb), held_still("index", t, wrist, index)]
    obj = {"name": "ball", "shape": {"type": "sphere", "radius_m": r}, "mass_kg": mass,
           "pose": {"position_m": [round(wrist[i] + CRADLE[i], 6) for i in range(3)]}, "material": "plastic", "colour": "#e8702a"}
    expect = [{"label": f"the hand's segments carry the ball's weight ({mass * G:.4f} N) within 2 % from 1.5 s", "quantity": "ball.hand_weight_share",
               "over_s": [1.5, t], "statistic": st, bound: b} for st, bound, b in (("min", "at_least", 0.98), ("max", "at_most", 1.02))]
    expect += [{"label": f"the {n} never touches the ball", "quantity": f"{n}.normal_force_n", "over_s": [0.0, t], "statistic": "max",
                "at_most": 0.0} for n in ("thumb", "index")]
    expect += [{"label": "no segment more than 1 mm in the ball", "quantity": "ball.hand_depth_m", "over_s": [0.0, t], "statistic": "max",
                "at_most": 0.001},
               {"label": "the ball settles in the hollow: within 1 cm of where it was let go", "quantity": "ball.position_m",
                "over_s": [0.0, t], "statistic": "drift", "at_most": 0.01},
               {"label": "and rests there: less than 1 mm of motion from 1.5 s", "quantity": "ball.position_m", "over_s": [1.5, t],
                "statistic": "drift", "at_most": 0.001}]
    h = {"side": "right", "synergies": 6, "gains": {"wrist_gain_m_per_n": 0.004},
         "start": {"wrist": {"position_m": wrist, "orientation": {"quaternion_wxyz": [round(c, 15) for c in PALM_UP]}}}, "contact": "whole"}
    return scene("a ball cradled in the open palm",
                 f"The right hand turned palm up, its thumb and index devices held where the mean posture puts their tips; a "
                 f"{mass * 1000:g} g ball of radius {r * 100:g} cm is let go just above the hollow of the palm. It rolls into the "
                 "hollow, where the palm and the thumb's and middle finger's metacarpals carry its weight (normal forces on the "
                 "palm's spring and damper, and friction); the haptic fingertips never touch it. (In the hollow three normals "
                 "hold it: with \"segment_friction\": 0 it rests there as well.)",
                 t, [TABLE, obj], fingers, expect, h, camera={"position_m": [0.05, -0.35, 0.35], "target_m": [0.05, 0, 0.15]})


def middle_finger_knocks_block():
    """The right hand in the air, whole-hand contact: the thumb and index devices close the pinch
    (half gap 4.5 to 2 cm in 1 s), then carry the hand 8 cm along -x. The middle finger has no
    device: its posture is the synergies', and it hangs lowest of the fingers (its tip about 2 cm
    under the pinch), so its middle phalanx meets a light block standing in its way and knocks it
    over; the haptic fingertips pass above it."""
    t_close, t_move, t = 1.0, 2.5, 4.0
    half = 0.02
    path = [(0.0, 0.0, 0.09, 0.045), (t_close, 0.0, 0.09, half), (t_move, 0.08, 0.09, half), (t, 0.08, 0.09, half)]
    fingers = [finger("thumb", keyframes(path, -1, -1.0)), finger("index", keyframes(path, 1, -1.0))]
    size = [0.006, 0.02, 0.075]
    block = {"name": "block", "shape": {"type": "box", "size_m": size}, "mass_kg": 0.02,
             "pose": {"position_m": [-0.03, 0.051, size[2] / 2]}, "material": "plastic", "colour": "#7fb069"}
    expect = [{"label": "the block is knocked over: turned more than 1.2 rad about -y (toward where the hand moves)",
               "quantity": "block.rotation_about_rad", "axis": [0, -1, 0], "over_s": [0.0, t], "statistic": "max", "at_least": 1.2},
              {"label": "the middle finger's middle phalanx pushes it", "quantity": "hand.middle.mp.normal_force_n",
               "over_s": [t_close, t_move], "statistic": "max", "at_least": 0.05}]
    expect += [{"label": f"the {n}'s proxy never touches anything", "quantity": f"{n}.normal_force_n", "over_s": [0.0, t],
                "statistic": "max", "at_most": 0.0} for n in ("thumb", "index")]
    return scene("the middle finger knocks a block over",
                 "The right hand in the air with whole-hand contact; the thumb and index devices close the pinch (half gap 4.5 to "
                 "2 cm in 1 s), then carry the hand 8 cm along -x. The middle finger has no device: the synergies give its posture, "
                 "in which it hangs lowest, and its middle phalanx meets a 20 g block 7.5 cm tall and 6 mm thin standing in its "
                 "way and knocks it over, while the haptic fingertips pass above it. With the fingertips alone it passes through.",
                 t, [TABLE, block], fingers, expect, whole(hand("right", (0.0, 0.09))),
                 camera={"position_m": [-0.25, -0.30, 0.20], "target_m": [-0.02, 0.04, 0.05]})


# ---- the power grasp of the first scene, as far as this hand gets (scenes/hand/README.md,
# "The power grasp"): the hand brought to the mug's side, the palm facing its axis

SIDE_ON = [0.0, math.sqrt(0.5), 0.0, -math.sqrt(0.5)]  # palm x, y, z on world -z, -y, -x: thumb up, palm facing +x
# the tracked points (each pad less the proxy radius, from `graspsim hand pose --synergies 6 --z=...`'s
# distal joints and tips and the pads of avatar/README.md) in the palm frame, of the open start posture
# z = (1, 0, -0.5, 0, 0, 0), and of z = (-1, 0, ...), a closed posture whose direction about the mug's
# axis gives where thumb and index press
GRASP_OPEN = {"thumb": [-0.08271, 0.03459, -0.07677], "index": [-0.05024, 0.12011, -0.04653]}
GRASP_CLOSED = {"thumb": [-0.04510, 0.05912, -0.07954], "index": [-0.03575, 0.08711, -0.05449]}


def power_grasp_mug():
    """The right hand beside a standing 300 g mug (a 32-sided prism), the palm facing its axis, the
    fingers horizontal; it starts open around the mug, clear of it, and the thumb and index devices
    close on opposite sides, then rise 10 cm and hold 2 s. The proxies are soft (400 N/m, 2.5 mm in:
    1 N nominal, 2 mu F = 1.6 N < m g = 2.94 N), so the synergies' other segments must carry the rest."""
    r, height, mass, k, squeeze = 0.025, 0.14, 0.3, 400.0, 0.0025
    axis_palm = (0.07, -0.05)        # the mug's axis in the palm frame (y, z): 1.3 cm off the palm's hollow
    wrist = [axis_palm[1], axis_palm[0], 0.047]  # so that the axis is on world (0, 0)
    to_world = lambda p: [wrist[0] - p[2], wrist[1] - p[1], wrist[2] - p[0]]
    t_close, t_lift, t_up, t_end, lift, h = 0.5, 1.8, 3.0, 5.0, 0.10, 0.097
    reach = r + FINGER_R - squeeze
    fingers = []
    for name in ("thumb", "index"):
        start = [round(c, 6) for c in to_world(GRASP_OPEN[name])]
        c = to_world(GRASP_CLOSED[name])
        a = math.atan2(c[1], c[0])   # the closed posture's direction about the axis
        press = [round(reach * math.cos(a), 6), round(reach * math.sin(a), 6), h]
        up = press[:2] + [round(h + lift, 6)]
        f = finger(name, [{"t_s": t, "position_m": p} for t, p in
                          ((0.0, start), (t_close, start), (t_close + 1.0, press), (t_lift, press), (t_up, up), (t_end, up))])
        f["stiffness_n_per_m"] = k
        fingers.append(f)
    obj = prism("mug", r, height, mass, "#dcdcdc")
    h_desc = {"side": "right", "synergies": 6, "gains": {"wrist_gain_m_per_n": 0.004},
              "start": {"z": [1, 0, -0.5, 0, 0, 0], "wrist": {"position_m": wrist, "orientation": {"quaternion_wxyz": SIDE_ON}}},
              "contact": "whole", "synergy_reaction_gain": 0}
    expect = [lifted("mug", t_up, t_end, 0.06),
              {"label": "the hand's segments carry part of its weight over the hold (mean share)", "quantity": "mug.hand_weight_share",
               "over_s": [t_up, t_end], "statistic": "mean", "at_least": 0.3},
              {"label": "and it stays in the hand: within 5 mm of the devices over the hold", "held": "mug", "over_s": [t_up, t_end],
               "tolerance_m": 0.005, "tolerance_rad": 0.1}]
    expect += segments_shallow(t_end)
    return scene("a power grasp of a mug, from the side (the issue's first scene, not yet met)",
                 "The right hand brought to a standing 300 g mug (a 32-sided prism of radius 2.5 cm, 14 cm tall) from the side: "
                 "the palm faces its axis, the fingers are horizontal and the thumb up, and the hand starts open around it, clear "
                 "of it. The thumb and index devices close on opposite sides at 9.7 cm, rise 10 cm and hold 2 s. The proxies are "
                 "soft (400 N/m, 2.5 mm in: 1 N each as set, 2 mu F = 1.6 N < m g = 2.94 N). That thumb and index alone cannot "
                 "lift it at that force is shown by the same scene with \"contact\": \"fingertips\": the mug stays on the table "
                 "(0.57 mm at most, the proxies at 0.96 and 0.98 N; session_tests PowerGraspMug.TheFingertipsAloneLeaveItOnTheTable). "
                 "So the rest must come from the hand's other segments, joints compliant about the "
                 "synergies' posture (\"synergy_reaction_gain\": 0 keeps that posture from giving way). They carry a part (the "
                 "weight share's mean 0.47 over the hold), mostly the thumb's metacarpal, which also presses the mug into the "
                 "index proxy (4 N), and the mug rises 6.4 cm of the 10: the issue's acceptance is not met "
                 "(scenes/hand/README.md, \"The power grasp\").",
                 t_end, [TABLE, obj], fingers, expect, h_desc,
                 camera={"position_m": [0.05, -0.35, 0.14], "target_m": [0.0, 0.0, 0.08]})


def write(path, s):
    # a scene's golden state hash is the program's to write (graspsim check --update-hashes): kept
    # from the file as it is, as its last key, where that command puts it
    try:
        with open(path) as f:
            old = json.load(f).get("expect_hash")
    except (OSError, ValueError):
        old = None
    if old is not None:
        s["expect_hash"] = old
    with open(path, "w") as f:
        json.dump(s, f, indent=1)
        f.write("\n")


def main():
    for side in ("left", "right"):
        write(os.path.join(HERE, "examples", f"paper_demo_{side}.json"), paper_demo(side))
    write(os.path.join(HERE, "examples", "realtime_two_falcons.json"), realtime_two_falcons())
    write(os.path.join(HERE, "examples", "realtime_spacemouse.json"), realtime_spacemouse())
    write(os.path.join(HERE, "examples", "realtime_falcons_glove.json"), realtime_falcons_glove())
    write(os.path.join(HERE, "examples", "tracked_wrist.json"), tracked_wrist())
    write(os.path.join(HERE, "examples", "glove_wrist_falcon.json"), glove_wrist_falcon())
    write(os.path.join(HERE, "examples", "power_grasp_mug.json"), power_grasp_mug())
    reg = os.path.join(HERE, "regression")
    os.makedirs(reg, exist_ok=True)
    for side in ("left", "right"):
        for shape in ("sphere", "cube"):
            write(os.path.join(reg, f"{shape}_pinch_{side}.json"), single_pinch(side, shape))
    write(os.path.join(reg, "sphere_pinch_grasp_quality.json"), graded_pinch())
    write(os.path.join(reg, "cube_pinch_whole_hand_grasp_quality.json"), graded_whole_hand_pinch())
    write(os.path.join(reg, "slip_just_above_threshold.json"), slip_threshold(1.1))
    write(os.path.join(reg, "slip_just_below_threshold.json"), slip_threshold(0.9))
    write(os.path.join(reg, "torsion_held.json"), torsion(0.8))
    write(os.path.join(reg, "torsion_slipping.json"), torsion(1.25))
    write(os.path.join(reg, "heavy_object_slips.json"), heavy_object())
    write(os.path.join(reg, "thin_plate_by_its_edge.json"), thin_plate())
    write(os.path.join(reg, "mug_concave_mesh.json"), mug())
    write(os.path.join(reg, "stack_knocked_over.json"), knocked_stack())
    write(os.path.join(reg, "moving_platform.json"), moving_platform())
    write(os.path.join(reg, "rolling_ball.json"), rolling_ball())
    write(os.path.join(reg, "ping_pong_pinch_left.json"), ping_pong("left"))
    write(os.path.join(reg, "light_sphere_three_fingers.json"), tripod())
    write(os.path.join(reg, "tripod_holds_above_threshold.json"), tripod_threshold(1.05))
    write(os.path.join(reg, "tripod_slips_below_threshold.json"), tripod_threshold(0.95))
    write(os.path.join(reg, "tripod_holds_above_threshold_left_hand.json"), tripod_threshold(1.05, "left"))
    write(os.path.join(reg, "tripod_slips_below_threshold_left_hand.json"), tripod_threshold(0.95, "left"))
    write(os.path.join(reg, "five_fingers_hold_a_box.json"), five_fingers_box())
    write(os.path.join(reg, "tower_of_twenty.json"),
          tower(20, lambda i: 0.1, "a tower of 20 boxes", "Twenty 4 cm boxes of 100 g (mu 0.6) stacked on the table, on the soft step: they stand."))
    write(os.path.join(reg, "tower_of_mass_ratios.json"),
          tower(6, lambda i: 0.01 if i % 2 == 0 else 1.0, "a tower of 10 g and 1 kg boxes",
                "Six 4 cm boxes alternating 10 g and 1 kg (mu 0.6) stacked on the table, on the soft step: they stand."))
    write(os.path.join(reg, "sphere_squeezed_for_one_newton.json"), squeeze_3cm())
    write(os.path.join(reg, "wrist_turn_held_cylinder.json"), wrist_turn_held_cylinder())
    write(os.path.join(reg, "wrist_turn_knob.json"), wrist_turn_knob())
    write(os.path.join(reg, "paper_demo_whole_hand.json"), paper_demo_whole_hand())
    write(os.path.join(reg, "paper_demo_whole_hand_left.json"), paper_demo_whole_hand("left"))
    write(os.path.join(reg, "cradled_ball_in_palm.json"), cradled_ball_in_palm())
    write(os.path.join(reg, "middle_finger_knocks_block.json"), middle_finger_knocks_block())


main()
