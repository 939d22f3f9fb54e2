#!/usr/bin/env python3
"""Generate the shipped Penumbra scenes (OBJ + MTL + JSON + README per scene).

Run from anywhere:  python3 scenes/generate.py
Standard library only. Deterministic: regenerates every file byte-identically.
It writes scenes/<name>/ for the generated scenes; it never touches scenes/bad/ (hand-written).

Geometry is computed with exact rational arithmetic (fractions.Fraction) and written as exact, terminating
decimals, so every face written is exactly planar in decimal and within rounding of a double after parsing.
Rotations use only angles whose sine and cosine are terminating decimals (Pythagorean triples with
hypotenuse 5^k, e.g. sin=0.28, cos=0.96), which keeps rotated boxes exact as well.
"""

import json
import math
import os
from fractions import Fraction as Fr

HERE = os.path.dirname(os.path.abspath(__file__))
SUMMARY = []  # (description, exposure) of each scene written, in order

# --------------------------------------------------------------------------------------------------------
# Exact numbers
# --------------------------------------------------------------------------------------------------------


def F(x):
    """Exact rational from an int, a Fraction or a decimal string ('0.5478'). Floats are refused."""
    if isinstance(x, float):
        raise TypeError("use decimal strings, not floats, for geometry: %r" % x)
    return Fr(x)


def fmt(q):
    """Exact decimal representation of a rational with a terminating expansion (no trailing zeros)."""
    q = Fr(q)
    if q == 0:
        return "0"
    sign = "-" if q < 0 else ""
    q = abs(q)
    d = q.denominator
    k2 = k5 = 0
    while d % 2 == 0:
        d //= 2
        k2 += 1
    while d % 5 == 0:
        d //= 5
        k5 += 1
    if d != 1:
        raise ValueError("non-terminating decimal: %s" % q)
    k = max(k2, k5)
    n = q.numerator * 10 ** k // q.denominator
    s = str(n)
    if k == 0:
        return sign + s
    s = s.rjust(k + 1, "0")
    ip, fp = s[:-k], s[-k:].rstrip("0")
    if len(fp) > 12:
        raise ValueError("too many decimals: %s" % q)
    return sign + ip + ("." + fp if fp else "")


# Rotations with exact decimal sine/cosine (s, c): s^2 + c^2 == 1 exactly.
ROT_4_35 = (F("0.07584"), F("0.99712"))   # 4.349 deg  (237, 3116, 3125)
ROT_16_26 = (F("0.28"), F("0.96"))        # 16.260 deg (7, 24, 25)
ROT_20_61 = (F("0.352"), F("0.936"))      # 20.610 deg (44, 117, 125)
ROT_32_52 = (F("0.5376"), F("0.8432"))    # 32.520 deg (336, 527, 625)
ROT_36_87 = (F("0.6"), F("0.8"))          # 36.870 deg (3, 4, 5)
for _s, _c in (ROT_4_35, ROT_16_26, ROT_20_61, ROT_32_52, ROT_36_87):
    assert _s * _s + _c * _c == 1


def neg(r):
    return (-r[0], r[1])


# --------------------------------------------------------------------------------------------------------
# Vector helpers (exact)
# --------------------------------------------------------------------------------------------------------


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def newell(face):
    n = (Fr(0), Fr(0), Fr(0))
    for i in range(len(face)):
        a, b = face[i], face[(i + 1) % len(face)]
        n = vadd(n, cross(a, b))
    return n  # 2 * area * unit normal


def P(*xs):
    return tuple(F(x) for x in xs)


# --------------------------------------------------------------------------------------------------------
# Scene construction
# --------------------------------------------------------------------------------------------------------

# Box faces in local corner coordinates (bit pattern x,y,z in {0,1}); counter-clockwise seen from outside.
BOX_FACES = {
    "-x": [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)],
    "+x": [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)],
    "-y": [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)],
    "+y": [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)],
    "-z": [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)],
    "+z": [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
}
BOX_ORDER = ["-y", "+y", "-z", "+z", "-x", "+x"]


def rot_y(r, pivot):
    """Rotation about the vertical (y) axis through pivot, by angle with (sin, cos) = r."""
    s, c = r

    def f(p):
        x, y, z = vsub(p, pivot)
        return vadd(pivot, (c * x + s * z, y, -s * x + c * z))
    return f


def rot_z(r, pivot):
    """Rotation about the z axis through pivot (counter-clockwise seen from +z for s > 0)."""
    s, c = r

    def f(p):
        x, y, z = vsub(p, pivot)
        return vadd(pivot, (c * x - s * y, s * x + c * y, z))
    return f


def compose(*fs):
    def g(p):
        for f in fs:
            p = f(p)
        return p
    return g


class Scene:
    def __init__(self, name, up):
        self.name = name
        self.up = up                 # 'y' or 'z'
        self.materials = {}          # name -> (Kd, Ke, comment)
        self.objects = []            # (name, material, [faces]); face = list of exact points

    def material(self, name, kd, ke=(0, 0, 0), comment=""):
        assert name not in self.materials
        assert all(0 <= k < 1 for k in kd), (name, kd)
        self.materials[name] = (tuple(kd), tuple(ke), comment)

    def add(self, name, mat, faces):
        assert mat in self.materials, mat
        assert name not in [o[0] for o in self.objects], name
        self.objects.append((name, mat, [list(f) for f in faces]))

    def box_faces(self, lo, hi, omit=(), xform=None, inward=False):
        lo, hi = P(*lo), P(*hi)
        assert all(lo[i] < hi[i] for i in range(3))
        faces = []
        for key in BOX_ORDER:
            if key in omit:
                continue
            face = []
            for b in BOX_FACES[key]:
                p = tuple(hi[i] if b[i] else lo[i] for i in range(3))
                face.append(xform(p) if xform else p)
            if inward:
                face.reverse()
            faces.append(face)
        return faces

    def box(self, name, mat, lo, hi, omit=(), xform=None):
        self.add(name, mat, self.box_faces(lo, hi, omit, xform))

    # ---- statistics ----
    def faces(self):
        for _, _, fs in self.objects:
            for f in fs:
                yield f

    def counts(self):
        polys = 0
        verts = set()
        edges = set()
        for f in self.faces():
            polys += 1
            for i, p in enumerate(f):
                q = f[(i + 1) % len(f)]
                verts.add(p)
                edges.add(frozenset((p, q)))
        return polys, len(edges), len(verts)

    def quads_tris(self):
        q = sum(1 for f in self.faces() if len(f) == 4)
        t = sum(1 for f in self.faces() if len(f) == 3)
        return q, t

    def area(self, pred=lambda name, mat: True):
        a = 0.0
        for name, mat, fs in self.objects:
            if pred(name, mat):
                for f in fs:
                    n = newell(f)
                    a += math.sqrt(float(dot(n, n))) / 2
        return a

    def lights(self):
        out = []
        for name, mat, fs in self.objects:
            ke = self.materials[mat][1]
            if max(ke) > 0:
                for f in fs:
                    out.append((name, f, ke))
        return out

    # ---- writing ----
    def write(self, desc, cameras, exposure, solver, readme):
        SUMMARY.append((desc, exposure))
        d = os.path.join(HERE, self.name)
        os.makedirs(d, exist_ok=True)
        polys, edges, nverts = self.counts()
        header = [
            "# Penumbra scene '%s' -- generated by scenes/generate.py; do not edit by hand." % self.name,
            "# Units: metres. Up axis: +%s. Faces are counter-clockwise seen from their front side." % self.up,
            "# %d polygons, %d distinct edges, %d distinct vertices." % (polys, edges, nverts),
        ]
        # OBJ
        index = {}
        lines = list(header)
        lines.append("mtllib %s.mtl" % self.name)
        for name, mat, fs in self.objects:
            lines.append("")
            lines.append("o %s" % name)
            for f in fs:
                for p in f:
                    if p not in index:
                        index[p] = len(index) + 1
                        lines.append("v %s %s %s" % tuple(fmt(c) for c in p))
            lines.append("usemtl %s" % mat)
            for f in fs:
                lines.append("f " + " ".join(str(index[p]) for p in f))
        write_text(os.path.join(d, self.name + ".obj"), "\n".join(lines) + "\n")
        # MTL
        lines = ["# Materials of Penumbra scene '%s' -- generated by scenes/generate.py." % self.name,
                 "# Kd: diffuse reflectance (RGB, each < 1). Ke: emitted radiosity (W/m^2, RGB); Ke > 0 => light."]
        for name, (kd, ke, comment) in self.materials.items():
            lines.append("")
            if comment:
                lines.append("# " + comment)
            lines.append("newmtl %s" % name)
            lines.append("Kd %s %s %s" % tuple(num(k) for k in kd))
            lines.append("Ke %s %s %s" % tuple(num(k) for k in ke))
        write_text(os.path.join(d, self.name + ".mtl"), "\n".join(lines) + "\n")
        # JSON
        write_text(os.path.join(d, self.name + ".json"), scene_json(desc, self.name + ".obj", cameras,
                                                                      exposure, solver))
        write_text(os.path.join(d, "README.md"), readme)
        return polys, edges, nverts


def num(x):
    """Material / parameter numbers: exact for rationals, 6 decimals max for floats."""
    if isinstance(x, float):
        s = ("%.6f" % x).rstrip("0").rstrip(".")
        return s if s not in ("-0", "") else "0"
    return fmt(x)


def write_text(path, text):
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)


def jnum(x):
    return json.dumps(float(x))


