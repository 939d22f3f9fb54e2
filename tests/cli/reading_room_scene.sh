#!/usr/bin/env bash
# scenes/reading_room (issue 16 item 7): a model as a modelling tool exports it (outward-facing room,
# furniture in contact with floor and walls, a luminaire flush with the ceiling, no Ke in the MTL), lit
# and coloured by its scene file only. It loads without warnings; without its two_sided settings the
# faces_outward warning appears; it solves (QT/RT) with the luminaire's 3400 lm as 3400/179 W; the exact
# direct illuminance on the desk equals the luminaire's exitance × the point-to-panel form factor
# integrated numerically here; the room reflects more than the luminaire emits (total power > 2 x).
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/scenes/reading_room/reading_room.json"

"$penumbra" info "$scene" --json >"$work/info.json" 2>/dev/null || { echo "FAIL: info"; fail=1; }
/usr/bin/python3 - "$work/info.json" <<'PY' || { echo "FAIL: info content"; fail=1; }
import json, sys
j = json.load(open(sys.argv[1]))
assert j["warnings"] == [], j["warnings"]
assert j["light_sources"] == 1 and abs(j["light_area"] - 0.36) < 1e-12, j
assert j["two_sided_faces"] == 9, j  # walls, floor, the ceiling's four pieces
PY
# Without two_sided the outward room is found and named
cp "$src/scenes/reading_room/reading_room.obj" "$src/scenes/reading_room/reading_room.mtl" "$work/"
sed 's/, "two_sided": true//' "$scene" >"$work/one_sided.json"
"$penumbra" info "$work/one_sided.json" 2>&1 | grep -q "warning: .*faces away" \
  || { echo "FAIL: no faces_outward warning without two_sided"; fail=1; }

"$penumbra" solve "$scene" --samples 1 --out "$work/solve" 2>/dev/null || { echo "FAIL: solve"; fail=1; }
/usr/bin/python3 - "$work/solve/stats.json" <<'PY' || { echo "FAIL: solve results"; fail=1; }
import json, sys
s = json.load(open(sys.argv[1]))
assert s["converged"], "not converged"
e = s["emitted_power"]
watts = 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]
assert abs(watts - 3400 / 179) < 1e-9 * watts, watts  # the luminance-weighted power of 3400 lm
t = s["total_power"]
assert 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2] > 2 * watts  # light reflected around the room
PY

# The desk top's centre, under the panel's edge: exact direct illuminance against a numerical integral
printf 'x,y,z,nx,ny,nz\n2.0,0.75,2.85,0,1,0\n' >"$work/p.csv"
"$penumbra" probe "$scene" --points "$work/p.csv" --visibility exact --out "$work/probe.csv" 2>/dev/null || fail=1
/usr/bin/python3 - "$work/probe.csv" <<'PY' || { echo "FAIL: desk illuminance"; fail=1; }
import csv, math, sys
row = next(csv.DictReader(open(sys.argv[1])))
# Panel x 1.7..2.3, z 1.3..1.9 at y 2.6 facing down; point (2.0, 0.75, 2.85) facing up: midpoint rule
n, f = 200, 0.0
for i in range(n):
    for k in range(n):
        dx, dz, dy = 1.7 + (i + 0.5) * 0.6 / n - 2.0, 1.3 + (k + 0.5) * 0.6 / n - 2.85, 2.6 - 0.75
        r2 = dx * dx + dy * dy + dz * dz
        f += (dy * dy) / (math.pi * r2 * r2) * (0.36 / (n * n))
lux = 3400 / 0.36 * f
assert abs(float(row["form_factor"]) - f) < 1e-5 * f, (row["form_factor"], f)
assert abs(float(row["E_lux"]) - lux) < 1e-4 * lux, (row["E_lux"], lux)
print(f"reading_room: desk direct {float(row['E_lux']):.2f} lux (integral {lux:.2f})")
PY
[ $fail -eq 0 ] && echo "reading_room: loads clean (outward room two-sided), solves, 3400 lm as 3400/179 W, desk lux exact"
exit $fail
