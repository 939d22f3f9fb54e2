#!/usr/bin/env python3
"""Variants of scenes/desk_chair with mesh boundaries along contact outlines, made by splitting polygons
(the solver is unchanged): the measurement behind docs/results.md, "Where the dark bias comes from".

  ceiling  the ceiling cut along the light's outline (3x3 pieces): the patch hidden above the light,
           which hangs 5 mm below the ceiling, becomes its own polygon
  desk     the desk top's top face cut along the keyboard's and monitor base's footprints (5x5), its
           underside along the drawer's (3x3); the rotated book is not cut
  both     both
  all      both, and the drawer front cut along the handle's footprint (3x3)
  none     no cut (with --ceiling-camera: the shipped scene seen from below; penumbra's own
           contact split, hierarchy/contact.cpp, now makes these cuts for every scene)

Usage: split_desk_chair.py VARIANT OUT_DIR  (writes OUT_DIR/desk_chair.obj, .mtl, desk_chair_VARIANT.json;
optionally --ceiling-camera for the view from below used for the ring round the light)
"""
import json
import os
import shutil
import sys

SRC = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "desk_chair")


def rects(xs, zs, y, up, first_vertex, material, plane="y"):
    """Axis-aligned rectangles of the grid xs x zs at height y, facing +y (up) or -y; with plane "z" the
    grid is xs x ys at depth y, facing +z (up) or -z."""
    out, v = [], first_vertex
    for a in range(len(xs) - 1):
        for b in range(len(zs) - 1):
            x0, x1, z0, z1 = xs[a], xs[a + 1], zs[b], zs[b + 1]
            pts = [(x0, z0), (x0, z1), (x1, z1), (x1, z0)]
            if (not up) != (plane == "z"):
                pts = pts[::-1]
            coords = [(x, y, z) if plane == "y" else (x, z, y) for x, z in pts]
            out += [f"v {x} {yy} {z}" for x, yy, z in coords] + [f"usemtl {material}", f"f {v + 1} {v + 2} {v + 3} {v + 4}"]
            v += 4
    return out, v


def main():
    variant, out = sys.argv[1], sys.argv[2]
    lines = open(os.path.join(SRC, "desk_chair.obj")).read().split("\n")
    verts, obj, mat, faces = [], None, {}, []
    for i, l in enumerate(lines):
        if l.startswith("o "):
            obj = l[2:]
        elif l.startswith("v "):
            verts.append(tuple(map(float, l.split()[1:])))
        elif l.startswith("usemtl "):
            mat.setdefault(obj, l.split()[1])
        elif l.startswith("f "):
            faces.append((i, obj))
    nv, new = len(verts), []
    for i, o in faces:
        ys = {verts[int(t.split("/")[0]) - 1][1] for t in lines[i].split()[1:]}
        cut = None
        if variant in ("ceiling", "both", "all") and o == "ceiling":
            cut = ([0, 1.5, 2.5, 4], [0, 2, 2.6, 4], 2.7, False)
        if variant in ("desk", "both", "all") and o == "desk_top" and ys == {0.75}:
            cut = ([1.3, 1.78, 1.9, 2.1, 2.22, 2.7], [2.45, 2.56, 2.71, 2.88, 3.04, 3.15], 0.75, True)
        if variant in ("desk", "both", "all") and o == "desk_top" and ys == {0.72}:
            cut = ([1.3, 2.18, 2.58, 2.7], [2.45, 2.5, 3.1, 3.15], 0.72, False)
        zs_ = {verts[int(t.split("/")[0]) - 1][2] for t in lines[i].split()[1:]}
        if variant == "all" and o == "desk_drawer" and zs_ == {2.5}:
            cut = ([2.18, 2.33, 2.43, 2.58], [0.52, 0.605, 0.625, 0.72], 2.5, False, "z")
        if cut:
            lines[i] = "# face split below"
            pieces, nv = rects(*cut[:4], nv, mat[o], *cut[4:])
            new += [f"o {o}"] + pieces
    os.makedirs(out, exist_ok=True)
    open(os.path.join(out, "desk_chair.obj"), "w").write("\n".join(lines + new) + "\n")
    shutil.copy(os.path.join(SRC, "desk_chair.mtl"), out)
    scene = json.load(open(os.path.join(SRC, "desk_chair.json")))
    if "--ceiling-camera" in sys.argv:
        scene["cameras"] = [{"name": "ceiling", "position": [2.0, 1.0, 0.4], "look_at": [2.0, 2.7, 2.3],
                             "up": [0.0, 1.0, 0.0], "fov_y_deg": 75.0, "width": 256, "height": 192}]
    json.dump(scene, open(os.path.join(out, f"desk_chair_{variant}.json"), "w"), indent=2)


if __name__ == "__main__":
    main()
