#!/usr/bin/env python3
"""Seeded generator of open-plan offices for the scaling benchmark (issue 15, item 4).

    python3 bench/office/generate.py --cells 3x4 --lights cell --seed 1 --out /tmp/office_3x4

writes OUT/office.obj, office.mtl and office.json (a scene file `penumbra` loads). The office is a grid of
rows x cols cells of 4 x 4 m (height 2.7 m); each cell holds a furnished group modelled on
scenes/desk_chair (desk with legs, drawer and handle, monitor, keyboard, book, chair with legs, posts and
backrest, a box on the floor: 117 polygons), with a bookshelf (30 polygons) in a seeded fraction of the
cells, and its own floor and ceiling tile. The room's four walls are split per cell. Lights: `cell` puts a
1.0 x 0.6 m ceiling panel over every desk (Ke 10 W/m², desk_chair's), `room` one panel of the same size
in the middle of the room. The chair's turn, the book's and the floor box's and small offsets of the
objects come from the seed (random.Random(seed)): the same arguments write the same files.

Solver parameters are desk_chair's (ε_BF 5e-4 W, A_ε 0.002 m²), fixed, so that every cell is meshed
alike whatever the room's size. Standard library only.
"""

import argparse
import importlib.util
import json
import math
import os
import random

CELL = 4.0
HEIGHT = 2.7


