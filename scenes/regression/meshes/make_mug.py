#!/usr/bin/env python3
"""Writes mug.glb, a concave mug made here (a cup as a solid of revolution and a handle of three
boxes, every shell closed and wound outwards), and mug_parts.json, its convex parts for dynamics
(32 wall prisms, the bottom, the three handle boxes). Metres; the cup stands on z = 0 about the z
axis, the handle on +x. Run: python3 make_mug.py"""
import json
import math
import os

import glb

N = 32                  # segments around
R_OUT, R_IN = 0.040, 0.035
HEIGHT, BOTTOM = 0.090, 0.006


def cup():
    # profile in (r, z), walked so that the revolved quads face outwards
    profile = [(0.0, 0.0), (R_OUT, 0.0), (R_OUT, HEIGHT), (R_IN, HEIGHT), (R_IN, BOTTOM), (0.0, BOTTOM)]
    verts, tris = [], []
    ring = {}
    for k, (r, z) in enumerate(profile):
        if r == 0.0:
            ring[k] = [len(verts)] * N
            verts.append((0.0, 0.0, z))
        else:
            ring[k] = []
            for i in range(N):
                a = 2 * math.pi * i / N
                ring[k].append(len(verts))
                verts.append((r * math.cos(a), r * math.sin(a), z))
    for k in range(len(profile) - 1):
        for i in range(N):
            j = (i + 1) % N
            a, b, c, d = ring[k][i], ring[k][j], ring[k + 1][j], ring[k + 1][i]
            for t in ((a, b, c), (a, c, d)):
                if len(set(t)) == 3:
                    tris.append(t)
    return verts, tris


def shell_volume(verts, tris):
    def cross(u, v):
        return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    return sum(sum(x * y for x, y in zip(verts[a], cross(verts[b], verts[c]))) for a, b, c in tris) / 6.0


def box_between(lo, hi):
    v, t = glb.box((hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, (hi[2] - lo[2]) / 2)
    c = [(l + h) / 2 for l, h in zip(lo, hi)]
    return [(x + c[0], y + c[1], z + c[2]) for x, y, z in v], t


HANDLE = [  # the arms reach 2 mm into the 5 mm wall, short of the inside
    ((R_OUT - 0.002, -0.006, 0.065), (R_OUT + 0.025, 0.006, 0.075)),
    ((R_OUT - 0.002, -0.006, 0.020), (R_OUT + 0.025, 0.006, 0.030)),
    ((R_OUT + 0.017, -0.006, 0.020), (R_OUT + 0.027, 0.006, 0.075)),
]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    verts, tris = cup()
    if shell_volume(verts, tris) < 0:
        tris = [(a, c, b) for a, b, c in tris]
    for lo, hi in HANDLE:
        v, t = box_between(lo, hi)
        base = len(verts)
        verts += v
        tris += [(a + base, b + base, c + base) for a, b, c in t]
    glb.write_glb(os.path.join(here, "mug.glb"), verts, tris, "mug")
    parts = []
    for i in range(N):
        a0, a1 = 2 * math.pi * i / N, 2 * math.pi * (i + 1) / N
        parts.append([[round(r * math.cos(a), 7), round(r * math.sin(a), 7), z]
                      for r in (R_IN, R_OUT) for a in (a0, a1) for z in (0.0, HEIGHT)])
    parts.append([[round(R_IN * math.cos(2 * math.pi * i / N), 7), round(R_IN * math.sin(2 * math.pi * i / N), 7), z]
                  for i in range(N) for z in (0.0, BOTTOM)])
    for lo, hi in HANDLE:
        parts.append([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    with open(os.path.join(here, "mug_parts.json"), "w") as f:
        json.dump(parts, f, separators=(",", ":"))
        f.write("\n")
    print(f"mug.glb: {len(verts)} vertices, {len(tris)} triangles; mug_parts.json: {len(parts)} convex parts")


main()