def scene_json(desc, obj, cameras, exposure, solver):
    cams = []
    for c in cameras:
        cams.append('    {"name": %s, "position": [%s], "look_at": [%s], "up": [%s], "fov_y_deg": %s, '
                    '"width": %d, "height": %d}' % (
                        json.dumps(c["name"]),
                        ", ".join(jnum(v) for v in c["position"]),
                        ", ".join(jnum(v) for v in c["look_at"]),
                        ", ".join(jnum(v) for v in c["up"]),
                        jnum(c["fov_y_deg"]), c["width"], c["height"]))
    s = solver
    text = ("{\n"
            '  "description": %s,\n' % json.dumps(desc) +
            '  "obj": %s,\n' % json.dumps(obj) +
            '  "cameras": [\n' + ",\n".join(cams) + "\n  ],\n" +
            '  "exposure": %s,\n' % jnum(exposure) +
            '  "solver": {"bf_eps": %s, "min_area": %s, "rays": %d, "max_iterations": %d, "tolerance": %s}\n'
            % (json.dumps(s["bf_eps"]), json.dumps(s["min_area"]), s["rays"], s["max_iterations"],
               json.dumps(s["tolerance"])) +
            "}\n")
    json.loads(text)  # must parse
    return text


# --------------------------------------------------------------------------------------------------------
# Radiometry helpers (floating point; used for exposure and provisional solver parameters)
# --------------------------------------------------------------------------------------------------------


def point_polygon_ff(p, n, poly):
    """Unoccluded form factor from a differential area at p (unit normal n) to polygon poly (Lambert).
    The polygon must lie entirely in front of p's tangent plane."""
    p = [float(c) for c in p]
    n = [float(c) for c in n]
    pts = [[float(c) - p[i] for i, c in enumerate(v)] for v in poly]
    total = 0.0
    for i in range(len(pts)):
        a, b = pts[i], pts[(i + 1) % len(pts)]
        cr = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        lc = math.sqrt(sum(c * c for c in cr))
        if lc == 0.0:
            continue
        g = math.atan2(lc, sum(a[k] * b[k] for k in range(3)))
        total += g * sum(n[k] * cr[k] for k in range(3)) / lc
    return abs(total) / (2 * math.pi)


def direct_white_radiance(scene, point, normal, kd_white):
    """Unoccluded direct radiance (max over RGB) of a surface with reflectance kd_white at point."""
    best = 0.0
    for _, f, ke in scene.lights():
        ff = point_polygon_ff(point, normal, f)
        for ch in range(3):
            best = max(best, kd_white[ch] * float(ke[ch]) * ff / math.pi)
    return best


def choose_exposure(radiance, target=0.8):
    """Stops (rounded to 0.1) so that radiance * 2^exposure ~= target."""
    return round(math.log2(target / radiance), 1)


def sig(x, digits=2):
    if x == 0:
        return 0.0
    e = math.floor(math.log10(abs(x)))
    return round(x, -e + digits - 1)


def provisional_solver(scene, receiver_area, light_distance, leaves=3000, rays=16):
    """Provisional solver parameters (the solver's own defaults, written out).
    min_area = receiver (floor) area / 3000 (within the 1/2000..1/5000 rule), one significant digit.
    bf_eps: the threshold is on the power a link carries (B_q F_pq A_p, W), so relative to the sources:
    2e-4 x the emitted power sum(A Ke_max), two significant digits."""
    a_tot = scene.area(lambda name, mat: max(scene.materials[mat][1]) == 0)
    emitted = 0.0
    for _, f, ke in scene.lights():
        n = newell(f)
        emitted += math.sqrt(float(dot(n, n))) / 2 * float(max(ke))
    bf = sig(2e-4 * emitted, 2)
    ma = sig(receiver_area / 3000.0, 1)
    return {"bf_eps": bf, "min_area": ma, "rays": rays, "max_iterations": 12, "tolerance": 0.001}, a_tot


def tuned(solver, bf_eps, min_area, leaves):
    """Parameters tuned by running `penumbra solve` (QT/RT): about the paper's leaf count."""
    out = dict(solver)
    out.update({"bf_eps": bf_eps, "min_area": min_area, "tuned_leaves": leaves})
    return out


def fnum(x, d=4):
    return ("%%.%dg" % d) % x


# --------------------------------------------------------------------------------------------------------
# README helpers
# --------------------------------------------------------------------------------------------------------


def counts_block(scene):
    polys, edges, nverts = scene.counts()
    q, t = scene.quads_tris()
    return ("| polygons | distinct edges | distinct vertices | quads | triangles |\n"
            "|---:|---:|---:|---:|---:|\n"
            "| %d | %d | %d | %d | %d |\n\n"
            "Distinct edge = unordered pair of distinct vertex positions used consecutively by some face "
            "(vertices welded by exact position)." % (polys, edges, nverts, q, t))


def lights_block(scene):
    rows = []
    for name, f, ke in scene.lights():
        n = newell(f)
        area = math.sqrt(float(dot(n, n))) / 2
        ln = math.sqrt(float(dot(n, n)))
        nn = tuple(float(c) / ln for c in n)
        rows.append("| `%s` | %s | %s | (%s) | (%s) |" % (
            name, len(f), fnum(area, 5), ", ".join("%g" % c for c in nn), ", ".join(num(k) for k in ke)))
    return ("| light object | vertices | area (m²) | normal | Ke (W/m²) |\n|---|---:|---:|---|---|\n"
            + "\n".join(rows))


def solver_block(solver, a_tot, dist, floor_area):
    if "tuned_leaves" in solver:
        return ("Solver parameters: `bf_eps` = %s, `min_area` = %s m², `rays` = %d, `max_iterations` = %d, "
                "`tolerance` = %s, tuned with `penumbra solve --mesh quadtree --visibility rays` so that QT/RT "
                "converges with about the paper's number of leaves (%d leaves measured)." % (
                    solver["bf_eps"], solver["min_area"], solver["rays"], solver["max_iterations"],
                    solver["tolerance"], solver["tuned_leaves"]))
    return ("Solver parameters (**provisional**, to be tuned once the solver runs): `bf_eps` = %s, "
            "`min_area` = %s m², `rays` = %d, `max_iterations` = %d, `tolerance` = %s. "
            "`min_area` ≈ receiver/floor area (%s m²) / 3000. `bf_eps` = 2e-4 × the emitted power "
            "(W; the BF criterion is on the power a link carries); total non-emitting area %s m², "
            "typical light-to-receiver distance %s m." % (
                solver["bf_eps"], solver["min_area"], solver["rays"], solver["max_iterations"],
                solver["tolerance"], fnum(floor_area), fnum(a_tot), fnum(dist, 3)))


def exposure_block(exposure, radiance, where, what="unoccluded direct radiance",
                   tail="indirect light adds to that"):
    return ("Exposure %s stops: the %s at %s is %s W/m²/sr "
            "(max RGB channel, L = Kd·Ke·F/π, F by Lambert's formula), so L·2^exposure = %s; %s." % (
                exposure, what, where, fnum(radiance), fnum(radiance * 2 ** exposure, 3), tail))


# --------------------------------------------------------------------------------------------------------
# 1. Cornell box
# --------------------------------------------------------------------------------------------------------

# Measured reflectance spectra (Cornell "Cornell Box Data" page; /work/shared/data/cornell_box.txt section 4),
# 400..700 nm in 4 nm steps: white, green, red.
CORNELL_SPECTRA = """
400 0.343 0.092 0.040|404 0.445 0.096 0.046|408 0.551 0.098 0.048|412 0.624 0.097 0.053|416 0.665 0.098 0.049
420 0.687 0.095 0.050|424 0.708 0.095 0.053|428 0.723 0.097 0.055|432 0.715 0.095 0.057|436 0.710 0.094 0.056
440 0.745 0.097 0.059|444 0.758 0.098 0.057|448 0.739 0.096 0.061|452 0.767 0.101 0.061|456 0.777 0.103 0.060
460 0.765 0.104 0.062|464 0.751 0.107 0.062|468 0.745 0.109 0.062|472 0.748 0.112 0.061|476 0.729 0.115 0.062
480 0.745 0.125 0.060|484 0.757 0.140 0.059|488 0.753 0.160 0.057|492 0.750 0.187 0.058|496 0.746 0.229 0.058
500 0.747 0.285 0.058|504 0.735 0.343 0.056|508 0.732 0.390 0.055|512 0.739 0.435 0.056|516 0.734 0.464 0.059
520 0.725 0.472 0.057|524 0.721 0.476 0.055|528 0.733 0.481 0.059|532 0.725 0.462 0.059|536 0.732 0.447 0.058
540 0.743 0.441 0.059|544 0.744 0.426 0.061|548 0.748 0.406 0.061|552 0.728 0.373 0.063|556 0.716 0.347 0.063
560 0.733 0.337 0.067|564 0.726 0.314 0.068|568 0.713 0.285 0.072|572 0.740 0.277 0.080|576 0.754 0.266 0.090
580 0.764 0.250 0.099|584 0.752 0.230 0.124|588 0.736 0.207 0.154|592 0.734 0.186 0.192|596 0.741 0.171 0.255
600 0.740 0.160 0.287|604 0.732 0.148 0.349|608 0.745 0.141 0.402|612 0.755 0.136 0.443|616 0.751 0.130 0.487
620 0.744 0.126 0.513|624 0.731 0.123 0.558|628 0.733 0.121 0.584|632 0.744 0.122 0.620|636 0.731 0.119 0.606
640 0.712 0.114 0.609|644 0.708 0.115 0.651|648 0.729 0.117 0.612|652 0.730 0.117 0.610|656 0.727 0.118 0.650
660 0.707 0.120 0.638|664 0.703 0.122 0.627|668 0.729 0.128 0.620|672 0.750 0.132 0.630|676 0.760 0.139 0.628
680 0.751 0.144 0.642|684 0.739 0.146 0.639|688 0.724 0.150 0.657|692 0.730 0.152 0.639|696 0.740 0.157 0.635
700 0.737 0.159 0.642
"""
# Light emission spectrum (relative), linear interpolation between the samples.
CORNELL_EMISSION = [(400, Fr(0)), (500, Fr(8)), (600, F("15.6")), (700, F("18.4"))]


