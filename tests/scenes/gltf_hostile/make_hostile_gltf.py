#!/usr/bin/env python3
"""Writes the hostile glTF corpus (cases.txt lists what each mesh must say): accessors whose
numbers wrap a careless bounds check, deep nesting, instancing bombs, buffers named many times,
images nobody needs, URIs that try to leave the mesh's folder in every spelling, NUL bytes, and
what glTF 2.0 forbids. Every mesh is in mesh/; outside.bin beside that folder is a buffer that
would make the traversal meshes load, were it ever read."""
import base64
import copy
import json
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))
mesh_dir = os.path.join(here, "mesh")
os.makedirs(mesh_dir, exist_ok=True)
cases = []


def box_data():
    v = [(sx * 0.01, sy * 0.01, sz * 0.01) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = []
    for a, b, c, d in quads:
        t += [(a, b, c), (a, c, d)]
    pos = b"".join(struct.pack("<3f", *x) for x in v)
    idx = b"".join(struct.pack("<3I", *x) for x in t)
    return pos, idx


POS, IDX = box_data()
BIN = POS + IDX


def box_doc(uri=None):
    """A valid 2 cm box; its buffer a data URI unless `uri` names a file."""
    if uri is None:
        uri = "data:application/octet-stream;base64," + base64.b64encode(BIN).decode()
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(BIN), "uri": uri}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(POS)},
            {"buffer": 0, "byteOffset": len(POS), "byteLength": len(IDX)},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5125, "count": 36, "type": "SCALAR"},
        ],
    }


def glb(doc_text, binary, version=2):
    text = doc_text.encode() if isinstance(doc_text, str) else doc_text
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, version, 12 + len(chunks)) + chunks


