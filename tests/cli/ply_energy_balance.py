#!/usr/bin/env python3
"""Independent check of solution.ply: solves the closed box with `penumbra solve`, reads the PLY back
with this small reader (standard library only), and checks the energy balance of a closed enclosure of
uniform reflectance rho: sum over faces of A * B = Phi_e / (1 - rho), within 3 %.
Usage: ply_energy_balance.py PENUMBRA SOURCE_DIR"""
import json, math, os, struct, subprocess, sys, tempfile

TYPES = {'float': 'f', 'uchar': 'B', 'int': 'i', 'uint': 'I', 'double': 'd', 'char': 'b', 'short': 'h',
         'ushort': 'H', 'float32': 'f', 'uint8': 'B', 'int32': 'i'}


def read_ply(path):
    data = open(path, 'rb').read()
    end = data.index(b'end_header\n') + len(b'end_header\n')
    header = data[:end].decode('ascii').splitlines()
    assert header[0] == 'ply' and header[1] == 'format binary_little_endian 1.0', header[:2]
    elements = []
    for line in header:
        t = line.split()
        if t[0] == 'element':
            elements.append({'name': t[1], 'count': int(t[2]), 'props': []})
        elif t[0] == 'property':
            elements[-1]['props'].append(t[1:])
    pos, out = end, {}
    for el in elements:
        rows = []
        for _ in range(el['count']):
            row = {}
            for prop in el['props']:
                if prop[0] == 'list':
                    (n,) = struct.unpack_from('<' + TYPES[prop[1]], data, pos)
                    pos += struct.calcsize(TYPES[prop[1]])
                    fmt = '<%d%s' % (n, TYPES[prop[2]])
                    row[prop[3]] = struct.unpack_from(fmt, data, pos)
                    pos += struct.calcsize(fmt)
                else:
                    fmt = '<' + TYPES[prop[0]]
                    (row[prop[1]],) = struct.unpack_from(fmt, data, pos)
                    pos += struct.calcsize(fmt)
            rows.append(row)
        out[el['name']] = rows
    assert pos == len(data), 'trailing bytes in PLY'
    return out


def polygon_area(pts):
    nx = ny = nz = 0.0
    for i in range(len(pts)):
        (x0, y0, z0), (x1, y1, z1) = pts[i], pts[(i + 1) % len(pts)]
        nx += (y0 - y1) * (z0 + z1)
        ny += (z0 - z1) * (x0 + x1)
        nz += (x0 - x1) * (y0 + y1)
    return 0.5 * math.sqrt(nx * nx + ny * ny + nz * nz)


def main():
    penumbra, src = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as out:
        scene = os.path.join(src, 'tests/data/closed_box/closed_box.json')
        subprocess.run([penumbra, 'solve', scene, '--out', out], check=True, stderr=subprocess.DEVNULL)
        ply = read_ply(os.path.join(out, 'solution.ply'))
        stats = json.load(open(os.path.join(out, 'stats.json')))
    verts = ply['vertex']
    assert all(k in verts[0] for k in ('x', 'y', 'z', 'radiosity_r', 'radiosity_g', 'radiosity_b', 'red', 'green', 'blue'))
    total = [0.0, 0.0, 0.0]
    area = 0.0
    for f in ply['face']:
        a = polygon_area([(verts[i]['x'], verts[i]['y'], verts[i]['z']) for i in f['vertex_indices']])
        area += a
        for c, ch in enumerate('rgb'):
            total[c] += a * f['radiosity_' + ch]
    rho, emitted = 0.5, 9.0 / 9.0
    expected = emitted / (1 - rho)
    print('faces %d, area %.6f (expected 6), sum A B = %s, expected %.6f' % (len(ply['face']), area, total, expected))
    ok = abs(area - 6) < 1e-5  # float coordinates
    ok = ok and all(abs(t - expected) <= 0.03 * expected for t in total)
    # The PLY agrees with stats.json's total power (float rounding of coordinates and values).
    ok = ok and all(abs(t - s) <= 1e-5 * s for t, s in zip(total, stats['total_power']))
    print('energy balance ' + ('holds' if ok else 'FAILS'))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