def cornell_band_means():
    """Box-filter band means: B = [400,500), G = [500,600), R = [600,700] (the 4 nm samples in each band).
    Returns {'white': (R,G,B), 'green': ..., 'red': ...} rounded to 3 decimals, and the light's (R,G,B)."""
    rows = []
    for item in CORNELL_SPECTRA.replace("\n", "|").split("|"):
        item = item.strip()
        if item:
            nm, w, g, r = item.split()
            rows.append((int(nm), F(w), F(g), F(r)))
    assert len(rows) == 76
    bands = {"B": lambda nm: 400 <= nm < 500, "G": lambda nm: 500 <= nm < 600, "R": lambda nm: 600 <= nm <= 700}
    out = {}
    for col, name in ((1, "white"), (2, "green"), (3, "red")):
        rgb = []
        for band in "RGB":
            vals = [row[col] for row in rows if bands[band](row[0])]
            rgb.append(round(float(sum(vals) / len(vals)), 3))
        out[name] = tuple(rgb)
    # Emission: exact mean of the piecewise-linear spectrum over each 100 nm band (trapezoid of 2 samples).
    em = []
    for lo in (600, 500, 400):
        a = dict(CORNELL_EMISSION)[lo]
        b = dict(CORNELL_EMISSION)[lo + 100]
        em.append((a + b) / 2)
    return out, tuple(em)


def cornell():
    s = Scene("cornell_box", "y")
    refl, em = cornell_band_means()
    # The file's own section 5(a) numbers, as a cross-check of the method.
    assert refl["white"] == (0.734, 0.736, 0.698), refl
    assert refl["green"] == (0.133, 0.351, 0.114), refl
    assert refl["red"] == (0.576, 0.083, 0.056), refl
    assert em == (17, F("11.8"), 4), em
    ke = tuple(math.pi * float(e) for e in em)
    s.material("white", refl["white"], comment="measured white, band means of the spectrum (R=[600,700] G=[500,600) B=[400,500) nm)")
    s.material("red", refl["red"], comment="measured red (left wall), band means")
    s.material("green", refl["green"], comment="measured green (right wall), band means")
    s.material("light", (0, 0, 0), ke, comment="Ke = pi * (17.0, 11.8, 4.0): band means of the emission spectrum, as radiance")

    def mm(*xyz):
        return tuple(F(str(v)) / 1000 for v in xyz)

    s.add("floor", "white", [[mm(552.8, 0, 0), mm(0, 0, 0), mm(0, 0, 559.2), mm(549.6, 0, 559.2)]])
    s.add("ceiling", "white", [[mm(556, 548.8, 0), mm(556, 548.8, 559.2), mm(0, 548.8, 559.2), mm(0, 548.8, 0)]])
    s.add("back_wall", "white", [[mm(549.6, 0, 559.2), mm(0, 0, 559.2), mm(0, 548.8, 559.2), mm(556, 548.8, 559.2)]])
    s.add("right_wall", "green", [[mm(0, 0, 559.2), mm(0, 0, 0), mm(0, 548.8, 0), mm(0, 548.8, 559.2)]])
    # The measured red wall is not planar (3.2 mm): split along the diagonal from (552.8,0,0) to (556,548.8,559.2).
    a, b, c, d = mm(552.8, 0, 0), mm(549.6, 0, 559.2), mm(556, 548.8, 559.2), mm(556, 548.8, 0)
    s.add("left_wall", "red", [[a, b, c], [a, c, d]])
    # Light lowered 1 mm below the ceiling (y = 547.8 mm) so that it does not overlap the ceiling polygon.
    s.add("light", "light", [[mm(343, 547.8, 227), mm(343, 547.8, 332), mm(213, 547.8, 332), mm(213, 547.8, 227)]])
    short = [
        [mm(130, 165, 65), mm(82, 165, 225), mm(240, 165, 272), mm(290, 165, 114)],
        [mm(290, 0, 114), mm(290, 165, 114), mm(240, 165, 272), mm(240, 0, 272)],
        [mm(130, 0, 65), mm(130, 165, 65), mm(290, 165, 114), mm(290, 0, 114)],
        [mm(82, 0, 225), mm(82, 165, 225), mm(130, 165, 65), mm(130, 0, 65)],
        [mm(240, 0, 272), mm(240, 165, 272), mm(82, 165, 225), mm(82, 0, 225)],
    ]
    tall = [
        [mm(423, 330, 247), mm(265, 330, 296), mm(314, 330, 456), mm(472, 330, 406)],
        [mm(423, 0, 247), mm(423, 330, 247), mm(472, 330, 406), mm(472, 0, 406)],
        [mm(472, 0, 406), mm(472, 330, 406), mm(314, 330, 456), mm(314, 0, 456)],
        [mm(314, 0, 456), mm(314, 330, 456), mm(265, 330, 296), mm(265, 0, 296)],
        [mm(265, 0, 296), mm(265, 330, 296), mm(423, 330, 247), mm(423, 0, 247)],
    ]
    s.add("short_block", "white", short)
    s.add("tall_block", "white", tall)

    fov = math.degrees(2 * math.atan(0.0125 / 0.035))
    cams = [{"name": "main", "position": (0.278, 0.273, -0.8), "look_at": (0.278, 0.273, 0.2796),
             "up": (0, 1, 0), "fov_y_deg": round(fov, 4), "width": 512, "height": 512}]
    ref_pt = (F("0.186"), F("0.165"), F("0.1690"))  # centre of the short block's top
    L = direct_white_radiance(s, ref_pt, (0, 1, 0), refl["white"])
    exposure = choose_exposure(L)
    floor_area = 0.5528 * 0.5592 - 0.5 * 0.0032 * 0.5592
    solver, a_tot = provisional_solver(s, floor_area, 0.5478)
    L_floor = direct_white_radiance(s, (F("0.278"), 0, F("0.2795")), (0, 1, 0), refl["white"])
    polys, edges, nverts = s.counts()
    readme = """# cornell_box

The measured Cornell Box with the two white blocks ("Cornell Box Data" page of the Cornell University Program
of Computer Graphics, which states the data are provided for public use), from
`shared/data/cornell_box.txt`, converted from millimetres to **metres** (÷ 1000, exact decimals).

**Tests:** a closed-ish room with colour bleeding (red and green walls), a small source close to the ceiling,
two occluding blocks resting on the floor (their bottoms are not modelled, as in the data), penumbrae on the
floor and walls, the standard camera. It is the scene every radiosity/GI renderer can be compared against.

**Axes:** +y up, right-handed. The camera looks along +z, so **+x is the viewer's LEFT**: the red wall
(x ≈ 0.55) is on the left, the green wall (x = 0) on the right. The box is open at the front (z = 0): there is
no front wall, as in the data.

## Counts

%(counts)s

The room (floor, ceiling, back, right wall, left wall as 2 triangles) shares its 8 corners: 13 edges; each
block 12 edges (5 faces: top and 4 sides, no bottom); the light 4 edges.

## Changes from the measured data

- **Red (left) wall split into two triangles.** The measured quad (552.8,0,0), (549.6,0,559.2),
  (556,548.8,559.2), (556,548.8,0) mm is not planar: its 4th vertex lies 3.2 mm off the plane of the first
  three. It is split along the diagonal (552.8,0,0)–(556,548.8,559.2); both triangles keep the data's
  counter-clockwise order (normal into the box).
- **Light lowered by 1 mm**, to y = 0.5478 m (data: 0.5488, flush with the ceiling, which would overlap the
  ceiling polygon). Same x/z extent: 0.13 × 0.105 m = 0.01365 m², facing down (−y).
- Everything else (all vertices, vertex order) is the data verbatim, ÷ 1000.

## Materials

Reflectances are **derived from the measured spectra** (data section 4) by the box-filter band means
B = [400,500), G = [500,600), R = [600,700] nm over the 4 nm samples (the method of the data file's
section 5(a); the generator recomputes them from the embedded spectra and checks them against 5(a)):

| material | Kd (R G B) | used by |
|---|---|---|
| white | %(white)s | floor, ceiling, back wall, both blocks |
| red | %(red)s | left wall |
| green | %(green)s | right wall |
| light | 0 0 0 | light (Ke below) |

Why this and not McGuire's RGB (white 0.725 0.71 0.68, red 0.63 0.065 0.05, green 0.14 0.45 0.091, which are
not derived from the spectra; data section 5(b)): the band means are reproducible from the measurement with
a stated method, and the same method applied to the emission spectrum gives the light colour, so reflectance
and emission are treated alike. The values are close to McGuire's (they were probably obtained the same way);
a test that wants McGuire's numbers can edit the MTL.

**Light:** the relative emission spectrum (0, 8, 15.6, 18.4 at 400, 500, 600, 700 nm, linearly interpolated)
has band means R = 17.0, G = 11.8, B = 4.0: the same ratios as McGuire's well-known `Ke 17 12 4`.
The absolute scale is not given by the data; the emitted radiance is set to exactly (17.0, 11.8, 4.0)
W/m²/sr, i.e. **Ke = π · (17.0, 11.8, 4.0) = (%(ke)s) W/m²** (emitted radiosity). Emitted power
Φ = Ke · A = (%(power)s) W.

%(lights)s

## Camera, exposure, solver

Camera from the data: position (0.278, 0.273, −0.800), looking along +z (look_at (0.278, 0.273, 0.2796)),
up +y, vertical field of view 2·atan(12.5/35) = %(fov)s°, 512 × 512.

%(exposure)s The floor directly below the light has %(lfloor)s W/m²/sr unoccluded direct (×2^exposure =
%(lfloor_e)s), the top of the tall block (not visible from the camera) is brighter and may clip.

%(solver)s
""" % {
        "counts": counts_block(s),
        "white": " ".join("%.3f" % v for v in refl["white"]),
        "red": " ".join("%.3f" % v for v in refl["red"]),
        "green": " ".join("%.3f" % v for v in refl["green"]),
        "ke": ", ".join(num(k) for k in ke),
        "power": ", ".join("%.4f" % (k * 0.01365) for k in ke),
        "lights": lights_block(s),
        "fov": "%.4f" % fov,
        "exposure": exposure_block(exposure, L, "the centre of the short block's top (0.186, 0.165, 0.169), "
                                               "the brightest visible directly lit white surface (Kd white)"),
        "lfloor": fnum(L_floor),
        "lfloor_e": fnum(L_floor * 2 ** exposure, 3),
        "solver": solver_block(solver, a_tot, 0.5478, floor_area),
    }
    s.write("Measured Cornell box with two white blocks (Cornell data, metres; red wall split into 2 triangles)",
            cams, exposure, solver, readme)
    return s


