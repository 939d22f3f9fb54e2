#!/usr/bin/env python3
"""Sensitivity variants of desk_chair and books (issue 14 item 4): darker surfaces and a smaller light.

Run from anywhere:  python3 scenes/variants.py
Standard library only; deterministic (rewrites the same bytes). It reads the shipped scenes and writes

  scenes/<base>_dark/<base>_dark.json    the base OBJ and MTL (referenced as ../<base>/), every material's
                                         reflectance × DARK (walls 0.75 → 0.30), exposure + log2(1/DARK)
  scenes/<base>_small_light/<base>_small_light.obj and .json
                                         the base OBJ with the light's four vertices scaled about its
                                         centre by SMALL per axis (1.0 × 0.6 m → 0.5 × 0.3 m, a quarter of
                                         the area); its MTL is the base one (mtllib ../<base>/<base>.mtl);
                                         the JSON keeps the emitted power (light 'power' = the base's)

The JSON scene files' `materials` override the MTL's reflectances (docs/user-guide.md), so the dark
variants share the base OBJ and MTL; a smaller light is geometry, so that variant has its own OBJ (one
object changed) and shares the MTL. Each variant lives in its own folder: the study's cache keys hash the
OBJ and MTL files of a scene's folder, and a variant beside the base would change the base's keys.
"""

import json
import math
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
DARK = 0.4    # ρ × 0.4: white paint 0.75 → 0.30, ceiling 0.8 → 0.32
SMALL = 0.5   # the light's sides × 0.5: a quarter of the area, the same power
BASES = ["desk_chair", "books"]


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)


def materials(mtl_text):
    """(name, Kd, Ke) of every material of an MTL file, in order."""
    out, name, kd, ke = [], None, None, None
    for line in mtl_text.splitlines():
        t = line.split()
        if not t:
            continue
        if t[0] == "newmtl":
            if name is not None:
                out.append((name, kd, ke))
            name, kd, ke = t[1], None, None
        elif t[0] == "Kd":
            kd = [float(v) for v in t[1:4]]
        elif t[0] == "Ke":
            ke = [float(v) for v in t[1:4]]
    if name is not None:
        out.append((name, kd, ke))
    return out


def light_vertices(obj_lines):
    """Indices (into obj_lines) of the 'v' lines of object 'light' and its face's vertex numbers."""
    idx, in_light = [], False
    for i, line in enumerate(obj_lines):
        if line.startswith("o "):
            in_light = line.strip() == "o light"
        elif in_light and line.startswith("v "):
            idx.append(i)
    return idx


def dump(obj):
    """JSON with two-space indents and lists of numbers on one line, as the shipped scene files."""
    text = json.dumps(obj, indent=2, ensure_ascii=False)
    text = re.sub(r"\[\s*([-0-9.,\s]+?)\s*\]", lambda m: "[" + ", ".join(m.group(1).split()).replace(",,", ",") + "]", text)
    return text + "\n"


def num(x):
    """A short decimal (the variants' numbers are products of the base's decimals with 0.4 or 0.5)."""
    s = "%.6f" % x
    s = s.rstrip("0").rstrip(".")
    return s if s not in ("", "-0") else "0"


