"""Writes ring.glb, a flat ring for the regression scene ring_held_from_inside: an annulus of 16
sides (the hole's radius 2 cm, the outer 3.5 cm, 2 cm tall, from z = 0 up, axis z), closed and
wound outwards, so that the hole's wall meets itself in 16 concave creases, one at angle 0 and one
at pi; and ring_parts.json, its 16 convex segments for dynamics. Run: python3 make_ring.py"""
import json
import math
import os

import glb

N, R_IN, R_OUT, HEIGHT = 16, 0.02, 0.035, 0.02


def ring():
    verts, tris = [], []
    for i in range(N):
        a = 2 * math.pi * i / N
        c, s = math.cos(a), math.sin(a)
        for r, z in ((R_IN, 0.0), (R_IN, HEIGHT), (R_OUT, 0.0), (R_OUT, HEIGHT)):
            verts.append((round(r * c, 9), round(r * s, 9), z))
    for i in range(N):
        j = (i + 1) % N
        ib, it, ob, ot = 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3
        jb, jt, job, jot = 4 * j, 4 * j + 1, 4 * j + 2, 4 * j + 3
        tris += [(ob, job, jot), (ob, jot, ot)]  # outer wall, facing out
        tris += [(ib, jt, jb), (ib, it, jt)]  # the hole's wall, facing the axis
        tris += [(it, ot, jot), (it, jot, jt)]  # top
        tris += [(ib, job, ob), (ib, jb, job)]  # bottom
    return verts, tris


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    verts, tris = ring()
    glb.write_glb(os.path.join(here, "ring.glb"), verts, tris, "ring")
    parts = []
    for i in range(N):
        corners = [verts[4 * k + m] for k in (i, (i + 1) % N) for m in range(4)]
        parts.append([list(p) for p in corners])
    with open(os.path.join(here, "ring_parts.json"), "w") as f:
        json.dump(parts, f, separators=(",", ":"))
    print(f"ring.glb: {len(verts)} vertices, {len(tris)} triangles; ring_parts.json: {len(parts)} convex parts")


if __name__ == "__main__":
    main()