# --------------------------------------------------------------------------------------------------------
# Shared bits for the y-up rooms
# --------------------------------------------------------------------------------------------------------


def room(s, size_x, height, size_z, mats):
    """Room [0,size_x] x [0,height] x [0,size_z], all six faces facing inward, one object each."""
    faces = s.box_faces((0, 0, 0), (size_x, height, size_z), inward=True)
    names = ["floor", "ceiling", "wall_z0", "wall_z1", "wall_x0", "wall_x1"]
    # BOX_ORDER is -y, +y, -z, +z, -x, +x
    for name, f in zip(names, faces):
        s.add(name, mats[name], [f])


def ceiling_light(s, x0, x1, z0, z1, y, mat="light"):
    """Rectangular light at height y, facing down (-y): counter-clockwise seen from below."""
    x0, x1, z0, z1, y = F(x0), F(x1), F(z0), F(z1), F(y)
    s.add("light", mat, [[(x1, y, z0), (x1, y, z1), (x0, y, z1), (x0, y, z0)]])


# --------------------------------------------------------------------------------------------------------
# 2. Desk + chair
# --------------------------------------------------------------------------------------------------------


def desk_chair():
    s = Scene("desk_chair", "y")
    s.material("wall", (0.75, 0.75, 0.75), comment="white paint")
    s.material("ceiling", (0.8, 0.8, 0.8))
    s.material("floor", (0.55, 0.5, 0.45), comment="light grey-brown floor")
    s.material("wood", (0.6, 0.42, 0.26), comment="desk")
    s.material("metal", (0.35, 0.35, 0.38), comment="legs, handle")
    s.material("fabric", (0.18, 0.28, 0.55), comment="chair")
    s.material("plastic_dark", (0.08, 0.08, 0.09), comment="monitor")
    s.material("plastic_light", (0.7, 0.7, 0.68), comment="keyboard")
    s.material("book_red", (0.6, 0.12, 0.1))
    s.material("cardboard", (0.55, 0.4, 0.24))
    s.material("light", (0, 0, 0), (10, 10, 10), comment="ceiling panel light, 1.0 x 0.6 m")

    mats = {"floor": "floor", "ceiling": "ceiling", "wall_z0": "wall", "wall_z1": "wall",
            "wall_x0": "wall", "wall_x1": "wall"}
    room(s, 4, "2.7", 4, mats)
    ceiling_light(s, "1.5", "2.5", "2.0", "2.6", "2.695")

    # Desk: top slab 1.4 x 0.03 x 0.7 at 0.72..0.75, four 5 cm legs standing on the floor (no bottoms).
    s.box("desk_top", "wood", ("1.3", "0.72", "2.45"), ("2.7", "0.75", "3.15"))
    for i, (x0, z0) in enumerate([("1.33", "2.48"), ("2.62", "2.48"), ("1.33", "3.07"), ("2.62", "3.07")]):
        s.box("desk_leg_%d" % (i + 1), "metal", (x0, 0, z0), (F(x0) + F("0.05"), "0.72", F(z0) + F("0.05")),
              omit=("-y",))
    s.box("desk_drawer", "wood", ("2.18", "0.52", "2.5"), ("2.58", "0.72", "3.1"))
    s.box("drawer_handle", "metal", ("2.33", "0.605", "2.48"), ("2.43", "0.625", "2.5"))

    # Monitor (base, neck, screen), keyboard and a book on the desk.
    s.box("monitor_base", "plastic_dark", ("1.9", "0.75", "2.88"), ("2.1", "0.765", "3.04"))
    s.box("monitor_neck", "plastic_dark", ("1.98", "0.765", "2.945"), ("2.02", "0.86", "2.965"))
    s.box("monitor_screen", "plastic_dark", ("1.75", "0.86", "2.94"), ("2.25", "1.17", "2.97"))
    s.box("keyboard", "plastic_light", ("1.78", "0.75", "2.56"), ("2.22", "0.77", "2.71"))
    book_rot = rot_y(ROT_20_61, P("1.55", "0", "2.78"))
    s.box("desk_book", "book_red", ("1.43", "0.75", "2.695"), ("1.67", "0.785", "2.865"), xform=book_rot)

    # Chair: pulled out from the desk and turned by 16.26 deg about the vertical; seat 0.45 x 0.45 at 0.45.
    chair = rot_y(ROT_16_26, (0, 0, 0))
    move = lambda p: vadd(p, P("1.85", "0", "2.02"))
    cx = compose(chair, move)
    s.box("chair_seat", "fabric", ("-0.225", "0.41", "-0.225"), ("0.225", "0.45", "0.225"), xform=cx)
    legs = [("-0.215", "-0.215"), ("0.175", "-0.215"), ("-0.215", "0.175"), ("0.175", "0.175")]
    for i, (x0, z0) in enumerate(legs):
        s.box("chair_leg_%d" % (i + 1), "metal", (x0, 0, z0), (F(x0) + F("0.04"), "0.41", F(z0) + F("0.04")),
              omit=("-y",), xform=cx)
    # Back posts stand on the seat at the rear (-z local, away from the desk); the backrest spans between them.
    for i, x0 in enumerate(["-0.215", "0.175"]):
        s.box("chair_post_%d" % (i + 1), "fabric", (x0, "0.45", "-0.215"), (F(x0) + F("0.04"), "0.92", "-0.175"),
              xform=cx)
    s.box("chair_backrest", "fabric", ("-0.175", "0.6", "-0.205"), ("0.175", "0.9", "-0.185"), xform=cx)

    # Cardboard box on the floor (no bottom), turned by 36.87 deg.
    s.box("floor_box", "cardboard", ("2.95", 0, "2.7"), ("3.35", "0.32", "3.05"), omit=("-y",),
          xform=rot_y(ROT_36_87, P("3.15", "0", "2.875")))

    cams = [{"name": "main", "position": (0.7, 1.6, 0.7), "look_at": (2.05, 0.45, 2.55), "up": (0, 1, 0),
             "fov_y_deg": 50.0, "width": 512, "height": 384}]
    ref_pt = P("2.0", "0.75", "2.5")
    L = direct_white_radiance(s, ref_pt, (0, 1, 0), (0.75, 0.75, 0.75))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 16.0, 2.0)
    solver = tuned(solver, bf_eps=0.0005, min_area=0.002, leaves=4024)
    L_floor = direct_white_radiance(s, P("2.0", "0", "2.3"), (0, 1, 0), (0.75, 0.75, 0.75))
    readme = """# desk_chair

A room with a desk, a chair and a few objects on the desk, lit by one **large** rectangular ceiling light,
modelled on the "Desk+Chair" test scene of Drettakis & Sillion 1996 (*Accurate visibility and meshing
calculations for hierarchical radiosity*, §5: 133 polygons, 268 distinct edges, large light source, large
penumbrae). The paper gives no geometry; this scene is our own construction matching its description and
its size.

**Tests:** large penumbrae on the floor under the desk and the chair (thin legs and slabs under a large
source), shadows of small objects on the desk top, objects resting exactly on the floor (leg bottoms at
y = 0: contact degeneracies, D0 events), objects touching each other (legs under the desk top, posts on the
seat, backrest between the posts, monitor parts), rotated boxes (chair, book, cardboard box) whose edges are
not parallel to the light's edges, and the paper's mesh-size regime.

**Units / axes:** metres, +y up. Room [0,4] × [0,2.7] × [0,4] (x × y × z).

## Counts

%(counts)s

Paper: 133 polygons / 268 edges; 133 = 7 + 6·21 and 268 = 16 + 12·21, i.e. consistent with a room (6 faces,
12 edges), a light (1, 4) and 21 closed boxes (6, 12 each); the paper does not describe the geometry. This
scene has a room, a light and 21 boxes (so exactly 268 edges), but the **9 bottom faces that lie on the floor are omitted**
(8 legs and the cardboard box): such a face is coplanar with the floor, covered by it, unlit and invisible,
and would only add a coplanar overlap with the main receiver. Hence %(polys)d polygons. All other boxes are
closed (6 faces), including faces in contact with other objects (leg tops under the desk top, post bottoms on
the seat, the backrest's ends against the posts, monitor parts): those are the "touching objects" cases.

## Contents

| object(s) | boxes | notes |
|---|---:|---|
| room: floor, ceiling, 4 walls | – | 6 quads facing inward |
| light | – | 1.0 × 0.6 m at y = 2.695 (5 mm below the ceiling), facing down, centred at (x, z) = (2.0, 2.3) |
| desk top | 1 | 1.4 × 0.03 × 0.7 m, top at 0.75 m |
| desk legs | 4 | 5 × 5 cm, y = 0 … 0.72 (touch the floor and the desk top), no bottom |
| drawer block + handle | 2 | hanging under the desk top (touching it); handle on its front |
| monitor base, neck, screen | 3 | stacked, touching |
| keyboard, book | 2 | book turned by 20.61° |
| chair seat, 4 legs, 2 back posts, backrest | 8 | whole chair turned by 16.26° about the vertical; legs without bottoms |
| cardboard box on the floor | 1 | turned by 36.87°, no bottom |

Materials: walls white Kd 0.75, ceiling 0.8, floor (0.55, 0.5, 0.45), wood desk, blue fabric chair, etc.
(see the MTL). Light: Kd 0, Ke = 10 W/m² (white), emitted power 6 W.

%(lights)s

## Camera, exposure, solver

Camera: a 3/4 view from the x = 0, z = 0 corner side, position (0.7, 1.6, 0.7), look_at (2.05, 0.45, 2.55),
up +y, fov_y 50°, 512 × 384 (+x is to the viewer's left): shows the desk, the chair and their shadows on the floor.

%(exposure)s The floor below the light centre has %(lfloor)s W/m²/sr unoccluded direct (×2^exposure =
%(lfloor_e)s).

%(solver)s

Numbers: all dimensions are our own choices (ordinary furniture sizes); the only numbers from elsewhere are
the paper's polygon/edge counts that the scene is sized to.
""" % {
        "counts": counts_block(s),
        "polys": s.counts()[0],
        "lights": lights_block(s),
        "exposure": exposure_block(exposure, L, "the desk top at (2.0, 0.75, 2.5), the directly lit surface "
                                               "nearest to the light (a white Kd 0.75 assumed)"),
        "lfloor": fnum(L_floor),
        "lfloor_e": fnum(L_floor * 2 ** exposure, 3),
        "solver": solver_block(solver, a_tot, 2.0, 16.0),
    }
    s.write("Desk and chair in a 4 x 4 x 2.7 m room under a large 1.0 x 0.6 m ceiling light (after Drettakis & "
            "Sillion 1996)", cams, exposure, solver, readme)
    return s