def write(name, content, expected):
    with open(os.path.join(mesh_dir, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())
    cases.append((name, expected))


def write_doc(name, doc, expected):
    write(name, json.dumps(doc, separators=(",", ":")), expected)


def mutated(edit):
    d = box_doc()
    edit(d)
    return d


write_doc("box_ok.gltf", box_doc(), "")
write("box_ok.glb", glb(json.dumps(mutated(lambda d: d["buffers"][0].pop("uri"))), BIN), "")

# --- accessors and buffer views whose numbers wrap an unchecked sum or product
W = 2**64
for name, edit, expected in [
    ("count_2e62.gltf", lambda d: d["accessors"][0].update(count=2**62), "/accessors/0: 4611686018427387904 elements"),
    ("count_max.gltf", lambda d: d["accessors"][1].update(count=W - 1), "/accessors/1: 18446744073709551615 elements"),
    # (count - 1) * 12 + 12 wraps to 8: a check of the product passes, the loop reads far past the end
    ("count_wraps_small.gltf", lambda d: d["accessors"][0].update(count=(W // 12) + 1), "/accessors/0: 1537228672809129302 elements of 12 bytes every 12 from byte 0 run past"),
    ("accessor_offset_wraps.gltf", lambda d: d["accessors"][0].update(byteOffset=W - 8), "/accessors/0: 8 elements of 12 bytes"),
    ("accessor_offset_2e63.gltf", lambda d: d["accessors"][1].update(byteOffset=2**63), "/accessors/1: 36 elements"),
    ("view_offset_wraps.gltf", lambda d: d["bufferViews"][1].update(byteOffset=W - 16), "/bufferViews/1: bytes 18446744073709551600"),
    ("view_length_max.gltf", lambda d: d["bufferViews"][0].update(byteLength=W - 1), "/bufferViews/0: bytes 0 + 18446744073709551615"),
    ("view_stride_small.gltf", lambda d: d["bufferViews"][0].update(byteStride=4), "/bufferViews/0/byteStride: 4 bytes, less than one element"),
    ("view_stride_out_of_range.gltf", lambda d: d["bufferViews"][0].update(byteStride=2**62), "/bufferViews/0/byteStride: expected a byte stride from 4 to 252"),
    ("stride_runs_past.gltf", lambda d: d["bufferViews"][0].update(byteStride=252), "/accessors/0: 8 elements of 12 bytes every 252"),
    ("count_negative.gltf", lambda d: d["accessors"][0].update(count=-1), "/accessors/0/count: expected a whole number from 0 to 2^64 - 1, found -1"),
    ("count_float.gltf", lambda d: d["accessors"][0].update(count=1e30), "/accessors/0/count: expected a whole number"),
    ("count_zero.gltf", lambda d: d["accessors"][0].update(count=0), "/accessors/0/count: 0"),
    ("buffer_index_huge.gltf", lambda d: d["bufferViews"][0].update(buffer=2**40), "/bufferViews/0/buffer: expected an index"),
]:
    write_doc(name, mutated(edit), expected)

# --- nesting: tinygltf's parser recursed once per level
deep = '{"asset":{"version":"2.0"},"extras":' + "[" * 15000 + "]" * 15000 + "}"
write("deep_extras.gltf", deep, "line 1: JSON nested deeper than 64 levels")
write("deep_strings.gltf", '{"asset":{"version":"2.0"},"extras":"' + "[" * 20000 + '"}', "holds no triangles")
write("deep_glb.glb", glb('{"asset":{"version":"2.0"},"x":' + "{\"a\":" * 15000 + "0" + "}" * 15000 + "}", BIN),
      "JSON nested deeper than 64 levels")

# --- instancing bombs: node i names node i + 1 twice, 40 levels (2^40 instances)
bomb = box_doc()
bomb["nodes"] = [{"children": [i + 1, i + 1]} for i in range(40)] + [{"mesh": 0}]
write_doc("bomb_doubled_children.gltf", bomb, "/nodes/0/children/1: node 1 is a child of node 0 already")
bomb = box_doc()
bomb["nodes"] = [{"children": [i + 1]} for i in range(40)] + [{"mesh": 0}] + [{"children": [i + 1]} for i in range(41, 80)]
bomb["nodes"][79]["children"] = [1]  # a second parent from another branch
write_doc("bomb_two_parents.gltf", bomb, "node 1 is a child of node 0 already")
cycle = box_doc()
cycle["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
write_doc("bomb_cycle.gltf", cycle, "/scenes/0/nodes/0: node 0 is a root of the scene and a child of node 1")
deep_tree = box_doc()
deep_tree["nodes"] = [{"children": [i + 1]} for i in range(70)] + [{"mesh": 0}]
write_doc("deep_node_tree.gltf", deep_tree, "the node hierarchy is deeper than 64 levels")
flat = box_doc()
flat["nodes"] = [{"children": list(range(1, 10002))}] + [{"mesh": 0} for _ in range(10001)]
write_doc("bomb_flat_instances.gltf", flat, "places more than 10000 meshes")
roots = box_doc()
roots["scenes"] = [{"nodes": [0, 0]}]
write_doc("root_twice.gltf", roots, "/scenes/0/nodes/1: node 0 is named twice as a root")
# 2000 instances of a mesh of 3,600 triangles (one-byte indices into the box's corners): 7.2
# million triangles, refused from the accessors' counts before a vertex is read
tris = bytes(i for _ in range(300) for t in [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5)] * 3 for i in t)
many = box_doc(uri="data:application/octet-stream;base64," + base64.b64encode(BIN + tris).decode())
many["buffers"][0]["byteLength"] = len(BIN + tris)
many["bufferViews"].append({"buffer": 0, "byteOffset": len(BIN), "byteLength": len(tris)})
many["accessors"].append({"bufferView": 2, "componentType": 5121, "count": len(tris), "type": "SCALAR"})
many["meshes"][0]["primitives"][0]["indices"] = 2
many["nodes"] = [{"children": list(range(1, 2001))}] + [{"mesh": 0} for _ in range(2000)]
write_doc("bomb_triangles.gltf", many, "2000 mesh instances add up to 7200000 triangles and 16000 vertices; at most 2000000 triangles")

# --- strict where glTF is strict
write("glb_version_1.glb", glb(json.dumps(box_doc(uri="x.bin")), BIN, version=1), "a .glb of version 1: only glTF 2.0")
write("glb_trailing_bytes.glb", glb(json.dumps(box_doc()), BIN) + b"\0\0\0\0", "the .glb header gives a length of")
write_doc("asset_version_1.gltf", mutated(lambda d: d["asset"].update(version="1.0")), "/asset/version: expected a glTF version \"2.x\"")
write_doc("asset_version_3.gltf", mutated(lambda d: d["asset"].update(version="3.0")), "/asset/version: expected a glTF version \"2.x\"")
write_doc("asset_min_version.gltf", mutated(lambda d: d["asset"].update(minVersion="2.1")), "/asset/minVersion: expected a minimum version")
write_doc("asset_missing.gltf", mutated(lambda d: d.pop("asset")), "/: missing key \"asset\"")
write_doc("base64_trailing_garbage.gltf", mutated(lambda d: d["buffers"][0].update(uri=d["buffers"][0]["uri"] + "!!!!")),
          "has a character that is not base64 at position 320")
write_doc("base64_length.gltf", mutated(lambda d: d["buffers"][0].update(uri=d["buffers"][0]["uri"] + "AB")),
          "has base64 data whose length is not a multiple of 4")
write_doc("base64_inner_padding.gltf", mutated(lambda d: d["buffers"][0].update(uri=d["buffers"][0]["uri"][:-8] + "AA==AAAA")),
          "is not base64 at position")
write_doc("data_uri_text.gltf", mutated(lambda d: d["buffers"][0].update(uri="data:text/plain,hello")), "is a data URI that is not base64")
write_doc("matrix_last_row.gltf", mutated(lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])),
          "/nodes/0/matrix: the last row is not 0 0 0 1")
write_doc("matrix_and_trs.gltf", mutated(lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], scale=[2, 2, 2])),
          "/nodes/0: a node with both \"matrix\" and translation")
