"""Seeded generator of degenerate scenes for the discontinuity-mesh stress corpus (issue 11).

Every scene is a small interior built on an integer grid (1/8 of a unit) so that contacts are exact
coincidences: furniture standing on the floor and against walls, boxes touching boxes, lights mounted
flush with a ceiling, partition walls whose top lies in the light's plane or that pass through the light,
small quads with an edge in a wall's plane, edges parallel to the light's edges, tilted plates. A scene is
then, by its seed, kept snapped, perturbed by noise (1e-12 to 1e-3 of the scene size, per polygon, so
faces stay planar), rotated about the vertical, and scaled by 1e-3 to 1e3.

generate(seed) returns a Scene description (polygons, materials, camera); write(scene, dir) writes
scene.obj, scene.mtl and scene.json. The same seed gives the same bytes (Python's random.Random).
"""
import math
import os
import random

GRID = 1.0 / 8.0  # snapped coordinates are multiples of this (exact binary fractions)


class Scene:
    def __init__(self, seed):
        self.seed = seed
        self.polygons = []  # (name, material, [(x, y, z), ...]) counter-clockwise seen from the front
        self.features = []
        self.scale = 1.0
        self.noise = 0.0
        self.rotation = 0.0
        self.height = 2.0
        self.camera = None

    def add(self, name, material, pts):
        self.polygons.append((name, material, [tuple(float(c) for c in p) for p in pts]))


def quad(a, b, c, d):
    return [a, b, c, d]


