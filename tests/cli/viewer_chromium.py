#!/usr/bin/env python3
"""`penumbra view` in headless Chromium: solve the Cornell box, write the viewer, open index.html from its
file:// URL as a user would (no server, no flag allowing file access: three.js and the solution are in
the page), take a screenshot from the scene's camera (?ui=0 hides the controls) and compare it with
solve's image.png:

- brightness: the ratio of the mean linear luminance of the two pictures, within 5 %;
- framing: the edges of the two pictures (8-bit luma gradient above 24) coincide: at least 85 % of each
  picture's edge pixels have an edge of the other within 2 pixels (measured at 256 x 256: 98.0 % and
  100 %; at 512 x 512 the same screenshot shifted by 3 pixels gave 74 %, by 10 pixels 49 %, zoomed by 5 %
  18 %). Mean luminance ratio measured 0.995.

Walk: the screenshot after walking 0.3 m forward (?walk=0.3) against image.png of a solve of the same
scene from the camera moved 0.3 m forward, by the same measures (measured: 0.999, 98.7 %, 99.9 %).

Skips (exit 77) only when Chromium is absent (scripts/install-deps.sh installs chromium-headless-shell);
three.js must be in build/npm (scripts/install-npm-tools.sh, which make test runs)."""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib


def read_png(path):
    """8-bit RGB or RGBA, non-interlaced PNG → (width, height, list of (r, g, b) rows)."""
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', path + ': not a PNG'
    pos, idat, w = 8, b'', 0
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, colour, _, _, interlace = struct.unpack('>IIBBBBB', body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, (path, depth, colour, interlace)
            bpp = 3 if colour == 2 else 4
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def linear(q):
    s = q / 255
    return s / 12.92 if s <= 0.04045 else ((s + 0.055) / 1.055) ** 2.4


LIN = [linear(q) for q in range(256)]


def mean_luminance(rows):
    total = sum(0.2126 * LIN[r] + 0.7152 * LIN[g] + 0.0722 * LIN[b] for row in rows for r, g, b in row)
    return total / (len(rows) * len(rows[0]))


def edges(w, h, rows, threshold=24):
    luma = [[0.299 * r + 0.587 * g + 0.114 * b for r, g, b in row] for row in rows]
    out = set()
    for y in range(1, h - 1):
        for x in range(1, w - 1):
            gx = luma[y][x + 1] - luma[y][x - 1]
            gy = luma[y + 1][x] - luma[y - 1][x]
            if gx * gx + gy * gy > 4 * threshold * threshold:
                out.add((x, y))
    return out


def covered(a, b, radius=2):
    """Fraction of the pixels of a with a pixel of b within `radius` (Chebyshev)."""
    if not a:
        return 0.0
    hit = sum(1 for x, y in a if any((x + dx, y + dy) in b for dx in range(-radius, radius + 1)
                                     for dy in range(-radius, radius + 1)))
    return hit / len(a)


def main():
    penumbra, src = sys.argv[1], sys.argv[2]
    chromium = shutil.which('chromium-headless-shell') or shutil.which('chromium')
    if not chromium:
        print('SKIP: Chromium not found (scripts/install-deps.sh installs chromium-headless-shell)')
        return 77
    if not os.path.isfile(os.path.join(src, 'build/npm/node_modules/three/build/three.module.js')):
        print('FAIL: three.js is not in build/npm: run scripts/install-npm-tools.sh (make test does)')
        return 1
    work = tempfile.mkdtemp(prefix='penumbra_viewer_')
    try:
        # The Cornell box at 256 x 256, and the same seen 0.3 m further forward (its camera looks along +z,
        # horizontally), solved side by side
        base = json.load(open(os.path.join(src, 'scenes/cornell_box/cornell_box.json')))
        base['obj'] = os.path.join(src, 'scenes/cornell_box', base['obj'])
        base['cameras'][0].update(width=256, height=256)
        walked = json.loads(json.dumps(base))
        for key in ('position', 'look_at'):
            walked['cameras'][0][key][2] += 0.3
        solves = []
        for name, scene in (('cornell', base), ('walked', walked)):
            open(os.path.join(work, name + '.json'), 'w').write(json.dumps(scene))
            solves.append(subprocess.Popen([penumbra, 'solve', os.path.join(work, name + '.json'), '--samples', '1',
                                            '--out', os.path.join(work, name)], stderr=subprocess.DEVNULL))
        assert all(p.wait() == 0 for p in solves), 'solve failed'
        out = os.path.join(work, 'cornell')
        subprocess.run([penumbra, 'view', out], check=True, stderr=subprocess.DEVNULL)
        assert sorted(os.listdir(os.path.join(out, 'viewer'))) == ['index.html', 'three.js-LICENSE']
        html = open(os.path.join(out, 'viewer/index.html')).read()
        assert 'http://' not in html and 'https://' not in html and 'src=' not in html, 'the page loads something'
        # Both screenshots at once, from the file:// URL
        cases = (('camera', '?ui=0', os.path.join(out, 'image.png')),
                 ('walk 0.3 m', '?ui=0&walk=0.3', os.path.join(work, 'walked', 'image.png')))
        t = time.time()
        shots = []
        for k, (what, query, image) in enumerate(cases):
            shot = os.path.join(work, f'shot{k}.png')
            shots.append((shot, subprocess.Popen(
                [chromium, '--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
                 '--hide-scrollbars', '--window-size=256,256', '--virtual-time-budget=15000', f'--screenshot={shot}',
                 'file://' + os.path.join(out, 'viewer/index.html') + query],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)))
        assert all(p.wait(timeout=60) == 0 for _, p in shots), 'chromium failed'
        seconds = time.time() - t
        ok = True
        for (what, query, image), (shot, _) in zip(cases, shots):
            w, h, ref = read_png(image)
            sw, sh, got = read_png(shot)
            assert (sw, sh) == (w, h), f'screenshot {sw}x{sh}, image {w}x{h}'
            ratio = mean_luminance(got) / mean_luminance(ref)
            e_ref, e_got = edges(w, h, ref), edges(w, h, got)
            ref_in_got, got_in_ref = covered(e_ref, e_got), covered(e_got, e_ref)
            print(f'viewer ({what}) against image.png: mean luminance ratio {ratio:.4f}, edges of image.png found in '
                  f'the screenshot {100 * ref_in_got:.1f} %, of the screenshot in image.png {100 * got_in_ref:.1f} % '
                  f'({len(e_ref)} / {len(e_got)} edge pixels)')
            if not (abs(ratio - 1) <= 0.05 and ref_in_got >= 0.85 and got_in_ref >= 0.85):
                kept = os.path.join(tempfile.gettempdir(), f'penumbra_viewer_failed_{what[:4]}.png')
                shutil.copy(shot, kept)
                print(f'FAIL: the screenshot ({what}) does not match image.png (kept as {kept})')
                ok = False
        print(f'Chromium: {seconds:.1f} s for both screenshots')
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == '__main__':
    sys.exit(main())