# --------------------------------------------------------------------------------------------------------
# 3. Books
# --------------------------------------------------------------------------------------------------------

BOOK_COLOURS = [
    ("book_red", (0.55, 0.1, 0.08)), ("book_blue", (0.1, 0.18, 0.45)), ("book_green", (0.12, 0.38, 0.16)),
    ("book_cream", (0.78, 0.72, 0.55)), ("book_ochre", (0.7, 0.5, 0.12)), ("book_grey", (0.4, 0.4, 0.42)),
    ("book_black", (0.06, 0.06, 0.07)), ("book_white", (0.8, 0.8, 0.78)), ("book_purple", (0.32, 0.14, 0.4)),
]


def mmF(v):
    return F(v) / 1000


def books():
    s = Scene("books", "y")
    s.material("wall", (0.75, 0.75, 0.75), comment="white paint")
    s.material("ceiling", (0.8, 0.8, 0.8))
    s.material("floor", (0.5, 0.45, 0.4))
    s.material("bookcase", (0.62, 0.46, 0.3), comment="light wood")
    for name, kd in BOOK_COLOURS:
        s.material(name, kd)
    s.material("light", (0, 0, 0), (10, 10, 10), comment="ceiling panel light, 1.0 x 0.6 m")

    mats = {"floor": "floor", "ceiling": "ceiling", "wall_z0": "wall", "wall_z1": "wall",
            "wall_x0": "wall", "wall_x1": "wall"}
    room(s, "3.5", "2.6", "3.5", mats)
    ceiling_light(s, "1.25", "2.25", "2.2", "2.8", "2.595")

    # Bookcase against the back wall (z = 3.5) with a 2 cm gap: two side panels standing on the floor
    # (no bottoms) and four boards between them (end faces touching the panels).
    X0, X1 = F("1.25"), F("2.25")            # inner faces of the side panels
    Z0, Z1 = F("3.18"), F("3.48")            # front and back of the bookcase
    s.box("case_side_x0", "bookcase", ("1.23", 0, Z0), (X0, "1.22", Z1), omit=("-y",))
    s.box("case_side_x1", "bookcase", (X1, 0, Z0), ("2.27", "1.22", Z1), omit=("-y",))
    boards = [("case_board_bottom", "0.06", "0.08"), ("case_shelf_1", "0.44", "0.46"),
              ("case_shelf_2", "0.82", "0.84"), ("case_board_top", "1.2", "1.22")]
    for name, y0, y1 in boards:
        s.box(name, "bookcase", (X0, y0, Z0), (X1, y1, Z1))

    colour = [0]

    def next_mat():
        m = BOOK_COLOURS[(colour[0] * 4) % len(BOOK_COLOURS)][0]
        colour[0] += 1
        return m

    count = [0]

    def name():
        count[0] += 1
        return "book_%02d" % count[0]

    def shelf_row(y0, ceiling_y, items):
        """items: ('up', gap, t, h, d, setback) | ('lean_l'/'lean_r', gap, t, h, d, setback, rot)
        | ('flat', gap, length, t, d, setback, rot_or_None, stack_on_previous).  Sizes in mm.
        Books stand on the board top y0; x advances from the x = 1.25 panel. Leaning books rest on their
        bottom edge (edge contact with the board) and lean with a 1 mm clearance from the neighbour."""
        x = X0
        last_top = {}
        for it in items:
            kind, gap = it[0], mmF(it[1])
            if kind == "up":
                t, h, d, sb = (mmF(v) for v in it[2:6])
                x += gap
                assert y0 + h < ceiling_y
                s.box(name(), next_mat(), (x, y0, Z0 + sb), (x + t, y0 + h, Z0 + sb + d))
                x += t
            elif kind in ("lean_l", "lean_r"):
                t, h, d, sb = (mmF(v) for v in it[2:6])
                sn, cs = it[6]
                assert y0 + h * cs + t * sn < ceiling_y
                if kind == "lean_l":
                    # pivot = bottom-left edge; top goes to -x; its top-left edge is 'gap' right of x.
                    px = x + gap + h * sn
                    xf = rot_z((sn, cs), (px, y0, 0))
                    s.box(name(), next_mat(), (px, y0, Z0 + sb), (px + t, y0 + h, Z0 + sb + d), xform=xf)
                    x = px + t * cs
                else:
                    # pivot = bottom-right edge; top goes to +x.
                    px = x + gap + t * cs
                    xf = rot_z((-sn, cs), (px, y0, 0))
                    s.box(name(), next_mat(), (px - t, y0, Z0 + sb), (px, y0 + h, Z0 + sb + d), xform=xf)
                    x = px + h * sn
            elif kind == "flat":
                ln, t, d, sb = (mmF(v) for v in it[2:6])
                r, stack = it[6], it[7]
                if stack:
                    bx0, base = last_top["x0"], last_top["top"]
                    bx0 += gap
                else:
                    x += gap
                    bx0, base = x, y0
                lo, hi = (bx0, base, Z0 + sb), (bx0 + ln, base + t, Z0 + sb + d)
                xf = None
                if r is not None:
                    c = ((lo[0] + hi[0]) / 2, base, (lo[2] + hi[2]) / 2)
                    xf = rot_y(r, c)
                s.box(name(), next_mat(), lo, hi, xform=xf)
                assert base + t < ceiling_y
                last_top = {"x0": bx0, "top": base + t}
                if not stack:
                    x = bx0 + ln
            assert x <= X1, (x, it)
        return x

    # Bottom board (top at 0.08, clear height 0.36): 11 standing/leaning + a stack of 2 lying flat.
    shelf_row(F("0.08"), F("0.44"), [
        ("up", 4, 35, 300, 220, 10), ("up", 2, 28, 280, 210, 20), ("up", 3, 45, 310, 230, 5),
        ("up", 2, 22, 260, 190, 30), ("up", 3, 30, 290, 200, 15), ("up", 2, 50, 320, 240, 8),
        ("lean_l", 1, 25, 270, 190, 25, ROT_16_26), ("up", 3, 40, 250, 180, 40),
        ("up", 2, 33, 240, 180, 35), ("up", 5, 27, 300, 210, 12), ("up", 2, 38, 280, 200, 20),
        ("flat", 120, 240, 40, 170, 30, None, False), ("flat", 12, 220, 35, 160, 45, ROT_4_35, True),
    ])
    # Shelf 1 (top at 0.46): 10 books with a gap in the middle and two leaning ones.
    shelf_row(F("0.46"), F("0.82"), [
        ("up", 6, 30, 230, 170, 25), ("up", 2, 42, 250, 180, 20), ("up", 2, 26, 240, 175, 30),
        ("lean_r", 2, 24, 230, 170, 35, ROT_4_35), ("up", 2, 36, 260, 190, 15),
        ("up", 160, 55, 300, 230, 5), ("up", 3, 20, 210, 150, 60), ("lean_l", 1, 32, 280, 200, 18, ROT_20_61),
        ("up", 4, 28, 270, 190, 22), ("up", 2, 46, 310, 220, 10),
    ])
    # Shelf 2 (top at 0.84): 8 books, the last one leaning against the x = 2.25 panel.
    x_end = shelf_row(F("0.84"), F("1.2"), [
        ("up", 10, 40, 290, 210, 15), ("up", 2, 34, 300, 215, 12), ("up", 3, 29, 270, 195, 20),
        ("flat", 40, 260, 45, 190, 25, ROT_16_26, False), ("up", 60, 38, 240, 175, 30),
        ("up", 2, 24, 250, 180, 28), ("up", 3, 44, 280, 200, 16),
    ])
    # last book leans toward +x against the x = 2.25 panel with 1 mm clearance at its top-right edge
    t, h, d, sb = mmF(26), mmF(265), mmF(185), mmF(22)
    sn, cs = ROT_32_52
    px = X1 - mmF(1) - h * sn
    assert px - t * cs > x_end
    s.box(name(), next_mat(), (px - t, F("0.84"), Z0 + sb), (px, F("0.84") + h, Z0 + sb + d),
          xform=rot_z((-sn, cs), (px, F("0.84"), 0)))
    # On top of the bookcase (1.22): a stack of two books lying flat, turned.
    shelf_row(F("1.22"), F("2.0"), [
        ("flat", 300, 280, 50, 210, 40, ROT_16_26, False), ("flat", 20, 230, 38, 170, 60, neg(ROT_20_61), True),
    ])
    nbooks = count[0]

    cams = [{"name": "main", "position": (1.15, 1.3, 1.2), "look_at": (1.76, 0.64, 3.3), "up": (0, 1, 0),
             "fov_y_deg": 45.0, "width": 512, "height": 512}]
    ref_pt = P("1.75", "1.22", "3.2")
    L = direct_white_radiance(s, ref_pt, (0, 1, 0), (0.75, 0.75, 0.75))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 3.5 * 3.5, 1.8)
    solver = tuned(solver, bf_eps=0.0001, min_area=0.001, leaves=9056)
    L_spine = direct_white_radiance(s, P("1.75", "0.6", "3.2"), (0, 0, -1), (0.75, 0.75, 0.75))
    readme = """# books

A bookcase full of books in a room lit by one large rectangular ceiling light, modelled on the "Books" test
scene of Drettakis & Sillion 1996 (§5: 241 polygons, 484 distinct edges, large light source, many regions of
small fine shadow). The paper gives no geometry; this scene is our own construction matching its
description and size.

**Tests:** many small, fine shadows (books on each other and on the boards, shelf boards shadowing the books
below, narrow gaps between books), books resting exactly on the boards (contact), books touching each other
(a stack, books lying flat), books leaning at 4.35°, 16.26°, 20.61° and 32.52° about the depth axis (rest on
one bottom edge: edge contact with the board; 1 mm clearance from the neighbour they lean toward), books
turned in plan, and the paper's mesh-size regime.

**Units / axes:** metres, +y up. Room [0,3.5] × [0,2.6] × [0,3.5]; the bookcase stands 2 cm in front of the
back wall (z = 3.5), its front at z = 3.18, facing the room (−z).

## Counts

%(counts)s

Paper: 241 polygons / 484 edges; 241 = 7 + 6·39 and 484 = 16 + 12·39, i.e. consistent with a room, a light
and 39 closed boxes (the paper does not describe the geometry). This scene: room, light, 6 bookcase
boxes and %(nbooks)d books = 39 boxes, which would give the same 484 edges; but the top board is flush with
the tops of the side panels, so the two end edges of its top face coincide with the panels' inner top edges
(same vertex positions: coplanar adjacent faces of different objects sharing an edge), hence %(edges)d
distinct edges. The 2 bottom faces of the side panels lie on the floor and are omitted (coplanar with the
floor, covered, unlit), hence %(polys)d polygons. Every book is a closed box (6 faces), including the faces
touching a board or another book.

## Contents

| object(s) | boxes | notes |
|---|---:|---|
| room | – | 6 quads facing inward |
| light | – | 1.0 × 0.6 m at y = 2.595 (5 mm below the ceiling), facing down, centred at (x, z) = (1.75, 2.5), 0.68 m in front of the bookcase |
| bookcase sides | 2 | 2 cm × 1.22 m × 0.3 m, standing on the floor (no bottoms) |
| bookcase boards | 4 | bottom 0.06–0.08, shelves 0.44–0.46 and 0.82–0.84, top 1.20–1.22, between the sides (end faces touching them) |
| books, bottom board | 13 | 10 upright, 1 leaning toward −x (16.26°), 2 lying flat stacked at the +x end (upper one turned 4.35°) |
| books, shelf 1 | 10 | 8 upright (gap in the middle), 1 leaning toward +x (4.35°), 1 leaning toward −x (20.61°) |
| books, shelf 2 | 8 | 6 upright, 1 lying flat turned 16.26°, 1 leaning toward +x against the x = 2.25 panel (32.52°) |
| books, top | 2 | stacked flat, turned 16.26° and −20.61° |

Book sizes: 20–55 mm thick, 210–320 mm tall, 150–240 mm deep, set back 5–60 mm from the front. Materials:
9 book colours, light wood bookcase, white walls (Kd 0.75). Light: Kd 0, Ke = 10 W/m², emitted power 6 W.

%(lights)s

## Camera, exposure, solver

Camera: position (1.15, 1.3, 1.2), look_at (1.76, 0.64, 3.3), up +y, fov_y 45°, 512 × 512: the whole
bookcase slightly from the side (+x is to the viewer's left, as in the Cornell box) and above, with the books, their shadows on the boards and on each other.

%(exposure)s Book spines (facing −z) are lit at grazing angles and are much darker: a white spine at
(1.75, 0.6, 3.2) would have %(lspine)s W/m²/sr unoccluded (×2^exposure = %(lspine_e)s).

%(solver)s

Numbers: all dimensions are our own choices; the only numbers from elsewhere are the paper's polygon/edge
counts that the scene is sized to.
""" % {
        "counts": counts_block(s),
        "nbooks": nbooks,
        "polys": s.counts()[0],
        "edges": s.counts()[1],
        "lights": lights_block(s),
        "exposure": exposure_block(exposure, L, "the bookcase top at (1.75, 1.22, 3.2), the directly lit "
                                               "surface nearest to the light (a white Kd 0.75 assumed)"),
        "lspine": fnum(L_spine),
        "lspine_e": fnum(L_spine * 2 ** exposure, 3),
        "solver": solver_block(solver, a_tot, 1.8, 3.5 * 3.5),
    }
    s.write("A bookcase with %d books in a 3.5 x 3.5 x 2.6 m room under a large 1.0 x 0.6 m ceiling light "
            "(after Drettakis & Sillion 1996)" % nbooks, cams, exposure, solver, readme)
    return s