def _shipped_generator():
    """scenes/generate.py (the shipped scenes' generator), loaded by path: both files are generate.py."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes", "generate.py")
    spec = importlib.util.spec_from_file_location("penumbra_scenes_generate", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Box faces in local corner coordinates and their order: the shipped generator's, so that the office's
# furniture is modelled exactly as scenes/desk_chair's
_SHIPPED = _shipped_generator()
BOX_FACES = _SHIPPED.BOX_FACES
BOX_ORDER = _SHIPPED.BOX_ORDER

MATERIALS = [
    ("wall", (0.75, 0.75, 0.75), (0, 0, 0)),
    ("ceiling", (0.8, 0.8, 0.8), (0, 0, 0)),
    ("floor", (0.55, 0.5, 0.45), (0, 0, 0)),
    ("wood", (0.6, 0.42, 0.26), (0, 0, 0)),
    ("metal", (0.35, 0.35, 0.38), (0, 0, 0)),
    ("fabric", (0.18, 0.28, 0.55), (0, 0, 0)),
    ("plastic_dark", (0.08, 0.08, 0.09), (0, 0, 0)),
    ("plastic_light", (0.7, 0.7, 0.68), (0, 0, 0)),
    ("book_red", (0.6, 0.12, 0.1), (0, 0, 0)),
    ("cardboard", (0.55, 0.4, 0.24), (0, 0, 0)),
    ("light", (0, 0, 0), (10, 10, 10)),
]


class Obj:
    def __init__(self):
        self.vertices = []  # (x, y, z) rounded to 1e-6 m
        self.index = {}
        self.objects = []  # (name, material, [faces as vertex index lists])

    def vid(self, p):
        key = tuple(round(c, 6) + 0.0 for c in p)
        if key not in self.index:
            self.vertices.append(key)
            self.index[key] = len(self.vertices)
        return self.index[key]

    def add(self, name, mat, faces):
        self.objects.append((name, mat, [[self.vid(p) for p in f] for f in faces]))

    def box(self, name, mat, lo, hi, xform, omit=()):
        faces = []
        for key in BOX_ORDER:
            if key in omit:
                continue
            faces.append([xform(tuple(hi[i] if b[i] else lo[i] for i in range(3))) for b in BOX_FACES[key]])
        self.add(name, mat, faces)

    def polygons(self):
        return sum(len(f) for _, _, f in self.objects)


def turn(angle, pivot, offset):
    """Rotation about the vertical through pivot (local coordinates), then a translation by offset. Vertical
    faces stay planar after rounding: their corners share two (x, z) columns."""
    s, c = math.sin(angle), math.cos(angle)

    def f(p):
        x, y, z = p[0] - pivot[0], p[1], p[2] - pivot[2]
        return (pivot[0] + c * x + s * z + offset[0], y, pivot[2] - s * x + c * z + offset[2])
    return f


def cell(o, rng, r, c, shelf):
    """One furnished 4 x 4 m cell with its origin at (c * 4, 0, r * 4); desk_chair's layout, jittered."""
    tag = "r%d_c%d" % (r, c)
    ox, oz = c * CELL + rng.uniform(-0.2, 0.2), r * CELL + rng.uniform(-0.2, 0.2)
    base = turn(0.0, (0, 0, 0), (ox, 0, oz))
    # Desk: top slab, four legs standing on the floor (no bottoms), drawer and its handle.
    o.box("desk_top_" + tag, "wood", (1.3, 0.72, 2.45), (2.7, 0.75, 3.15), base)
    for i, (x0, z0) in enumerate([(1.33, 2.48), (2.62, 2.48), (1.33, 3.07), (2.62, 3.07)]):
        o.box("desk_leg_%d_%s" % (i, tag), "metal", (x0, 0, z0), (x0 + 0.05, 0.72, z0 + 0.05), base, omit=("-y",))
    o.box("desk_drawer_" + tag, "wood", (2.18, 0.52, 2.5), (2.58, 0.72, 3.1), base)
    o.box("drawer_handle_" + tag, "metal", (2.33, 0.605, 2.48), (2.43, 0.625, 2.5), base)
    # Monitor, keyboard, a turned book on the desk.
    o.box("monitor_base_" + tag, "plastic_dark", (1.9, 0.75, 2.88), (2.1, 0.765, 3.04), base)
    o.box("monitor_neck_" + tag, "plastic_dark", (1.98, 0.765, 2.945), (2.02, 0.86, 2.965), base)
    o.box("monitor_screen_" + tag, "plastic_dark", (1.75, 0.86, 2.94), (2.25, 1.17, 2.97), base)
    o.box("keyboard_" + tag, "plastic_light", (1.78, 0.75, 2.56), (2.22, 0.77, 2.71), base)
    o.box("book_" + tag, "book_red", (1.43, 0.75, 2.695), (1.67, 0.785, 2.865),
          turn(rng.uniform(0, math.pi), (1.55, 0, 2.78), (ox, 0, oz)))
    # Chair, turned about its centre; legs without bottoms, posts and backrest at its rear.
    cx = turn(rng.uniform(-0.6, 0.6), (0, 0, 0), (ox + 1.85 + rng.uniform(-0.1, 0.1), 0, oz + 2.02))
    o.box("chair_seat_" + tag, "fabric", (-0.225, 0.41, -0.225), (0.225, 0.45, 0.225), cx)
    for i, (x0, z0) in enumerate([(-0.215, -0.215), (0.175, -0.215), (-0.215, 0.175), (0.175, 0.175)]):
        o.box("chair_leg_%d_%s" % (i, tag), "metal", (x0, 0, z0), (x0 + 0.04, 0.41, z0 + 0.04), cx, omit=("-y",))
    for i, x0 in enumerate([-0.215, 0.175]):
        o.box("chair_post_%d_%s" % (i, tag), "fabric", (x0, 0.45, -0.215), (x0 + 0.04, 0.92, -0.175), cx)
    o.box("chair_backrest_" + tag, "fabric", (-0.175, 0.6, -0.205), (0.175, 0.9, -0.185), cx)
    # A box on the floor (no bottom).
    o.box("floor_box_" + tag, "cardboard", (2.95, 0, 2.7), (3.35, 0.32, 3.05),
          turn(rng.uniform(0, math.pi), (3.15, 0, 2.875), (ox, 0, oz)), omit=("-y",))
    if shelf:
        # Bookshelf against the cell's -z side: two sides, a top and three boards (30 polygons).
        sx = turn(0.0, (0, 0, 0), (ox, 0, oz))
        o.box("shelf_side_0_" + tag, "wood", (0.3, 0, 0.3), (0.32, 1.8, 0.65), sx, omit=("-y",))
        o.box("shelf_side_1_" + tag, "wood", (1.28, 0, 0.3), (1.3, 1.8, 0.65), sx, omit=("-y",))
        o.box("shelf_top_" + tag, "wood", (0.32, 1.78, 0.3), (1.28, 1.8, 0.65), sx)
        for k, y in enumerate([0.4, 0.8, 1.2]):
            o.box("shelf_board_%d_%s" % (k, tag), "wood", (0.32, y, 0.3), (1.28, y + 0.02, 0.65), sx)


def light(o, name, x, z):
    """A 1.0 x 0.6 m panel 5 mm below the ceiling, facing down, centred at (x, z)."""
    y = HEIGHT - 0.005
    x0, x1, z0, z1 = x - 0.5, x + 0.5, z - 0.3, z + 0.3
    o.add(name, "light", [[(x1, y, z0), (x1, y, z1), (x0, y, z1), (x0, y, z0)]])