def box_faces(x0, x1, y0, y1, z0, z1, bottom=True):
    """The faces of an axis-aligned box, outward normals (counter-clockwise seen from outside)."""
    faces = [
        quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)),  # top, +z
        quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)),  # -y
        quad((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)),  # +x
        quad((x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)),  # +y
        quad((x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)),  # -x
    ]
    if bottom:
        faces.append(quad((x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (x0, y0, z0)))  # -z
    return faces


def snap(v):
    return round(v / GRID) * GRID


def generate(seed):
    rng = random.Random(seed * 7919 + 17)
    s = Scene(seed)
    g = lambda lo, hi: rng.randint(int(round(lo / GRID)), int(round(hi / GRID))) * GRID  # noqa: E731
    half = g(1.5, 3.0)  # room half-width
    H = g(1.5, 3.0)  # ceiling height
    s.height = H
    # The light: a rectangle facing down, flush with the ceiling, hanging below it, or free.
    lw, ld = g(0.25, 1.0), g(0.25, 1.0)
    lx0, ly0 = g(-half + 0.25, half - 0.25 - lw), g(-half + 0.25, half - 0.25 - ld)
    lx1, ly1 = lx0 + lw, ly0 + ld
    mount = rng.choice(["flush", "flush", "hang", "free"])
    zl = H if mount == "flush" else H - g(0.125, 0.5)
    s.features.append("light_" + mount)
    light = quad((lx0, ly0, zl), (lx0, ly1, zl), (lx1, ly1, zl), (lx1, ly0, zl))  # normal -z
    s.add("light", "light", light)

    # Floor: one quad, or split in two or four (shared edges, possibly T-junctions).
    split = rng.choice([1, 1, 2, 4])
    if split == 1:
        s.add("floor", "floor", quad((-half, -half, 0), (half, -half, 0), (half, half, 0), (-half, half, 0)))
    else:
        xm = g(-half + 0.5, half - 0.5)
        ym = g(-half + 0.5, half - 0.5) if split == 4 else None
        s.features.append("split_floor")
        xs = [(-half, xm), (xm, half)]
        ys = [(-half, ym), (ym, half)] if ym is not None else [(-half, half)]
        for i, (a, b) in enumerate(xs):
            for j, (c, d) in enumerate(ys):
                s.add("floor_%d_%d" % (i, j), "floor", quad((a, c, 0), (b, c, 0), (b, d, 0), (a, d, 0)))

    # Walls (inward normals), from the floor to the ceiling height: their tops lie in the light's plane
    # when the light is flush.
    walls = []
    if rng.random() < 0.7:
        for side in rng.sample(["-x", "+x", "-y", "+y"], rng.randint(1, 4)):
            if side == "-x":
                pts = quad((-half, -half, 0), (-half, half, 0), (-half, half, H), (-half, -half, H))
            elif side == "+x":
                pts = quad((half, half, 0), (half, -half, 0), (half, -half, H), (half, half, H))
            elif side == "-y":
                pts = quad((half, -half, 0), (-half, -half, 0), (-half, -half, H), (half, -half, H))
            else:
                pts = quad((-half, half, 0), (half, half, 0), (half, half, H), (-half, half, H))
            walls.append(side)
            s.add("wall" + side, "wall", pts)
        s.features.append("walls")

    # A ceiling around a flush light: four quads sharing the light's edges (the light set into it).
    if mount == "flush" and rng.random() < 0.6:
        s.features.append("ceiling_around_light")
        for name, (a, b, c, d) in {
            "c_w": (-half, lx0, -half, half), "c_e": (lx1, half, -half, half),
            "c_s": (lx0, lx1, -half, ly0), "c_n": (lx0, lx1, ly1, half)}.items():
            if b > a and d > c:
                s.add("ceiling_" + name, "wall", quad((a, c, H), (a, d, H), (b, d, H), (b, c, H)))

    features = ["box_on_floor", "box_against_wall", "boxes_touching", "box_touching_light",
                "wall_through_light", "wall_top_in_light_plane", "quad_edge_in_wall_plane",
                "plate", "table", "bar_parallel_to_light", "stacked_boxes"]
    chosen = rng.sample(features, rng.randint(1, 4))
    boxes = []

    def add_box(name, x0, x1, y0, y1, z0, z1, bottom):
        boxes.append((x0, x1, y0, y1, z0, z1))
        for k, f in enumerate(box_faces(x0, x1, y0, y1, z0, z1, bottom)):
            s.add("%s_%d" % (name, k), "box", f)

    def rand_box_xy(wmax=1.0):
        w, d = g(0.125, wmax), g(0.125, wmax)
        x0, y0 = g(-half, half - w), g(-half, half - d)
        return x0, x0 + w, y0, y0 + d

    for f in chosen:
        s.features.append(f)
        if f == "box_on_floor":
            for k in range(rng.randint(1, 2)):
                x0, x1, y0, y1 = rand_box_xy()
                add_box("box%d" % k, x0, x1, y0, y1, 0, g(0.125, H * 0.6), rng.random() < 0.5)
        elif f == "box_against_wall":
            w, d = g(0.125, 0.75), g(0.125, 1.0)
            y0 = g(-half, half - d)
            add_box("wallbox", -half, -half + w, y0, y0 + d, 0, g(0.25, H * 0.7), rng.random() < 0.5)
        elif f == "boxes_touching":
            x0, x1, y0, y1 = rand_box_xy(0.75)
            z1 = g(0.25, H * 0.5)
            add_box("ta", x0, x1, y0, y1, 0, z1, False)
            # The second shares the plane x = x1, overlapping part of [y0, y1] (or exactly).
            w2 = g(0.125, 0.75)
            y2 = y0 + rng.choice([0, g(-0.25, 0.25)])
            add_box("tb", x1, x1 + w2, y2, y2 + (y1 - y0), 0, rng.choice([z1, g(0.125, H * 0.5)]), False)
        elif f == "box_touching_light":
            # A box whose top lies in the light's plane, beside the light (sharing the line x = lx1) or
            # overlapping its footprint's edge.
            w, d = g(0.125, 0.5), g(0.125, 0.5)
            x0 = lx1 if rng.random() < 0.6 else lx1 - GRID
            y0 = ly0 + rng.choice([0, g(-0.25, 0.25)])
            add_box("lightbox", x0, x0 + w, y0, y0 + d, zl - g(0.125, 0.75), zl, True)
        elif f == "wall_through_light":
            # A partition wall whose plane cuts the light (x = c inside [lx0, lx1]).
            c = snap((lx0 + lx1) / 2) if rng.random() < 0.5 else g(lx0, lx1)
            top = rng.choice([zl, H, zl + g(0.125, 0.5)])
            y0, y1 = g(-half, ly0), g(ly1, half)
            s.add("partition", "wall", quad((c, y0, 0), (c, y1, 0), (c, y1, top), (c, y0, top)))
        elif f == "wall_top_in_light_plane":
            c = g(-half + 0.25, half - 0.25)
            y0, y1 = g(-half, 0), g(0, half)
            s.add("screen", "wall", quad((c, y1, 0), (c, y0, 0), (c, y0, zl), (c, y1, zl)))
        elif f == "quad_edge_in_wall_plane":
            # Issue 11's reproduction 1: a wall at x = c and a small horizontal quad with an edge in it.
            c = g(lx0 - 0.5, lx1)
            s.add("wall2", "wall", quad((c, -half, H), (c, half, H), (c, half, 0), (c, -half, 0)))
            w = g(0.125, 0.25)
            y0, z = g(-1, 1), g(0.25, zl - 0.25)
            s.add("tab", "box", quad((c, y0, z), (c + w, y0, z), (c + w, y0 + w, z), (c, y0 + w, z)))
        elif f == "plate":
            # A tilted plate (not axis-aligned): a rectangle rotated about a random axis.
            cx, cy, cz = g(-1, 1), g(-1, 1), g(0.25, zl - 0.25)
            a, b = g(0.125, 0.5), g(0.125, 0.5)
            th, ph = rng.uniform(0, math.pi), rng.uniform(0, math.pi / 2)
            u = (math.cos(th), math.sin(th), 0.0)
            v = (-math.sin(th) * math.cos(ph), math.cos(th) * math.cos(ph), math.sin(ph))
            pts = [(cx + su * a * u[0] + sv * b * v[0], cy + su * a * u[1] + sv * b * v[1],
                    cz + su * a * u[2] + sv * b * v[2]) for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            s.add("plate", "box", pts)
        elif f == "table":
            x0, x1, y0, y1 = rand_box_xy(1.0)
            if x1 - x0 < 0.5:
                x1 = x0 + 0.5
            if y1 - y0 < 0.5:
                y1 = y0 + 0.5
            top = g(0.5, min(1.0, zl - 0.25))
            t = GRID
            add_box("tabletop", x0, x1, y0, y1, top - t, top, True)
            for k, (a, b) in enumerate(((x0, y0), (x1 - t, y0), (x0, y1 - t), (x1 - t, y1 - t))):
                add_box("leg%d" % k, a, a + t, b, b + t, 0, top - t, False)
        elif f == "bar_parallel_to_light":
            z = g(0.25, zl - 0.125)
            y = g(ly0 - 0.5, ly1 + 0.5)
            add_box("bar", g(-half, lx0), g(lx1, half), y, y + GRID, z, z + GRID, True)
        elif f == "stacked_boxes":
            x0, x1, y0, y1 = rand_box_xy(0.75)
            z1 = g(0.125, 0.5)
            add_box("st0", x0, x1, y0, y1, 0, z1, False)
            dx = rng.choice([0, GRID, -GRID])
            shrink = rng.choice([0, GRID]) if y1 - y0 > GRID else 0
            add_box("st1", x0 + dx, x1 + dx, y0, y1 - shrink, z1, z1 + g(0.125, 0.5), True)

    # Numbers: snapped (exact coincidences), or per-polygon noise (planarity kept), rotated, scaled.
    mode = rng.choice(["snap", "snap", "noise", "noise", "rotate"])
    s.features.append(mode)
    s.scale = 10.0 ** rng.choice([-3, -2, -1, 0, 0, 0, 0, 1, 2, 3])
    if mode == "noise":
        s.noise = 10.0 ** rng.uniform(-12, -3)
    if mode == "rotate":
        s.rotation = rng.uniform(0, 2 * math.pi)
    diag = 2 * half * math.sqrt(3)
    out = []
    for name, mat, pts in s.polygons:
        off = [rng.uniform(-1, 1) * s.noise * diag for _ in range(3)] if s.noise else [0, 0, 0]
        if s.noise and name == "light" and rng.random() < 0.5:
            off = [0, 0, 0]  # the light sometimes exact while the rest is noisy
        c, sn = math.cos(s.rotation), math.sin(s.rotation)
        q = []
        for x, y, z in pts:
            x, y, z = x + off[0], y + off[1], z + off[2]
            if s.rotation:
                x, y = c * x - sn * y, sn * x + c * y
            q.append((x * s.scale, y * s.scale, z * s.scale))
        out.append((name, mat, q))
    s.polygons = out
    # Camera: from a corner, looking at the room's middle.
    k = s.scale
    s.camera = {"name": "main", "position": [0.35 * half * k, -0.95 * half * k, 0.8 * H * k],
                "look_at": [0.0, 0.0, 0.3 * H * k], "up": [0.0, 0.0, 1.0], "fov_y_deg": 70.0,
                "width": 64, "height": 48}
    if s.rotation:
        c, sn = math.cos(s.rotation), math.sin(s.rotation)
        for key in ("position", "look_at"):
            x, y, z = s.camera[key]
            s.camera[key] = [c * x - sn * y, sn * x + c * y, z]
    return s


def write(s, directory):
    os.makedirs(directory, exist_ok=True)
    lines = ["# stress scene %d: %s" % (s.seed, " ".join(s.features)),
             "# scale %g noise %g rotation %.17g" % (s.scale, s.noise, s.rotation), "mtllib scene.mtl"]
    n = 0
    for name, mat, pts in s.polygons:
        lines.append("o " + name)
        for p in pts:
            lines.append("v %.17g %.17g %.17g" % p)
        lines.append("usemtl " + mat)
        lines.append("f " + " ".join(str(n + 1 + i) for i in range(len(pts))))
        n += len(pts)
    with open(os.path.join(directory, "scene.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(directory, "scene.mtl"), "w") as f:
        f.write("newmtl light\nKd 0 0 0\nKe 100 100 100\n"
                "newmtl floor\nKd 0.6 0.6 0.6\nKe 0 0 0\n"
                "newmtl wall\nKd 0.7 0.7 0.7\nKe 0 0 0\n"
                "newmtl box\nKd 0.5 0.4 0.3\nKe 0 0 0\n")
    import json
    with open(os.path.join(directory, "scene.json"), "w") as f:
        json.dump({"description": "stress scene %d (%s)" % (s.seed, " ".join(s.features)), "obj": "scene.obj",
                   "cameras": [s.camera], "exposure": 0.0,
                   "solver": {"max_iterations": 8, "tolerance": 0.001}}, f, indent=1)
        f.write("\n")