# --------------------------------------------------------------------------------------------------------
# 4-6. Analytic scenes (z up)
# --------------------------------------------------------------------------------------------------------


def square_z(x0, x1, y0, y1, z, up):
    """Axis-aligned square in the plane z, facing +z (up=True) or -z."""
    x0, x1, y0, y1, z = F(x0), F(x1), F(y0), F(y1), F(z)
    f = [(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]
    return f if up else list(reversed(f))


def simple_materials(s):
    s.material("light", (0, 0, 0), (1, 1, 1), comment="unit emitter")
    s.material("grey", (0.5, 0.5, 0.5), comment="receiver / occluder")


ANALYTIC_NOTE = ("**Units / axes:** metres, **+z up** (unlike the rooms, which are y-up); the JSON camera uses "
                 "up = (0, 0, 1).")


def occluder():
    s = Scene("occluder", "z")
    simple_materials(s)
    s.add("source", "light", [square_z(-1, 1, -1, 1, 2, up=False)])
    s.add("occluder", "grey", [square_z("-0.25", "0.25", "-0.25", "0.25", 1, up=True)])
    s.add("floor", "grey", [square_z(-3, 3, -3, 3, 0, up=True)])
    cams = [{"name": "main", "position": (0, -5, 4), "look_at": (0, 0, 0), "up": (0, 0, 1),
             "fov_y_deg": 50.0, "width": 512, "height": 512}]
    # Brightest floor point: visible-source form factor = full source minus the occluder's shadow on the
    # source plane (central projection from the point, t = 2), maximised on a 5 cm grid: (0.7, 0, 0).
    def visible_ff(px, py):
        src = s.lights()[0][1]
        full = point_polygon_ff((px, py, 0), (0, 0, 1), src)
        xs = [px + 2 * (x - px) for x in (-0.25, 0.25)]
        ys = [py + 2 * (y - py) for y in (-0.25, 0.25)]
        x0, x1, y0, y1 = max(min(xs), -1), min(max(xs), 1), max(min(ys), -1), min(max(ys), 1)
        if x0 >= x1 or y0 >= y1:
            return full
        return full - point_polygon_ff((px, py, 0), (0, 0, 1), [(x0, y0, 2), (x1, y0, 2), (x1, y1, 2), (x0, y1, 2)])
    best = max((visible_ff(i / 20, j / 20), i, j) for i in range(61) for j in range(i + 1))
    assert (best[1], best[2]) == (14, 0), best
    L = 0.5 * best[0] / math.pi
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 36.0, 2.0)
    readme = """# occluder

The point-to-visible-source oracle scene (ARCHITECTURE.md §7): a square source, a square occluder half-way,
a floor.

%(note)s

| object | geometry | faces | material |
|---|---|---|---|
| `source` | square [−1,1]² at z = 2 | −z (down), counter-clockwise seen from below | Kd 0, Ke = 1 (all channels) |
| `occluder` | square [−0.25,0.25]² at z = 1, one quad | +z (toward the light) | Kd 0.5 |
| `floor` | square [−3,3]² at z = 0 | +z | Kd 0.5 |

The occluder is one-sided (it faces the light and receives on its top only) but, like every polygon, it
blocks rays from both sides.

**Exact test values** (ARCHITECTURE.md §7, checked numerically): the form factor from a point of the floor
(normal +z) to the visible part of the source is **F = 0.165979 at the origin** and **F = 0.175585 at
(0.6, 0.3, 0)**. (Unoccluded, the origin sees F = %(f0)s; the occluder's shadow from the origin is the
centred square [−0.5,0.5]² on the source plane.) The direct-only solution is the exact one: the
source reflects nothing (Kd 0), the floor cannot see the occluder's front (top) side and the occluder's top
cannot see the floor, so the floor's radiosity is exactly 0.5 · Ke · F(p) (0.0829895 at the origin,
0.0877925 at (0.6, 0.3, 0)) and the occluder's top is 0.5 · Ke · F to the whole source.

## Counts

%(counts)s

%(lights)s

## Camera, exposure, solver

Camera: (0, −5, 4) looking at the origin, up +z, fov_y 50°, 512 × 512.

%(exposure)s

%(solver)s
""" % {"note": ANALYTIC_NOTE, "counts": counts_block(s), "lights": lights_block(s),
       "f0": "%.6f" % point_polygon_ff((0, 0, 0), (0, 0, 1), s.lights()[0][1]),
       "exposure": exposure_block(exposure, L, "the brightest floor point, (0.7, 0, 0), where the visible "
                                               "source gives F = %.6f (the floor's Kd 0.5)" % best[0], what="direct radiance",
                                   tail="it is also the exact solution there (see above)"),
       "solver": solver_block(solver, a_tot, 2.0, 36.0)}
    s.write("Oracle scene: 2x2 source at z=2 facing down, 0.5x0.5 occluder at z=1, 6x6 floor (z up)",
            cams, exposure, solver, readme)
    return s


