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

The controls, each through its own event handler, each screenshot against image.png of a solve from the
camera it should give: walk 0.3 m forward (?walk=0.3; measured 0.999, 98.3 %, 100 %), the exposure slider
one stop up (?exposure=E: an input event on the slider; 0.994, 97.6 %, 99.4 %), an orbit drag of 16 pixels
(?drag=16,0: pointer events into OrbitControls, which turn the camera by 2 pi 16 / 256 about its target,
past the red wall's plane, so that wall is seen from behind: black and opaque in both; before the viewer
drew back faces three.js culled it and the test failed there, 79 % / 73 %, ratio 1.14; now 0.995, 96.1 %,
92.0 %); the reading room, whose walls are two-sided (coincident twins; 0.995, 95.4 %, 92.2 %); the
wireframe checkbox (?wireframe=1: ten times the red pixels). Controls that the measure can fail: the
walked, brightened and dragged screenshots against the unmoved image.png must be rejected (framing
13 % / 29 %, ratio 1.89, framing 32 % / 59 %).

Skips (exit 77) only when Chromium is absent (scripts/install-deps.sh installs chromium-headless-shell);
three.js must be in build/npm (scripts/install-npm-tools.sh, which make test runs)."""
import json
import math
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
        cam = base['cameras'][0]
        walked = json.loads(json.dumps(base))
        for key in ('position', 'look_at'):
            walked['cameras'][0][key][2] += 0.3
        brighter = json.loads(json.dumps(base))
        brighter['exposure'] = base.get('exposure', 0) + 1
        # A drag of 16 pixels to the right turns the camera about its target by 2 pi 16 / 256 about +y
        # (OrbitControls: theta -= angle), 22.5 degrees: the eye moves beyond the red wall's plane and sees it
        # from behind, black in both (before the viewer drew back faces, three.js culled them and showed
        # the room through the wall: edges 79 % / 73 %, luminance ratio 1.14)
        turned = json.loads(json.dumps(base))
        a = 2 * math.pi * 16 / 256
        ox, oz = (cam['position'][0] - cam['look_at'][0], cam['position'][2] - cam['look_at'][2])
        turned['cameras'][0]['position'][0] = cam['look_at'][0] + ox * math.cos(a) - oz * math.sin(a)
        turned['cameras'][0]['position'][2] = cam['look_at'][2] + ox * math.sin(a) + oz * math.cos(a)
        # The reading room: two-sided walls (twins, coincident faces back to back) seen from inside
        room = json.load(open(os.path.join(src, 'scenes/reading_room/reading_room.json')))
        room['obj'] = os.path.join(src, 'scenes/reading_room', room['obj'])
        room['cameras'][0].update(width=256, height=192)
        room['solver']['max_iterations'] = 3
        names = ('cornell', 'walked', 'brighter', 'turned', 'room')
        for pair in ((0, 1), (2, 3), (4,)):  # two jobs at a time
            solves = []
            for k in pair:
                name, scene = names[k], (base, walked, brighter, turned, room)[k]
                open(os.path.join(work, name + '.json'), 'w').write(json.dumps(scene))
                solves.append(subprocess.Popen([penumbra, 'solve', os.path.join(work, name + '.json'), '--samples', '1',
                                                '--out', os.path.join(work, name)], stderr=subprocess.DEVNULL))
            assert all(p.wait() == 0 for p in solves), 'solve failed'
        out = os.path.join(work, 'cornell')
        subprocess.run([penumbra, 'view', out], check=True, stderr=subprocess.DEVNULL)
        subprocess.run([penumbra, 'view', os.path.join(work, 'room')], check=True, stderr=subprocess.DEVNULL)
        assert sorted(os.listdir(os.path.join(out, 'viewer'))) == ['index.html', 'three.js-LICENSE']
        html = open(os.path.join(out, 'viewer/index.html')).read()
        assert 'http://' not in html and 'https://' not in html and 'src=' not in html, 'the page loads something'
        # The screenshots, from the file:// URL, two at a time: the scene's camera; walked 0.3 m forward; the
        # exposure slider one stop up; dragged 16 pixels to the right (orbit)
        image_of = lambda name: os.path.join(work, name, 'image.png')
        cases = (('camera', '?ui=0', image_of('cornell')),
                 ('walk 0.3 m', '?ui=0&walk=0.3', image_of('walked')),
                 ('exposure +1', '?ui=0&exposure=%g' % brighter['exposure'], image_of('brighter')),
                 ('orbit drag', '?ui=0&drag=16,0', image_of('turned')),
                 ('two-sided room', '?ui=0', image_of('room')),
                 ('wireframe', '?ui=0&wireframe=1', None))
        pages = [out] * 4 + [os.path.join(work, 'room'), out]
        sizes = ['256,256'] * 4 + ['256,192', '256,256']
        t = time.time()
        shots = []
        for pair in ((0, 1), (2, 3), (4, 5)):
            running = []
            for k in pair:
                what, query, _ = cases[k]
                shot = os.path.join(work, f'shot{k}.png')
                running.append(subprocess.Popen(
                    [chromium, '--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
                     '--hide-scrollbars', f'--window-size={sizes[k]}', '--virtual-time-budget=15000', f'--screenshot={shot}',
                     'file://' + os.path.join(pages[k], 'viewer/index.html') + query],
                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
                shots.append(shot)
            assert all(p.wait(timeout=60) == 0 for p in running), 'chromium failed'
        seconds = time.time() - t

        def measure(shot, image):
            w, h, ref = read_png(image)
            sw, sh, got = read_png(shot)
            assert (sw, sh) == (w, h), f'screenshot {sw}x{sh}, image {w}x{h}'
            e_ref, e_got = edges(w, h, ref), edges(w, h, got)
            return (mean_luminance(got) / mean_luminance(ref), covered(e_ref, e_got), covered(e_got, e_ref),
                    len(e_ref), len(e_got))

        def matches(m):
            return abs(m[0] - 1) <= 0.05 and m[1] >= 0.85 and m[2] >= 0.85

        ok = True
        for (what, query, image), shot in zip(cases, shots):
            if image is None:
                continue
            m = measure(shot, image)
            print(f'viewer ({what}) against image.png: mean luminance ratio {m[0]:.4f}, edges of image.png found in '
                  f'the screenshot {100 * m[1]:.1f} %, of the screenshot in image.png {100 * m[2]:.1f} % '
                  f'({m[3]} / {m[4]} edge pixels)')
            if not matches(m):
                kept = os.path.join(tempfile.gettempdir(), f'penumbra_viewer_failed_{what[:4]}.png')
                shutil.copy(shot, kept)
                print(f'FAIL: the screenshot ({what}) does not match image.png (kept as {kept})')
                ok = False
        # The wireframe checkbox: the leaves' edges drawn red over the picture
        red = lambda shot: sum(1 for row in read_png(shot)[2] for r, g, b in row if r > 200 and g < 90 and b < 90)
        plain, wired = red(shots[0]), red(shots[5])
        print(f'wireframe: {wired} red pixels, {plain} without')
        if not wired > 10 * plain + 1000:
            print('FAIL: the wireframe is not drawn')
            ok = False
        # The comparison can fail: each moved or brightened screenshot against the scene camera's image.png
        # must not match (framing for the walk and the drag, brightness for the exposure)
        for k, why in ((1, 'framing'), (2, 'brightness'), (3, 'framing')):
            m = measure(shots[k], image_of('cornell'))
            failed = (m[1] < 0.85 or m[2] < 0.85) if why == 'framing' else abs(m[0] - 1) > 0.05
            print(f'control: {cases[k][0]} against the unmoved image.png: ratio {m[0]:.4f}, edges {100 * m[1]:.1f} % / '
                  f'{100 * m[2]:.1f} %: {"rejected" if failed else "ACCEPTED"} on {why}')
            if not failed:
                print(f'FAIL: the comparison does not tell {cases[k][0]} from the unmoved view')
                ok = False
        print(f'Chromium: {seconds:.1f} s for the screenshots')
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True) if not os.environ.get("PENUMBRA_KEEP_WORK") else print(work)


if __name__ == '__main__':
    sys.exit(main())
