#!/usr/bin/env bash
# `solve --luminance` and `render --direct --luminance` write luminance.png beside image.png: the picture
# in false colour (cd/m², 179 lm/W) with a legend to its right (110 px); without the flag there is none.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/tests/data/closed_box/closed_box.json"
"$penumbra" solve "$scene" --samples 1 --luminance --out "$work/solve" 2>/dev/null || { echo "FAIL: solve --luminance"; fail=1; }
"$penumbra" render "$scene" --direct --samples 1 --luminance --out "$work/render" 2>/dev/null || { echo "FAIL: render --luminance"; fail=1; }
"$penumbra" solve "$scene" --samples 1 --out "$work/plain" 2>/dev/null || fail=1
[ -e "$work/plain/luminance.png" ] && { echo "FAIL: luminance.png without --luminance"; fail=1; }
for f in "$work/solve/luminance.png" "$work/render/luminance.png"; do
  /usr/bin/python3 - "$f" <<'PY' || { echo "FAIL: $f"; fail=1; }
import struct, sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
w, h = struct.unpack('>II', data[16:24])
assert (w, h) == (64 + 110, 160), (w, h)  # the 64x64 camera, the legend, its minimum height
PY
done
[ $fail -eq 0 ] && echo "luminance: solve and render write luminance.png (picture + legend) on request only"
exit $fail