def parallel_squares():
    s = Scene("parallel_squares", "z")
    simple_materials(s)
    s.add("emitter", "light", [square_z(0, 1, 0, 1, 1, up=False)])
    s.add("receiver", "grey", [square_z(0, 1, 0, 1, 0, up=True)])
    cams = [{"name": "main", "position": (0.5, -1.3, 0.5), "look_at": (0.5, 0.5, 0.5), "up": (0, 0, 1),
             "fov_y_deg": 70.0, "width": 512, "height": 512}]
    L = direct_white_radiance(s, P("0.5", "0.5", 0), (0, 0, 1), (0.5, 0.5, 0.5))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 1.0, 1.0)
    readme = """# parallel_squares

Two directly opposed parallel unit squares at distance 1: Howell's catalogue configuration C-11,
**F12 = 0.199825** (ARCHITECTURE.md §7). Nothing else in the scene.

%(note)s

| object | geometry | faces | material |
|---|---|---|---|
| `emitter` | [0,1]² at z = 1 | −z (toward the receiver) | Kd 0, Ke = 1 |
| `receiver` | [0,1]² at z = 0 | +z | Kd 0.5, Ke 0 |

Expected: receiver irradiance averaged over its area = Ke · F(receiver → emitter) = 0.199825 (by symmetry
F12 = F21); receiver radiosity = 0.5 · 0.199825 = 0.0999125 (no other surface, the emitter reflects
nothing). Power received = 0.199825 W. Point value at the receiver centre: F = %(fc)s (unoccluded, Lambert).

## Counts

%(counts)s

%(lights)s

## Camera, exposure, solver

Camera between the two planes, (0.5, −1.3, 0.5) looking at (0.5, 0.5, 0.5), up +z, fov_y 70°: sees the
receiver from above and the emitter from below, in perspective.

%(exposure)s

%(solver)s
""" % {"note": ANALYTIC_NOTE, "counts": counts_block(s), "lights": lights_block(s),
       "fc": "%.6f" % point_polygon_ff((0.5, 0.5, 0), (0, 0, 1), s.lights()[0][1]),
       "exposure": exposure_block(exposure, L, "the receiver centre (its Kd 0.5)", tail="there is no indirect light"),
       "solver": solver_block(solver, a_tot, 1.0, 1.0)}
    s.write("Howell C-11: opposed parallel unit squares at distance 1, F12 = 0.199825 (z up)",
            cams, exposure, solver, readme)
    return s


def perpendicular_squares():
    s = Scene("perpendicular_squares", "z")
    simple_materials(s)
    # plane x = 0, y,z in [0,1], facing +x: counter-clockwise seen from +x
    e = [P(0, 0, 0), P(0, 1, 0), P(0, 1, 1), P(0, 0, 1)]
    s.add("emitter", "light", [e])
    s.add("receiver", "grey", [square_z(0, 1, 0, 1, 0, up=True)])
    cams = [{"name": "main", "position": (2.2, -1.4, 1.5), "look_at": (0.35, 0.5, 0.3), "up": (0, 0, 1),
             "fov_y_deg": 45.0, "width": 512, "height": 512}]
    L = direct_white_radiance(s, P("0.1", "0.5", 0), (0, 0, 1), (0.5, 0.5, 0.5))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 1.0, 0.5)
    readme = """# perpendicular_squares

Two unit squares sharing an edge at a right angle: Howell's catalogue configuration C-14 with
w = h = l = 1, **F = 0.200044** (ARCHITECTURE.md §7). Nothing else in the scene.

%(note)s

| object | geometry | faces | material |
|---|---|---|---|
| `emitter` | plane x = 0, y ∈ [0,1], z ∈ [0,1] | +x | Kd 0, Ke = 1 |
| `receiver` | plane z = 0, x ∈ [0,1], y ∈ [0,1] | +z | Kd 0.5, Ke 0 |

The two squares share the edge x = z = 0, y ∈ [0,1] (same two vertices in the OBJ): the form factor kernel
is singular along it, a good test of quadrature near a shared edge. Expected: area-averaged receiver
irradiance = 0.200044 (equal areas, so F12 = F21), receiver radiosity = 0.100022.

## Counts

%(counts)s

%(lights)s

## Camera, exposure, solver

Camera (2.2, −1.4, 1.5) looking at (0.35, 0.5, 0.3), up +z, fov_y 45°: in front of both faces.

%(exposure)s

%(solver)s
""" % {"note": ANALYTIC_NOTE, "counts": counts_block(s), "lights": lights_block(s),
       "exposure": exposure_block(exposure, L, "the receiver point (0.1, 0.5, 0) near the shared edge (its Kd 0.5)",
                                  tail="there is no indirect light"),
       "solver": solver_block(solver, a_tot, 0.5, 1.0)}
    s.write("Howell C-14: perpendicular unit squares sharing an edge, F = 0.200044 (z up)",
            cams, exposure, solver, readme)
    return s


# --------------------------------------------------------------------------------------------------------
# 7. Degenerate scenes (z up)
# --------------------------------------------------------------------------------------------------------

DEGENERATE_CAMERA = [{"name": "main", "position": (0, -4.5, 3.5), "look_at": (0, 0, 0.2), "up": (0, 0, 1),
                      "fov_y_deg": 45.0, "width": 512, "height": 512}]


def degenerate_readme(s, title, what, table, exposure, L, where, solver, a_tot, floor_area):
    return """# %s

%s

%s

%s

## Counts

%s

%s

Camera (0, −4.5, 3.5) looking at (0, 0, 0.2), up +z, fov_y 45°, 512 × 512. %s

%s
""" % (title, what, ANALYTIC_NOTE, table, counts_block(s), lights_block(s),
       exposure_block(exposure, L, where), solver_block(solver, a_tot, 2.0, floor_area))


def degenerate_contact():
    s = Scene("degenerate_contact", "z")
    simple_materials(s)
    s.add("source", "light", [square_z("-0.5", "0.5", "-0.5", "0.5", 2, up=False)])
    s.add("floor", "grey", [square_z(-2, 2, -2, 2, 0, up=True)])
    s.box("box_closed", "grey", ("-0.6", "-0.2", 0), ("-0.2", "0.2", "0.4"))
    s.box("box_open", "grey", ("0.2", "-0.2", 0), ("0.6", "0.2", "0.4"), omit=("-z",))
    L = direct_white_radiance(s, P(0, 0, 0), (0, 0, 1), (0.5, 0.5, 0.5))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 16.0, 2.0)
    table = """Contact (D0) degeneracies: boxes resting exactly on the receiver under a source.

| object | geometry | notes |
|---|---|---|
| `source` | [−0.5,0.5]² at z = 2, facing −z | Kd 0, Ke 1 |
| `floor` | [−2,2]² at z = 0, facing +z | Kd 0.5 |
| `box_closed` | [−0.6,−0.2] × [−0.2,0.2] × [0,0.4], **6 faces** | its bottom face lies in the floor plane, facing −z: a coplanar, opposite-facing overlap with the floor |
| `box_open` | [0.2,0.6] × [−0.2,0.2] × [0,0.4], 5 faces (no bottom) | the usual way objects rest on the floor in the shipped scenes |"""
    readme = degenerate_readme(s, "degenerate_contact", "Two boxes resting exactly on the floor (their "
                               "bottom edges lie in the receiver plane) under a square source; one closed, "
                               "one without its bottom face.", table, exposure, L,
                               "the floor point below the source centre, (0, 0, 0), ignoring occluders (Kd 0.5)", solver, a_tot, 16.0)
    s.write("Degenerate: boxes resting on the floor (one closed, one open at the bottom) under a source (z up)",
            DEGENERATE_CAMERA, exposure, solver, readme)
    return s