def variants(base):
    folder = os.path.join(HERE, base)
    scene = json.loads(read(os.path.join(folder, base + ".json")))
    mtl = materials(read(os.path.join(folder, base + ".mtl")))
    light_area = None

    # Darker surfaces: every reflecting material's Kd × DARK, by the scene file's `materials`
    dark = dict(scene)
    dark["description"] = scene["description"] + "; variant: every reflectance x %s (walls 0.30)" % DARK
    dark["obj"] = "../%s/%s.obj" % (base, base)
    dark["exposure"] = round(scene["exposure"] + math.log2(1 / DARK), 2)
    dark["materials"] = {name: {"reflectance": [float(num(DARK * c)) for c in kd]}
                         for name, kd, ke in mtl if kd is not None and max(kd) > 0}
    write(os.path.join(HERE, base + "_dark", base + "_dark.json"), dump(dark))

    # A smaller light: its vertices scaled about its centre, the same power
    lines = read(os.path.join(folder, base + ".obj")).split("\n")
    vi = light_vertices(lines)
    pts = [[float(v) for v in lines[i].split()[1:4]] for i in vi]
    centre = [sum(p[k] for p in pts) / len(pts) for k in range(3)]
    xs = sorted({p[0] for p in pts})
    zs = sorted({p[2] for p in pts})
    light_area = (xs[-1] - xs[0]) * (zs[-1] - zs[0])
    for i, p in zip(vi, pts):
        q = [centre[k] + SMALL * (p[k] - centre[k]) if k != 1 else p[k] for k in range(3)]
        lines[i] = "v " + " ".join(num(c) for c in q)
    text = "\n".join(lines)
    text = re.sub(r"^mtllib .*$", "mtllib ../%s/%s.mtl" % (base, base), text, count=1, flags=re.M)
    text = text.replace("# Penumbra scene '%s' -- generated by scenes/generate.py; do not edit by hand." % base,
                        "# Penumbra scene '%s_small_light' -- generated by scenes/variants.py from %s.obj "
                        "(the light's sides x %s); do not edit by hand." % (base, base, SMALL), 1)
    small_name = base + "_small_light"
    write(os.path.join(HERE, small_name, small_name + ".obj"), text)
    ke = next(k for name, kd, k in mtl if name == "light")
    small = dict(scene)
    small["description"] = scene["description"] + "; variant: the light's sides x %s (a quarter of the area), the same power" % SMALL
    small["obj"] = small_name + ".obj"
    small["objects"] = {"light": {"power": float(num(max(ke) * light_area))}}
    write(os.path.join(HERE, small_name, small_name + ".json"), dump(small))


README_DARK = """# {name}

Sensitivity variant of [`{base}`](../{base}/README.md) (issue 14), written by `scenes/variants.py`: the
same OBJ and MTL (`../{base}/`), every material's reflectance × {dark} by the scene file's `materials`
(white paint 0.75 → 0.30, ceiling 0.8 → 0.32), exposure + log2(1/{dark}) stops. Less of the light is
interreflected, so the direct light (what exact visibility and discontinuity meshing act on) is a larger
share of every pixel. Geometry and counts: as `{base}`.

## Counts

| polygons | distinct edges | distinct vertices | quads | triangles |
|---:|---:|---:|---:|---:|
{counts}
"""

README_SMALL = """# {name}

Sensitivity variant of [`{base}`](../{base}/README.md) (issue 14), written by `scenes/variants.py`: the
OBJ of `{base}` with the ceiling light's sides × {small} about its centre (1.0 × 0.6 m → 0.5 × 0.3 m, a
quarter of the area), the same emitted power ({power} W: the scene file's `objects.light.power`, Ke 40
W/m²), the MTL of `{base}` (`mtllib ../{base}/{base}.mtl`). Penumbrae are about half as wide and the
umbrae larger. Everything else as `{base}`.

## Counts

| polygons | distinct edges | distinct vertices | quads | triangles |
|---:|---:|---:|---:|---:|
{counts}
"""


def counts_row(base):
    m = re.search(r"^\| \d+ \| \d+ \| \d+ \| \d+ \| \d+ \|$", read(os.path.join(HERE, base, "README.md")), re.M)
    return m.group(0)


for b in BASES:
    variants(b)
    power = json.loads(read(os.path.join(HERE, b + "_small_light", b + "_small_light.json")))["objects"]["light"]["power"]
    write(os.path.join(HERE, b + "_dark", "README.md"),
          README_DARK.format(name=b + "_dark", base=b, dark=DARK, counts=counts_row(b)))
    write(os.path.join(HERE, b + "_small_light", "README.md"),
          README_SMALL.format(name=b + "_small_light", base=b, small=SMALL, power=num(power), counts=counts_row(b)))
