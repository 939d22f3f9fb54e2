#!/usr/bin/env python3
"""Writes reading_room.obj and reading_room.mtl: a reading room as a modelling tool exports it.

The model is written the way Blender's OBJ exporter writes one (objects, texture coordinates, normals,
`s 0`, Blender-style MTL with Ns/Ka/Ks/d/illum), with the habits of real models: the room is a default
cube scaled to size, so its faces point *outward*; furniture stands on the floor and against the walls
(faces in contact); the ceiling luminaire is flush with the ceiling, which is cut around it. The MTL
has no Ke: reading_room.json makes the luminaire a light and sets the reflectances. Standard library
only; running it again writes the same bytes.
Usage: scenes/reading_room/make_model.py"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
W, H, D = 4.0, 2.6, 3.2  # room: x 0..W, y (up) 0..H, z 0..D, metres
LUM = (1.7, 2.3, 1.3, 1.9)  # luminaire x0, x1, z0, z1 (0.6 x 0.6 m), flush with the ceiling y = H


def sub(a, b):
    return tuple(p - q for p, q in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(p * q for p, q in zip(a, b))


def normal(face):
    n = cross(sub(face[1], face[0]), sub(face[2], face[0]))
    length = dot(n, n) ** 0.5
    return tuple(c / length for c in n)


def oriented(face, away_from):
    """The quad counter-clockwise seen from the side away from point `away_from` (outward)."""
    c = tuple(sum(v[k] for v in face) / len(face) for k in range(3))
    return face if dot(normal(face), sub(c, away_from)) > 0 else face[::-1]


def box(x0, x1, y0, y1, z0, z1):
    """The six outward faces of an axis-aligned box."""
    c = ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)
    faces = [
        [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],
        [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
        [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
        [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],
        [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],
        [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
    ]
    return [oriented(f, c) for f in faces]


def rect_y(x0, x1, z0, z1, y, up):
    f = [(x0, y, z0), (x0, y, z1), (x1, y, z1), (x1, y, z0)]  # normal +y
    return f if up else f[::-1]


objects = []  # (name, [(material, [faces])])
centre = (W / 2, H / 2, D / 2)

# The room: a scaled cube, every face pointing outward, the ceiling in four pieces around the luminaire
lx0, lx1, lz0, lz1 = LUM
shell = box(0, W, 0, H, 0, D)
walls = [f for f in shell if not all(abs(v[1] - f[0][1]) < 1e-12 for v in f)]
floor = [f for f in shell if all(v[1] == 0 for v in f)]
ceiling = [rect_y(0, W, 0, lz0, H, True), rect_y(0, W, lz1, D, H, True),
           rect_y(0, lx0, lz0, lz1, H, True), rect_y(lx1, W, lz0, lz1, H, True)]
objects.append(("Room", [("Wall_Paint", walls), ("Floor_Oak", floor), ("Ceiling_Paint", ceiling)]))

# The luminaire: a diffuser panel in the ceiling's opening, facing down into the room
objects.append(("Luminaire", [("Diffuser", [rect_y(lx0, lx1, lz0, lz1, H, False)])]))

# Desk against the back wall (z = D): a top on four legs standing on the floor, the back legs on the wall
dx0, dx1, dz0, dz1, top0, top1, leg = 1.3, 2.7, 2.5, D, 0.72, 0.75, 0.05
objects.append(("Desk_Top", [("Desk_Wood", box(dx0, dx1, top0, top1, dz0, dz1))]))
legs = []
for x in (dx0, dx1 - leg):
    for z in (dz0, dz1 - leg):
        legs += box(x, x + leg, 0, top0, z, z + leg)
objects.append(("Desk_Legs", [("Desk_Metal", legs)]))

# Bookcase against the left wall (x = 0), on the floor: carcass sides, top, back, three shelves
bz0, bz1, bx1, bh, t = 0.6, 1.5, 0.32, 1.9, 0.02
case = box(0, bx1, 0, t, bz0, bz1) + box(0, bx1, bh - t, bh, bz0, bz1)
case += box(0, bx1, t, bh - t, bz0, bz0 + t) + box(0, bx1, t, bh - t, bz1 - t, bz1)
case += box(0, t, t, bh - t, bz0 + t, bz1 - t)  # the back, against the wall
for k in (1, 2, 3):
    y = t + k * (bh - 2 * t) / 4
    case += box(t, bx1, y - t / 2, y + t / 2, bz0 + t, bz1 - t)
objects.append(("Bookcase", [("Bookcase_White", case)]))

# Armchair on the floor by the right wall (x = W): seat, backrest against the wall, two arms
cx0, cz0, cz1 = W - 0.85, 0.9, 1.65
chair = box(cx0, W - 0.2, 0, 0.42, cz0 + 0.1, cz1 - 0.1)                      # seat block
chair += box(W - 0.2, W, 0, 0.85, cz0, cz1)                                    # backrest on the wall
chair += box(cx0, W - 0.2, 0, 0.62, cz0, cz0 + 0.1) + box(cx0, W - 0.2, 0, 0.62, cz1 - 0.1, cz1)  # arms
objects.append(("Armchair", [("Fabric_Green", chair)]))


def num(x):
    s = f"{x:.6f}"
    return "0.000000" if s == "-0.000000" else s


lines = ["# Blender 3.6.5", "# www.blender.org", "mtllib reading_room.mtl"]
vbase = nbase = 0
for name, parts in objects:
    lines.append(f"o {name}")
    verts, norms, faces = [], [], []
    for mat, fs in parts:
        faces.append(("usemtl", mat))
        for f in fs:
            idx = []
            for v in f:
                if v not in verts:
                    verts.append(v)
                idx.append(verts.index(v))
            n = normal(f)
            if n not in norms:
                norms.append(n)
            faces.append((idx, norms.index(n)))
    lines += [f"v {num(v[0])} {num(v[1])} {num(v[2])}" for v in verts]
    lines += ["vt 0.000000 0.000000"]
    lines += [f"vn {num(n[0])} {num(n[1])} {num(n[2])}" for n in norms]
    lines.append("s 0")
    for item in faces:
        if item[0] == "usemtl":
            lines.append(f"usemtl {item[1]}")
        else:
            idx, n = item
            lines.append("f " + " ".join(f"{vbase + i + 1}/1/{nbase + n + 1}" for i in idx))
    vbase += len(verts)
    nbase += len(norms)
# Faces name the file's first vt (texture coordinates mean nothing to the solver)
text = "\n".join(lines) + "\n"
open(os.path.join(HERE, "reading_room.obj"), "w").write(text)

mtl = ["# Blender 3.6.5 MTL File: 'reading_room.blend'", "# www.blender.org"]
for name in ["Wall_Paint", "Floor_Oak", "Ceiling_Paint", "Diffuser", "Desk_Wood", "Desk_Metal", "Bookcase_White",
             "Fabric_Green"]:
    mtl += ["", f"newmtl {name}", "Ns 250.000000", "Ka 1.000000 1.000000 1.000000", "Kd 0.800000 0.800000 0.800000",
            "Ks 0.500000 0.500000 0.500000", "Ni 1.450000", "d 1.000000", "illum 2"]
open(os.path.join(HERE, "reading_room.mtl"), "w").write("\n".join(mtl) + "\n")