text = json.dumps(box_doc(), separators=(",", ":"))
write("duplicate_key.gltf", text.replace('"count":8,', '"count":8,"count":800000,', 1), "/accessors/0/count: the key \"count\" is given twice")
write("duplicate_top_key.gltf", text[:-1] + ',"asset":{"version":"2.0"}}', "/asset: the key \"asset\" is given twice")
write_doc("huge_box.gltf", mutated(lambda d: d["nodes"][0].update(scale=[2000, 2000, 2000])), "the mesh is 40 m across once scaled")

# --- files stay in the mesh's folder: outside.bin would make each of these load, were it read
with open(os.path.join(here, "outside.bin"), "wb") as f:
    f.write(BIN)
with open(os.path.join(mesh_dir, "inside.bin"), "wb") as f:
    f.write(BIN)
link = os.path.join(mesh_dir, "link_out.bin")
if os.path.lexists(link):
    os.remove(link)
os.symlink("../outside.bin", link)
for name, uri, expected in [
    ("uri_dotdot.gltf", "../outside.bin", "leaves the mesh's folder"),
    ("uri_dotdot_percent.gltf", "%2e%2e/outside.bin", "leaves the mesh's folder"),
    ("uri_dotdot_percent_upper.gltf", "%2E%2E%2Foutside.bin", "leaves the mesh's folder"),
    ("uri_sub_dotdot.gltf", "sub/../../outside.bin", "leaves the mesh's folder"),
    ("uri_dot_dotdot.gltf", "./sub/./../../outside.bin", "leaves the mesh's folder"),
    ("uri_absolute.gltf", "/etc/passwd", "is an absolute path"),
    ("uri_absolute_percent.gltf", "%2fetc/passwd", "is an absolute path"),
    ("uri_file_scheme.gltf", "file:///etc/passwd", "has a scheme"),
    ("uri_backslash.gltf", "..\\outside.bin", "holds a backslash"),
    ("uri_backslash_percent.gltf", "..%5Coutside.bin", "holds a backslash"),
    ("uri_nul_percent.gltf", "inside.bin%00../../outside.bin", "holds a NUL byte"),
    ("uri_nul_raw.gltf", "inside.bin\u0000/../../outside.bin", "holds a NUL byte"),
    ("uri_bad_percent.gltf", "%zz/outside.bin", "has a '%' not followed by two hex digits"),
    ("uri_symlink_out.gltf", "link_out.bin", "leaves the mesh's folder (through a symbolic link)"),
    ("uri_cwd_only.gltf", "cwd_only.bin", "cwd_only.bin': cannot open: No such file or directory"),
]:
    write_doc(name, box_doc(uri=uri), expected)
# images are never opened, whatever they name
images = box_doc(uri="inside.bin")
images["images"] = [{"uri": u} for u in ["../../../../etc/passwd", "/etc/passwd", "%2e%2e/outside.bin", "inside.bin"] * 50]
images["textures"] = [{"source": 0}]
write_doc("images_everywhere.gltf", images, "")
# 24 buffers naming one file: read once
shared = box_doc(uri="inside.bin")
shared["buffers"] = [{"byteLength": len(BIN), "uri": "inside.bin"}] * 12 + [{"byteLength": len(BIN), "uri": "./sub/../inside.bin"}] * 12
shared["bufferViews"][1]["buffer"] = 23
write_doc("buffers_one_file.gltf", shared, "")

with open(os.path.join(here, "cases.txt"), "w") as f:
    f.write("# The hostile glTF corpus (make_hostile_gltf.py writes it): each mesh in mesh/ must be refused\n")
    f.write("# with one line of error containing the text (an empty text: it must load), opening no file\n")
    f.write("# outside mesh/.\n# mesh<TAB>expected text\n")
    for name, expected in cases:
        f.write(f"{name}\t{expected}\n")
