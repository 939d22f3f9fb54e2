#!/usr/bin/env bash
# solve writes solution.glb beside solution.ply: read back by an independent GLB reader (Python standard
# library), its vertices are the PLY's (same order, same positions; among them other polygons' vertices
# lying on a leaf's edge, added to that leaf), it has no T-junction (lib/glb_tjunctions.py: the
# cornell box's fans from a corner had 188, the reading room's 2 206), _COLOR_SRGB equals the PLY's
# red green blue, COLOR_0 is linear in [0, 1] and its sRGB encoding matches those bytes, _RADIOSITY equals
# the PLY's radiosity; every index names a vertex.
# Usage: gltf_export.sh PENUMBRA SOURCE_DIR
set -u
. "$(dirname "$0")/lib/prologue.bash"
"$penumbra" solve "$src/scenes/cornell_box/cornell_box.json" --max-iterations 3 --samples 1 --out "$work/s" \
  >/dev/null 2>"$work/stderr" || { echo "FAIL solve: $(cat "$work/stderr")"; exit 1; }
/usr/bin/python3 - "$work/s/solution.glb" "$work/s/solution.ply" <<'PY'
import json, struct, sys

glb = open(sys.argv[1], "rb").read()
magic, version, length = struct.unpack_from("<III", glb, 0)
assert magic == 0x46546C67 and version == 2 and length == len(glb), (hex(magic), version, length, len(glb))
jlen, jtype = struct.unpack_from("<II", glb, 12)
assert jtype == 0x4E4F534A and jlen % 4 == 0
g = json.loads(glb[20:20 + jlen])
blen, btype = struct.unpack_from("<II", glb, 20 + jlen)
assert btype == 0x004E4942
bin_ = glb[28 + jlen:28 + jlen + blen]
assert g["asset"]["version"] == "2.0"
prim = g["meshes"][0]["primitives"][0]
assert prim["mode"] == 4

def read(name):
    a = g["accessors"][prim["attributes"][name] if name != "indices" else prim["indices"]]
    v = g["bufferViews"][a["bufferView"]]
    comps = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
    fmt = {5126: "f", 5121: "B", 5125: "I"}[a["componentType"]]
    size = struct.calcsize(fmt)
    assert v["byteOffset"] % 4 == 0 and v["byteLength"] == a["count"] * comps * size
    flat = struct.unpack_from("<%d%s" % (a["count"] * comps, fmt), bin_, v["byteOffset"])
    return [flat[i:i + comps] for i in range(0, len(flat), comps)]

pos, col, srgb, rad, idx = read("POSITION"), read("COLOR_0"), read("_COLOR_SRGB"), read("_RADIOSITY"), read("indices")

# The PLY (binary little endian: float x y z, float radiosity r g b, uchar red green blue)
ply = open(sys.argv[2], "rb").read()
end = ply.index(b"end_header\n") + len(b"end_header\n")
header = ply[:end].decode()
nv = int(header.split("element vertex ")[1].split()[0])
assert nv == len(pos), (nv, len(pos))
rec = struct.Struct("<6f3B")
for i in range(nv):
    x, y, z, r, gg, b, R, G, B = rec.unpack_from(ply, end + i * rec.size)
    assert (x, y, z) == pos[i], (i, (x, y, z), pos[i])
    assert (r, gg, b) == rad[i], (i, (r, gg, b), rad[i])
    assert (R, G, B, 255) == srgb[i], (i, (R, G, B), srgb[i])

def enc(c):  # linear -> 8-bit sRGB
    s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
    return int(round(255 * s))

bad = 0
for c, s in zip(col, srgb):
    assert all(0 <= x <= 1 for x in c)
    bad += any(abs(enc(c[k]) - s[k]) > 1 for k in range(3))
assert bad == 0, "%d vertices whose COLOR_0 does not encode to _COLOR_SRGB" % bad
assert len(idx) % 3 == 0 and all(0 <= i[0] < len(pos) for i in idx)
lit = sum(1 for s in srgb if max(s[:3]) > 0)
assert lit > nv // 2, "only %d of %d vertices lit" % (lit, nv)
print("solution.glb: %d vertices, %d triangles, matches solution.ply" % (nv, len(idx) // 3))
PY
[ $? -eq 0 ] || exit 1
/usr/bin/python3 "$src/tests/cli/lib/glb_tjunctions.py" "$work/s/solution.glb" --max 0 || { echo "FAIL: T-junctions in solution.glb"; exit 1; }
"$penumbra" solve "$src/scenes/reading_room/reading_room.json" --max-iterations 2 --samples 1 --out "$work/rr" \
  >/dev/null 2>"$work/stderr" || { echo "FAIL solve reading_room: $(cat "$work/stderr")"; exit 1; }
/usr/bin/python3 "$src/tests/cli/lib/glb_tjunctions.py" "$work/rr/solution.glb" --max 0 || { echo "FAIL: T-junctions in the reading room's solution.glb"; exit 1; }
# Read back by penumbra itself (glTF import): the same surface, every triangle kept.
"$penumbra" info --json "$work/s/solution.glb" >"$work/glb.json" 2>/dev/null || { echo "FAIL info solution.glb"; exit 1; }
"$penumbra" info --json "$src/scenes/cornell_box/cornell_box.json" >"$work/obj.json" 2>/dev/null
/usr/bin/python3 - "$work/glb.json" "$work/obj.json" "$work/s/solution.glb" <<'PY'
import json, struct, sys
g, o = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
glb = open(sys.argv[3], "rb").read()
jlen = struct.unpack_from("<I", glb, 12)[0]
gl = json.loads(glb[20:20 + jlen])
triangles = gl["accessors"][gl["meshes"][0]["primitives"][0]["indices"]]["count"] // 3
kinds = [w["kind"] for w in g["warnings"]]
assert g["polygons"] == triangles, (g["polygons"], triangles, g["warnings"])
assert abs(g["total_area"] - o["total_area"]) < 1e-6 * o["total_area"], (g["total_area"], o["total_area"])
assert "zero_area_face" not in kinds, g["warnings"]
for a, b in zip(g["bounds"]["min"] + g["bounds"]["max"], o["bounds"]["min"] + o["bounds"]["max"]):
    assert abs(a - b) < 1e-6, (g["bounds"], o["bounds"])
print("solution.glb read back: %d triangles, total area %.6g as the scene's" % (triangles, g["total_area"]))
PY
