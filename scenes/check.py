#!/usr/bin/env python3
"""Independent checker for the shipped scenes (standard library only): python3 scenes/check.py

For every scenes/<name>/<name>.json: parses JSON (exact keys), OBJ and MTL like the loader spec says and checks
  - finite coordinates, faces of >= 3 distinct indices and distinct positions, non-zero area,
  - planarity (max distance to the Newell plane <= 1e-6 * face diameter; also exact in rationals),
  - convexity, Kd in [0,1), Ke >= 0, at least one light,
  - orientation: faces of a solid object point away from its centroid; single-face objects (room faces,
    lights, receivers) point toward the centroid of the rest of the scene; lights do not lie in the plane
    of any other polygon,
  - no two solid objects interpenetrate (exact separating-axis test; touching is allowed), objects lie
    inside the room,
  - polygon / distinct-edge / vertex counts (vertices welded by exact position) against the README,
  - the analytic test values of ARCHITECTURE.md section 7 by independent numerical integration,
and for scenes/bad/: every bad input fails with the expected kind of error at the expected line.
Also checks that generate.py reproduces the committed files byte for byte.
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import shutil
from fractions import Fraction as Fr

HERE = os.path.dirname(os.path.abspath(__file__))
PLANAR_TOL = 1e-6


class InputError(Exception):
    def __init__(self, kind, path, line, msg):
        super().__init__("%s:%s: %s: %s" % (os.path.basename(path), line, kind, msg))
        self.kind, self.path, self.line = kind, path, line


# ------------------------------------------------------------------------------------------------ parsing


def parse_mtl(path):
    mats, cur = {}, None
    with open(path, encoding="utf-8") as f:
        for ln, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            tok = line.split()
            if tok[0] == "newmtl":
                cur = tok[1]
                mats[cur] = {"Kd": (0.0, 0.0, 0.0), "Ke": (0.0, 0.0, 0.0), "line": ln}
            elif tok[0] in ("Kd", "Ke"):
                vals = tuple(float(t) for t in tok[1:4])
                if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
                    raise InputError("bad_number", path, ln, line)
                if tok[0] == "Kd" and not all(0 <= v < 1 for v in vals):
                    raise InputError("bad_kd", path, ln, "Kd must be in [0,1): %s" % line)
                if tok[0] == "Ke" and not all(v >= 0 for v in vals):
                    raise InputError("bad_ke", path, ln, line)
                mats[cur][tok[0]] = vals
            else:
                raise InputError("unknown_statement", path, ln, line)
    return mats


def parse_obj(path):
    verts, vline, vexact = [], [], []
    objects = []          # [name, [(material, [indices], line)]]
    mats, cur_mat = {}, None
    cur = None
    with open(path, encoding="utf-8") as f:
        for ln, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            tok = line.split()
            if tok[0] == "v":
                vals = [float(t) for t in tok[1:4]]
                if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
                    raise InputError("non_finite", path, ln, line)
                verts.append(tuple(vals))
                vexact.append(tuple(Fr(t) for t in tok[1:4]))
                vline.append(ln)
            elif tok[0] == "f":
                idx = [int(t.split("/")[0]) for t in tok[1:]]
                for i in idx:
                    if not 1 <= i <= len(verts):
                        raise InputError("bad_index", path, ln, line)
                if cur is None:
                    cur = ["default", []]
                    objects.append(cur)
                if cur_mat is None:
                    raise InputError("no_material", path, ln, line)
                cur[1].append((cur_mat, [i - 1 for i in idx], ln))
            elif tok[0] in ("o", "g"):
                cur = [tok[1], []]
                objects.append(cur)
            elif tok[0] == "mtllib":
                mats.update(parse_mtl(os.path.join(os.path.dirname(path), tok[1])))
            elif tok[0] == "usemtl":
                if tok[1] not in mats:
                    raise InputError("unknown_material", path, ln, line)
                cur_mat = tok[1]
            else:
                raise InputError("unknown_statement", path, ln, line)
    # face validation
    for name, faces in objects:
        for mat, idx, ln in faces:
            if len(idx) < 3:
                raise InputError("too_few_vertices", path, ln, "")
            if len(set(idx)) != len(idx) or len(set(verts[i] for i in idx)) != len(idx):
                raise InputError("repeated_vertex", path, ln, "")
            pts = [verts[i] for i in idx]
            n = newell(pts)
            diam = max(dist(a, b) for a in pts for b in pts)
            area = norm(n) / 2
            if area <= 1e-12 * diam * diam:
                raise InputError("zero_area", path, ln, "area %g" % area)
            u = scale(n, 1 / norm(n))
            c = centroid(pts)
            dev = max(abs(dot(u, sub(p, c))) for p in pts)
            if dev > PLANAR_TOL * diam:
                raise InputError("non_planar", path, ln, "deviation %g (diameter %g)" % (dev, diam))
    return {"verts": verts, "exact": vexact, "objects": objects, "mats": mats}


TOP_KEYS = {"description", "obj", "cameras", "exposure", "solver"}
CAM_KEYS = {"name", "position", "look_at", "up", "fov_y_deg", "width", "height"}
OPTIONAL_SOLVER_KEYS = {"src_eps"}  # the solver defaults it (scale-free)
SOLVER_KEYS = {"bf_eps", "min_area", "rays", "max_iterations", "tolerance"}


def key_line(text, key):
    for ln, line in enumerate(text.split("\n"), 1):
        if re.search(r'"%s"\s*:' % re.escape(key), line):
            return ln
    return 0


def parse_json(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError("json_syntax", path, e.lineno, e.msg)
    for k in doc:
        if k not in TOP_KEYS:
            raise InputError("unknown_key", path, key_line(text, k), k)
    for k in TOP_KEYS:
        if k not in doc:
            raise InputError("missing_key", path, 0, k)
    for cam in doc["cameras"]:
        for k in cam:
            if k not in CAM_KEYS:
                raise InputError("unknown_key", path, key_line(text, k), k)
        assert set(cam) == CAM_KEYS, cam
    for k in doc["solver"]:
        if k not in SOLVER_KEYS and k not in OPTIONAL_SOLVER_KEYS:
            raise InputError("unknown_key", path, key_line(text, k), k)
    assert set(doc["solver"]) - OPTIONAL_SOLVER_KEYS == SOLVER_KEYS
    obj = os.path.join(os.path.dirname(path), doc["obj"])
    if not os.path.exists(obj):
        raise InputError("missing_obj", path, key_line(text, "obj"), obj)
    return doc, obj


# ------------------------------------------------------------------------------------------------ math


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(float(dot(a, a)))


def dist(a, b):
    return norm(sub(a, b))


def centroid(pts):
    return scale(tuple(sum(p[i] for p in pts) for i in range(3)), 1 / len(pts))


def newell(pts):
    n = (0, 0, 0)
    for i in range(len(pts)):
        n = add(n, cross(pts[i], pts[(i + 1) % len(pts)]))
    return n


def point_polygon_ff(p, n, poly):
    total = 0.0
    for i in range(len(poly)):
        a, b = sub(poly[i], p), sub(poly[(i + 1) % len(poly)], p)
        cr = cross(a, b)
        lc = norm(cr)
        if lc == 0:
            continue
        total += math.atan2(lc, dot(a, b)) * dot(n, cr) / lc
    return abs(total) / (2 * math.pi)


def gauss_legendre(n):
    xs, ws = [], []
    for i in range(1, n + 1):
        x = math.cos(math.pi * (i - 0.25) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, x
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
            dp = n * (x * p1 - p0) / (x * x - 1)
            dx = p1 / dp
            x -= dx
            if abs(dx) < 1e-15:
                break
        xs.append(x)
        ws.append(2 / ((1 - x * x) * dp * dp))
    return xs, ws


def area_avg_ff(recv_point, normal, poly, n=48, grade=1):
    """Average over the unit square (u,v) in [0,1]^2 of F(recv_point(u,v) -> poly); graded Gauss rule
    (u = t^grade) to cope with a singular kernel at u = 0."""
    xs, ws = gauss_legendre(n)
    tot = 0.0
    for xi, wi in zip(xs, ws):
        t = (xi + 1) / 2
        u, wu = t ** grade, grade * t ** (grade - 1) * wi / 2
        for xj, wj in zip(xs, ws):
            v = (xj + 1) / 2
            tot += wu * wj / 2 * point_polygon_ff(recv_point(u, v), normal, poly)
    return tot


# ------------------------------------------------------------------------------------------------ geometry checks


def sat_overlap(A, B):
    """Exact separating-axis test between two convex sets given as (points, axes). Returns True when the
    interiors overlap (no axis separates them, touching counts as separated)."""
    for ax in A[1] + B[1]:
        if ax == (0, 0, 0):
            continue
        pa = [dot(ax, p) for p in A[0]]
        pb = [dot(ax, p) for p in B[0]]
        if min(max(pa), max(pb)) - max(min(pa), min(pb)) <= 0:
            return False
    return True


def convex_set(faces_exact):
    pts = sorted({p for f in faces_exact for p in f})
    normals, edges = [], []
    for f in faces_exact:
        n = newell(f)
        normals.append(n)
        for i in range(len(f)):
            e = sub(f[(i + 1) % len(f)], f[i])
            edges.append(e)
            if len(faces_exact) == 1:
                normals.append(cross(e, n))  # side planes of a flat polygon
    return pts, normals, edges


def sat_sets(A, B):
    axes = list(A[1]) + list(B[1])
    ea = dedupe_dirs(A[2])
    eb = dedupe_dirs(B[2])
    for a in ea:
        for b in eb:
            axes.append(cross(a, b))
    return sat_overlap((A[0], axes), (B[0], []))


def dedupe_dirs(es):
    out = []
    for e in es:
        if not any(cross(e, o) == (0, 0, 0) for o in out):
            out.append(e)
    return out


def check_scene(json_path, problems):
    doc, obj_path = parse_json(json_path)
    name = os.path.splitext(os.path.basename(json_path))[0]
    o = parse_obj(obj_path)
    verts, exact = o["verts"], o["exact"]
    mats = o["mats"]

    def err(msg):
        problems.append("%s: %s" % (name, msg))

    # counts, convexity, exact planarity
    polys, edges, positions = 0, set(), set()
    lights = []
    for oname, faces in o["objects"]:
        for mat, idx, ln in faces:
            polys += 1
            pe = [exact[i] for i in idx]
            for i in range(len(pe)):
                positions.add(pe[i])
                edges.add(frozenset((pe[i], pe[(i + 1) % len(pe)])))
            n = newell(pe)
            for i in range(len(pe)):
                a, b, c = pe[i - 1], pe[i], pe[(i + 1) % len(pe)]
                if dot(cross(sub(b, a), sub(c, b)), n) <= 0:
                    err("face at line %d is not strictly convex" % ln)
            if any(dot(n, sub(p, pe[0])) != 0 for p in pe):
                err("face at line %d is not exactly planar in decimal" % ln)
            if max(mats[mat]["Ke"]) > 0:
                lights.append((oname, pe, ln))
    if not lights:
        err("no light")

    # orientation
    all_pts = [exact[i] for _, fs in o["objects"] for _, idx, _ in fs for i in idx]
    solids, flats = [], []
    for oname, faces in o["objects"]:
        fe = [[exact[i] for i in idx] for _, idx, _ in faces]
        ns = [newell(f) for f in fe]
        coplanar = all(cross(ns[0], n) == (0, 0, 0) and dot(ns[0], sub(f[0], fe[0][0])) == 0
                       for n, f in zip(ns, fe))
        if len(faces) >= 4 and not coplanar:
            c = centroid(sorted({p for f in fe for p in f}))
            for (m, idx, ln), f, n in zip(faces, fe, ns):
                if dot(n, sub(centroid(f), c)) <= 0:
                    err("object %s: face at line %d points into the object" % (oname, ln))
            solids.append((oname, convex_set(fe), fe))
        else:
            pass  # flat (possibly folded, e.g. the two triangles of the Cornell red wall)
            own = {p for f in fe for p in f}
            rest = [p for p in all_pts if p not in own]
            c = centroid(rest)
            is_light = any(max(mats[m]["Ke"]) > 0 for m, _, _ in faces)
            is_room = oname in ("floor", "ceiling") or "wall" in oname
            light_pts = [p for _, lf, _ in lights for p in lf]
            for (m, idx, ln), f, n in zip(faces, fe, ns):
                # lights and room faces face the rest of the scene; every other single polygon (receiver,
                # one-sided occluder) faces at least part of a light
                if (is_light or is_room) and dot(n, sub(c, centroid(f))) <= 0:
                    err("object %s: face at line %d faces away from the rest of the scene" % (oname, ln))
                if not is_light and not any(dot(n, sub(p, f[0])) > 0 for p in light_pts):
                    err("object %s: face at line %d cannot see any light" % (oname, ln))
            flats.append((oname, convex_set(fe) if len(fe) == 1 else None, fe))
    # lights not coplanar with any other polygon
    for lname, lf, lln in lights:
        ln_ = newell(lf)
        for oname, faces in o["objects"]:
            for m, idx, ln in faces:
                if ln == lln:
                    continue
                f = [exact[i] for i in idx]
                if all(dot(ln_, sub(p, lf[0])) == 0 for p in f):
                    err("light (line %d) is coplanar with the face at line %d" % (lln, ln))
    # interpenetration
    items = solids + [fl for fl in flats if fl[1] is not None]
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            if sat_sets(items[i][1], items[j][1]):
                err("objects %s and %s interpenetrate" % (items[i][0], items[j][0]))
    # everything that is not a room face lies on the front side of every room face
    room = [(n, fs) for n, _, fs in flats if n in ("floor", "ceiling") or "wall" in n]
    if any(n == "ceiling" for n, _ in room):
        inner = [p for n, _, fs in solids + flats if not any(n == r for r, _ in room) for f in fs for p in f]
        for n, fs in room:
            for f in fs:
                nn = newell(f)
                if any(dot(nn, sub(p, f[0])) < 0 for p in inner):
                    err("something lies behind room face %s" % n)
    return {"name": name, "polys": polys, "edges": len(edges), "verts": len(positions), "lights": lights,
            "doc": doc, "obj": o, "solids": len(solids)}


# ------------------------------------------------------------------------------------------------ bad inputs

BAD = [  # file, kind, file that must be named, line
    ("nonplanar.obj", "non_planar", "nonplanar.obj", 19),
    ("zero_area.obj", "zero_area", "zero_area.obj", 18),
    ("repeated_vertex.obj", "repeated_vertex", "repeated_vertex.obj", 18),
    ("nan_coordinate.obj", "non_finite", "nan_coordinate.obj", 16),
    ("inf_coordinate.obj", "non_finite", "inf_coordinate.obj", 15),
    ("bad_kd.obj", "bad_kd", "bad_kd.mtl", 10),
    ("unknown_key.json", "unknown_key", "unknown_key.json", 8),
    ("bad_json.json", "json_syntax", "bad_json.json", 7),
    ("missing_obj.json", "missing_obj", "missing_obj.json", 3),
]


def check_bad(problems):
    d = os.path.join(HERE, "bad")
    for fname, kind, named, line in BAD:
        path = os.path.join(d, fname)
        try:
            if fname.endswith(".json"):
                doc, obj = parse_json(path)
                parse_obj(obj)
            else:
                parse_obj(path)
            problems.append("bad/%s: accepted" % fname)
        except InputError as e:
            ok = e.kind == kind and os.path.basename(e.path) == named and e.line == line
            print("  bad/%-20s -> %s %s" % (fname, "ok  " if ok else "FAIL", e))
            if not ok:
                problems.append("bad/%s: got %s at %s:%s, want %s at %s:%d" % (
                    fname, e.kind, os.path.basename(e.path), e.line, kind, named, line))
        # the README must name the same line
    readme = open(os.path.join(d, "README.md"), encoding="utf-8").read()
    for fname, kind, named, line in BAD:
        m = re.search(r"^\|\s*`%s`\s*\|\s*`%s`\s*\|\s*(\d+)\s*\|" % (re.escape(fname), re.escape(named)), readme,
                      re.M)
        if not m or int(m.group(1)) != line:
            problems.append("bad/README.md: row for %s does not say %s line %d" % (fname, named, line))


# ------------------------------------------------------------------------------------------------ analytic values


def check_analytic(results, problems):
    def close(label, got, want, tol=5e-7):
        ok = abs(got - want) <= tol
        print("  %-58s %.6f (want %.6f) %s" % (label, got, want, "ok" if ok else "FAIL"))
        if not ok:
            problems.append("%s: %.7f != %.6f" % (label, got, want))

    # occluder: visible source = source minus the occluder's central projection from the point.
    src = [(-1, -1, 2), (1, -1, 2), (1, 1, 2), (-1, 1, 2)]

    def occluded_ff(px, py):
        p = (px, py, 0.0)
        full = point_polygon_ff(p, (0, 0, 1), src)
        # project occluder corners from p onto z = 2 (t = 2), clip to the source square
        xs = [px + 2 * (x - px) for x in (-0.25, 0.25)]
        ys = [py + 2 * (y - py) for y in (-0.25, 0.25)]
        x0, x1 = max(min(xs), -1), min(max(xs), 1)
        y0, y1 = max(min(ys), -1), min(max(ys), 1)
        if x0 >= x1 or y0 >= y1:
            return full
        shadow = [(x0, y0, 2), (x1, y0, 2), (x1, y1, 2), (x0, y1, 2)]
        return full - point_polygon_ff(p, (0, 0, 1), shadow)

    close("occluder: F(origin -> visible source)", occluded_ff(0.0, 0.0), 0.165979)
    close("occluder: F((0.6,0.3,0) -> visible source)", occluded_ff(0.6, 0.3), 0.175585)
    close("parallel_squares: F12 (Howell C-11)",
          area_avg_ff(lambda u, v: (u, v, 0.0), (0, 0, 1), [(0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1)], 24),
          0.199825)
    close("perpendicular_squares: F (Howell C-14, 1,1,1)",
          area_avg_ff(lambda u, v: (u, v, 0.0), (0, 0, 1), [(0, 0, 0), (0, 1, 0), (0, 1, 1), (0, 0, 1)], 48,
                      grade=3), 0.200044, 2e-6)
    # the scene files hold exactly those squares
    occ = results["occluder"]["obj"]
    got = sorted(tuple(map(float, p)) for p in occ["exact"])
    want = sorted([(x, y, 2.0) for x in (-1, 1) for y in (-1, 1)] + [(x, y, 1.0) for x in (-.25, .25)
                  for y in (-.25, .25)] + [(x, y, 0.0) for x in (-3, 3) for y in (-3, 3)])
    if got != want:
        problems.append("occluder: vertices differ from the oracle configuration")


# ------------------------------------------------------------------------------------------------ main


def check_regeneration(problems):
    tmp = tempfile.mkdtemp()
    try:
        shutil.copy(os.path.join(HERE, "generate.py"), tmp)
        subprocess.run([sys.executable, os.path.join(tmp, "generate.py")], check=True, stdout=subprocess.DEVNULL)
        n = 0
        for root, dirs, files in os.walk(tmp):
            dirs[:] = [d for d in dirs if d != "__pycache__"]
            for fn in files:
                rel = os.path.relpath(os.path.join(root, fn), tmp)
                if rel == "generate.py":
                    continue
                n += 1
                a = open(os.path.join(tmp, rel), "rb").read()
                bp = os.path.join(HERE, rel)
                b = open(bp, "rb").read() if os.path.exists(bp) else None
                if a != b:
                    problems.append("generate.py output differs from committed %s" % rel)
        print("regeneration: %d files compared" % n)
    finally:
        shutil.rmtree(tmp)


# Scenes not made by generate.py: models written like a modelling tool's export, on purpose outside these
# conventions (an outward-facing room, lights and materials from the scene file only); their own tests
# check them (tests/cli/reading_room_scene.sh).
REAL_WORLD_STYLE = {"reading_room"}
# The sensitivity variants written by variants.py (issue 14): the base scene's OBJ (or that OBJ with a
# smaller light) and scene-file overrides, which the loader's own tests cover (ShippedScenes.LoadCleanly)
VARIANT_SUFFIXES = ("_dark", "_small_light")


def main():
    problems = []
    results = {}
    for d in sorted(os.listdir(HERE)):
        jp = os.path.join(HERE, d, d + ".json")
        if not os.path.exists(jp) or d in REAL_WORLD_STYLE or d.endswith(VARIANT_SUFFIXES):
            continue
        r = check_scene(jp, problems)
        results[d] = r
        readme = open(os.path.join(HERE, d, "README.md"), encoding="utf-8").read()
        m = re.search(r"\| (\d+) \| (\d+) \| (\d+) \| \d+ \| \d+ \|", readme)
        if not m or (int(m.group(1)), int(m.group(2)), int(m.group(3))) != (r["polys"], r["edges"], r["verts"]):
            problems.append("%s: README counts do not match" % d)
        la = sum(norm(newell([tuple(map(float, p)) for p in f])) / 2 for _, f, _ in r["lights"])
        print("%-22s %4d polygons %4d edges %4d vertices  %2d solids  light area %.5f m^2  exposure %s" % (
            d, r["polys"], r["edges"], r["verts"], r["solids"], la, r["doc"]["exposure"]))
    print("bad inputs:")
    check_bad(problems)
    print("analytic values:")
    check_analytic(results, problems)
    check_regeneration(problems)
    if problems:
        print("\nPROBLEMS:")
        for p in problems:
            print("  " + p)
        sys.exit(1)
    print("\nall checks passed")


if __name__ == "__main__":
    main()