def degenerate_parallel():
    s = Scene("degenerate_parallel", "z")
    simple_materials(s)
    s.add("source", "light", [square_z("-0.5", "0.5", "-0.5", "0.5", 2, up=False)])
    s.add("floor", "grey", [square_z(-2, 2, -2, 2, 0, up=True)])
    s.add("occluder_a", "grey", [square_z("-0.5", "0", "-0.3", "0.3", 1, up=True)])
    s.add("occluder_b", "grey", [square_z("0.1", "0.4", "-0.3", "0.3", 1, up=True)])
    s.add("occluder_c", "grey", [square_z("-0.5", "-0.2", "-0.3", "0.3", "0.5", up=True)])
    L = direct_white_radiance(s, P(0, 0, 0), (0, 0, 1), (0.5, 0.5, 0.5))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 16.0, 2.0)
    table = """Parallel and collinear edges: every occluder edge is parallel to two source edges, so VE and EV
events coincide (degenerate wedges), and several edges are collinear or coplanar.

| object | geometry (all facing +z, Kd 0.5) | degeneracy |
|---|---|---|
| `source` | [−0.5,0.5]² at z = 2, facing −z, Ke 1 | |
| `floor` | [−2,2]² at z = 0 | receiver |
| `occluder_a` | [−0.5,0] × [−0.3,0.3] at z = 1 | its edge x = −0.5 lies directly below the source edge x = −0.5 (both in the plane x = −0.5) |
| `occluder_b` | [0.1,0.4] × [−0.3,0.3] at z = 1 | coplanar with `occluder_a`; its edges y = ±0.3 are collinear with those of `occluder_a` |
| `occluder_c` | [−0.5,−0.2] × [−0.3,0.3] at z = 0.5 | below `occluder_a`: its edge x = −0.5 is in the same vertical plane as the source edge and `occluder_a`'s edge (three coplanar parallel edges); its edges y = ±0.3 lie in the planes y = ±0.3 with those of `occluder_a` and `occluder_b` |"""
    readme = degenerate_readme(s, "degenerate_parallel", "Occluder edges parallel to source edges, and "
                               "collinear / coplanar occluder edges.", table, exposure, L,
                               "the floor point below the source centre, (0, 0, 0), ignoring occluders (Kd 0.5)", solver, a_tot, 16.0)
    s.write("Degenerate: occluder edges parallel to and in a common plane with source edges, collinear edges (z up)",
            DEGENERATE_CAMERA, exposure, solver, readme)
    return s


def degenerate_coplanar():
    s = Scene("degenerate_coplanar", "z")
    simple_materials(s)
    s.material("grey_dark", (0.3, 0.3, 0.3), comment="second floor quad")
    s.add("source", "light", [square_z("-0.5", "0.5", "-0.5", "0.5", 2, up=False)])
    s.add("floor_left", "grey", [square_z(-2, 0, -2, 2, 0, up=True)])
    s.add("floor_right", "grey_dark", [square_z(0, 2, -2, 2, 0, up=True)])
    # A vertical fin standing on the floor across the shared edge x = 0, in the plane y = 0.3, facing -y.
    fin = [P("0.4", "0.3", 0), P("0.4", "0.3", "0.3"), P("-0.4", "0.3", "0.3"), P("-0.4", "0.3", 0)]
    s.add("fin", "grey", [fin])
    L = direct_white_radiance(s, P(0, 0, 0), (0, 0, 1), (0.5, 0.5, 0.5))
    exposure = choose_exposure(L)
    solver, a_tot = provisional_solver(s, 16.0, 2.0)
    table = """Coplanar adjacent receivers and an occluder touching the receiver.

| object | geometry | notes |
|---|---|---|
| `source` | [−0.5,0.5]² at z = 2, facing −z, Ke 1 | |
| `floor_left` | [−2,0] × [−2,2] at z = 0, facing +z, Kd 0.5 | coplanar with `floor_right`, sharing the edge x = 0 (same two OBJ vertices) |
| `floor_right` | [0,2] × [−2,2] at z = 0, facing +z, Kd 0.3 | |
| `fin` | vertical quad in the plane y = 0.3, x ∈ [−0.4,0.4], z ∈ [0,0.3], facing −y (toward the source's side of the fin), Kd 0.5 | its bottom edge lies on the floor (touches the receiver) and crosses the shared edge at (0, 0.3, 0), which is a T-junction on the shared edge; one-sided, still blocks rays from both sides |"""
    readme = degenerate_readme(s, "degenerate_coplanar", "Two coplanar floor quads sharing an edge, and a "
                               "one-sided occluder standing on them across the shared edge.", table, exposure,
                               L, "the floor point below the source centre, (0, 0, 0), ignoring occluders (Kd 0.5)", solver, a_tot, 16.0)
    s.write("Degenerate: two coplanar floor quads sharing an edge, a fin standing on them (z up)",
            DEGENERATE_CAMERA, exposure, solver, readme)
    return s


# --------------------------------------------------------------------------------------------------------


INDEX = """# Shipped scenes

Each scene lives in `scenes/<name>/`: `<name>.obj` (geometry), `<name>.mtl` (materials), `<name>.json`
(cameras, exposure, solver parameters) and a `README.md` (what it tests, units, counts, where its numbers
come from). Everything except `bad/` and `reading_room/` (its own `make_model.py`) is produced by `generate.py`
(standard library only, deterministic), except the sensitivity variants `*_dark` and `*_small_light`, written
by `variants.py` from the generated `desk_chair` and `books` (each in its own folder, as the study's cache
keys hash a scene folder's OBJ and MTL files):

    python3 scenes/generate.py     # regenerate every scene (byte-identical output)
    python3 scenes/variants.py     # then the sensitivity variants (byte-identical output)
    python3 scenes/check.py        # independent checks: planarity, convexity, orientation, overlaps,
                                   # counts, the analytic test values, the bad inputs, regeneration

Do not edit the generated files by hand; change `generate.py` and regenerate.

| scene | up | polygons | distinct edges | lights (area m², Ke W/m²) | exposure | what it is |
|---|---|---:|---:|---|---:|---|
%(rows)s
| [`reading_room`](reading_room/README.md) | +y | 112 (121 loaded) | 224 | 0.36, from the scene file: 3400 lm | 1 | A model as a modelling tool exports it: outward-facing room (two-sided in the scene file), furniture against floor and walls, a luminaire flush with the ceiling, no Ke (written by its own `make_model.py`, not generate.py) |
| [`desk_chair_dark`](desk_chair_dark/README.md), [`books_dark`](books_dark/README.md) | +y | as the base | | as the base | 4.12, 3.82 | sensitivity variants (`variants.py`, issue 14): the base OBJ and MTL, every reflectance × 0.4 by the scene file (walls 0.30) |
| [`desk_chair_small_light`](desk_chair_small_light/README.md), [`books_small_light`](books_small_light/README.md) | +y | as the base | | 0.15, (40, 40, 40) | 2.8, 2.5 | sensitivity variants (`variants.py`): the base OBJ with the light's sides halved, the same power, the base MTL |
| `bad/` | | | | | | hand-written bad inputs for the loader tests, see `bad/README.md` |

## Conventions (shared by all scenes)

- Metres. The rooms (`cornell_box`, `desk_chair`, `books`) are **+y up**; the small analytic and degenerate
  scenes are **+z up**. The JSON camera's `up` says which.
- OBJ: `v x y z`, `f i j k ...` (1-based, no normals or texture coordinates), one `o` per object, `usemtl`
  before the faces, `mtllib` relative to the OBJ. Vertices are shared (indexed) and welded by exact
  position across the whole file. Faces are planar and convex, counter-clockwise seen from their front
  (normal) side; lights emit to their front side only and a receiver receives on its front side only.
  Closed boxes have outward normals; room faces point inward; lights face into the room.
- Coordinates are exact terminating decimals computed with rational arithmetic: every face is exactly
  planar in decimal (rotated objects use angles with terminating-decimal sine and cosine, e.g. 0.28/0.96).
- Faces lying on the floor (bottoms of legs and of objects standing on the floor) are omitted; faces of
  objects touching each other elsewhere are kept (touching, coplanar, opposite-facing contact faces).
  Objects resting on the floor touch it exactly (y = 0 or z = 0). The one deliberate exception is
  `degenerate_contact`'s `box_closed`, which keeps its bottom face to test that case.
- MTL: only `newmtl`, `Kd r g b` (each in [0,1)) and `Ke r g b` (emitted radiosity, W/m²; Ke > 0 makes the
  face a light source). Lights have Kd 0 and lie 1–5 mm below the ceiling, never coplanar with another
  polygon.
- JSON: exactly the keys `description`, `obj` (relative to the JSON's folder), `cameras` (`name`,
  `position`, `look_at`, `up`, `fov_y_deg`, `width`, `height`), `exposure` (stops: radiance × 2^exposure
  before sRGB and clamping), `solver` (`bf_eps`, `min_area`, `rays`, `max_iterations`, `tolerance`). The
  solver numbers are provisional (see each README for how they were guessed).
"""


def main():
    scenes = [cornell(), desk_chair(), books(), occluder(), parallel_squares(), perpendicular_squares(),
              degenerate_contact(), degenerate_parallel(), degenerate_coplanar()]
    rows = []
    for s, (desc, exposure) in zip(scenes, SUMMARY):
        p, e, v = s.counts()
        print("%-22s %4d polygons %4d edges %4d vertices" % (s.name, p, e, v))
        ls = []
        for _, f, ke in s.lights():
            n = newell(f)
            ls.append("%s, (%s)" % (fnum(math.sqrt(float(dot(n, n))) / 2, 5), ", ".join(num(k) for k in ke)))
        rows.append("| [`%s`](%s/README.md) | +%s | %d | %d | %s | %s | %s |" % (
            s.name, s.name, s.up, p, e, "; ".join(ls), exposure, desc))
    write_text(os.path.join(HERE, "README.md"), INDEX % {"rows": "\n".join(rows)})


if __name__ == "__main__":
    main()
