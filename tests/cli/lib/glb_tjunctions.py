#!/usr/bin/env python3
"""Counts T-junctions of a GLB's triangle mesh: vertices lying inside an edge of a triangle they are not a
vertex of (where a rasteriser leaves a crack between neighbouring triangles). Only edges used by one
triangle can hold one (an edge shared by two triangles has both triangles' ends). Prints the count and,
with --max N, exits 1 when there are more than N.
Usage: glb_tjunctions.py FILE.glb [--max N]"""
import json, math, struct, sys
from collections import defaultdict


def read_glb(path):
    glb = open(path, 'rb').read()
    jlen = struct.unpack_from('<I', glb, 12)[0]
    g = json.loads(glb[20:20 + jlen])
    binary = glb[28 + jlen:]
    prim = g['meshes'][0]['primitives'][0]

    def acc(i):
        a = g['accessors'][i]
        v = g['bufferViews'][a['bufferView']]
        comps = {'SCALAR': 1, 'VEC3': 3}[a['type']]
        fmt = {5126: 'f', 5125: 'I'}[a['componentType']]
        flat = struct.unpack_from('<%d%s' % (a['count'] * comps, fmt), binary, v.get('byteOffset', 0))
        return [flat[k:k + comps] for k in range(0, len(flat), comps)]

    return acc(prim['attributes']['POSITION']), [t[0] for t in acc(prim['indices'])]


def main():
    pos, idx = read_glb(sys.argv[1])
    limit = int(sys.argv[sys.argv.index('--max') + 1]) if '--max' in sys.argv else None
    tris = [idx[k:k + 3] for k in range(0, len(idx), 3)]
    uses = defaultdict(int)
    for t in tris:
        for k in range(3):
            uses[tuple(sorted((t[k], t[(k + 1) % 3])))] += 1
    lo = [min(p[k] for p in pos) for k in range(3)]
    hi = [max(p[k] for p in pos) for k in range(3)]
    diag = math.dist(lo, hi)
    cell = diag / 200
    grid = defaultdict(list)
    for i, p in enumerate(pos):
        grid[tuple(int((p[k] - lo[k]) / cell) for k in range(3))].append(i)
    found = 0
    for (a, b), n in uses.items():
        if n != 1:
            continue
        pa, pb = pos[a], pos[b]
        d = [pb[k] - pa[k] for k in range(3)]
        length2 = sum(x * x for x in d)
        if length2 == 0:
            continue
        c0 = [int((min(pa[k], pb[k]) - lo[k]) / cell) for k in range(3)]
        c1 = [int((max(pa[k], pb[k]) - lo[k]) / cell) for k in range(3)]
        for cx in range(c0[0], c1[0] + 1):
            for cy in range(c0[1], c1[1] + 1):
                for cz in range(c0[2], c1[2] + 1):
                    for i in grid.get((cx, cy, cz), ()):
                        if i in (a, b):
                            continue
                        p = pos[i]
                        t = sum((p[k] - pa[k]) * d[k] for k in range(3)) / length2
                        if not 1e-6 < t < 1 - 1e-6:
                            continue
                        off = math.dist(p, [pa[k] + t * d[k] for k in range(3)])
                        if off <= 1e-6 * diag and p != pa and p != pb:
                            found += 1
    print('%s: %d vertices, %d triangles, %d T-junctions' % (sys.argv[1], len(pos), len(tris), found))
    return 1 if limit is not None and found > limit else 0


if __name__ == '__main__':
    sys.exit(main())
