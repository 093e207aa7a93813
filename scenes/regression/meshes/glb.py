"""A minimal glTF 2.0 binary (.glb) writer for triangle meshes, with no dependencies: one mesh of
one TRIANGLES primitive (float32 positions, uint32 indices) per file. Used by the scripts that
make the project's example and test meshes; positions in metres."""
import json
import struct


def glb_bytes(vertices, triangles, name="mesh"):
    """vertices: [(x, y, z)], triangles: [(i, j, k)] wound counter-clockwise seen from outside."""
    pos = b"".join(struct.pack("<3f", *v) for v in vertices)
    idx = b"".join(struct.pack("<3I", *t) for t in triangles)
    lo = [min(v[i] for v in vertices) for i in range(3)]
    hi = [max(v[i] for v in vertices) for i in range(3)]
    doc = {
        "asset": {"version": "2.0", "generator": "graspsim glb.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": name}],
        "meshes": [{"name": name, "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(pos) + len(idx)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(vertices), "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5125, "count": 3 * len(triangles), "type": "SCALAR"},
        ],
    }
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = pos + idx
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def write_glb(path, vertices, triangles, name="mesh"):
    with open(path, "wb") as f:
        f.write(glb_bytes(vertices, triangles, name))


def box(hx, hy, hz):
    """A closed box centred on the origin, 12 triangles wound outwards."""
    v = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    # vertex index = 4 * (x > 0) + 2 * (y > 0) + (z > 0)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = []
    for a, b, c, d in quads:
        t += [(a, b, c), (a, c, d)]
    return v, t