def office(rows, cols, lights, seed, shelf_fraction):
    rng = random.Random(seed)
    o = Obj()
    w, d = cols * CELL, rows * CELL
    # Floor and ceiling tiles per cell (facing inward), walls split per cell.
    for r in range(rows):
        for c in range(cols):
            x0, x1, z0, z1 = c * CELL, (c + 1) * CELL, r * CELL, (r + 1) * CELL
            o.add("floor_r%d_c%d" % (r, c), "floor", [[(x0, 0, z0), (x0, 0, z1), (x1, 0, z1), (x1, 0, z0)]])
            o.add("ceiling_r%d_c%d" % (r, c), "ceiling",
                  [[(x0, HEIGHT, z0), (x1, HEIGHT, z0), (x1, HEIGHT, z1), (x0, HEIGHT, z1)]])
    for c in range(cols):
        x0, x1 = c * CELL, (c + 1) * CELL
        o.add("wall_z0_%d" % c, "wall", [[(x0, 0, 0), (x1, 0, 0), (x1, HEIGHT, 0), (x0, HEIGHT, 0)]])
        o.add("wall_z1_%d" % c, "wall", [[(x1, 0, d), (x0, 0, d), (x0, HEIGHT, d), (x1, HEIGHT, d)]])
    for r in range(rows):
        z0, z1 = r * CELL, (r + 1) * CELL
        o.add("wall_x0_%d" % r, "wall", [[(0, 0, z1), (0, 0, z0), (0, HEIGHT, z0), (0, HEIGHT, z1)]])
        o.add("wall_x1_%d" % r, "wall", [[(w, 0, z0), (w, 0, z1), (w, HEIGHT, z1), (w, HEIGHT, z0)]])
    for r in range(rows):
        for c in range(cols):
            cell(o, rng, r, c, rng.random() < shelf_fraction)
            if lights == "cell":
                light(o, "light_r%d_c%d" % (r, c), c * CELL + 2.0, r * CELL + 2.3)
    if lights == "room":
        light(o, "light", w / 2, d / 2)
    return o


def cells_for(polygons):
    """rows x cols (cols ≥ rows, near square) whose office has about `polygons` polygons."""
    n = max(1, round(polygons / 128.0))
    rows = max(1, int(math.sqrt(n)))
    cols = max(1, round(n / rows))
    return rows, cols


def write(o, out, rows, cols, lights, seed):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "office.mtl"), "w") as f:
        for name, kd, ke in MATERIALS:
            f.write("newmtl %s\nKd %g %g %g\nKe %g %g %g\n\n" % ((name,) + kd + ke))
    with open(os.path.join(out, "office.obj"), "w") as f:
        f.write("# Penumbra office %dx%d, lights per %s, seed %d -- bench/office/generate.py\n" % (rows, cols, lights, seed))
        f.write("# %d polygons\nmtllib office.mtl\n" % o.polygons())
        for v in o.vertices:
            f.write("v %.6f %.6f %.6f\n" % v)
        for name, mat, faces in o.objects:
            f.write("o %s\nusemtl %s\n" % (name, mat))
            for face in faces:
                f.write("f " + " ".join(str(i) for i in face) + "\n")
    w, d = cols * CELL, rows * CELL
    scene = {
        "description": "Open-plan office, %d x %d cells of 4 x 4 m, lights per %s, seed %d" % (rows, cols, lights, seed),
        "obj": "office.obj",
        "cameras": [{"name": "main", "position": [0.6, 2.2, 0.6], "look_at": [w / 2, 0.5, d / 2], "up": [0, 1, 0],
                     "fov_y_deg": 60.0, "width": 320, "height": 240}],
        "exposure": 2.8,
        "solver": {"bf_eps": 0.0005, "min_area": 0.002, "rays": 16, "max_iterations": 12, "tolerance": 0.001},
    }
    with open(os.path.join(out, "office.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cells", help="ROWSxCOLS (default: from --polygons)")
    ap.add_argument("--polygons", type=int, default=1000, help="target polygon count when --cells is not given")
    ap.add_argument("--lights", choices=["cell", "room"], default="cell")
    ap.add_argument("--shelves", type=float, default=0.3, help="fraction of cells with a bookshelf")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.cells:
        rows, cols = (int(x) for x in a.cells.lower().split("x"))
    else:
        rows, cols = cells_for(a.polygons)
    o = office(rows, cols, a.lights, a.seed, a.shelves)
    write(o, a.out, rows, cols, a.lights, a.seed)
    print("%s: %d x %d cells, %d polygons" % (os.path.join(a.out, "office.json"), rows, cols, o.polygons()))


if __name__ == "__main__":
    main()
