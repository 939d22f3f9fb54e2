#!/usr/bin/env bash
# `penumbra probe --visibility exact` (and bp) on the occluder scene prints the oracle values to 6 digits:
# 0.165979 at the origin and 0.175585 at (0.6, 0.3, 0); the grid summary is printed; bad points files
# name their line and exit 2.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
printf 'x,y,z,nx,ny,nz\n0,0,0,0,0,1\n0.6,0.3,0,0,0,1\n' >"$work/points.csv"
out=$("$penumbra" probe "$src/scenes/occluder/occluder.json" --points "$work/points.csv" --visibility exact) || fail=1
ff=$(echo "$out" | awk -F, 'NR>1 {printf "%.6f\n", $8}')
expected=$(printf '0.165979\n0.175585')
[ "$ff" = "$expected" ] || { echo "FAIL: form factors '$ff', expected '$expected'"; fail=1; }
header=$(echo "$out" | head -1)
[ "$header" = "x,y,z,nx,ny,nz,light,form_factor,visible_fraction,E_r,E_g,E_b,E_W_m2,E_lux" ] || { echo "FAIL: header $header"; fail=1; }
# Photometric columns: E_W_m2 the luminance-weighted irradiance, E_lux = 179 lm/W × E_W_m2.
echo "$out" | awk -F, 'NR>1 { w = 0.2126*$10 + 0.7152*$11 + 0.0722*$12; if ($13 - w > 1e-7*w || w - $13 > 1e-7*w || $14 - 179*$13 > 1e-6*$14 || 179*$13 - $14 > 1e-6*$14 || $14 <= 0) bad = 1 } END { exit bad }' \
  || { echo "FAIL: E_W_m2/E_lux columns inconsistent: $out"; fail=1; }
# --visibility bp: the same exact form factors from the backprojections of the discontinuity mesh.
bp=$("$penumbra" probe "$src/scenes/occluder/occluder.json" --points "$work/points.csv" --visibility bp) || fail=1
ffbp=$(echo "$bp" | awk -F, 'NR>1 {printf "%.6f\n", $8}')
[ "$ffbp" = "$expected" ] || { echo "FAIL: bp form factors '$ffbp', expected '$expected'"; fail=1; }
grid=$("$penumbra" probe "$src/scenes/occluder/occluder.json" --grid floor --spacing 0.5 --visibility exact) || fail=1
gridbp=$("$penumbra" probe "$src/scenes/occluder/occluder.json" --grid floor --spacing 0.5 --visibility bp) || fail=1
[ "$(echo "$grid" | grep '^average')" = "$(echo "$gridbp" | grep '^average')" ] \
  || { echo "FAIL: bp grid average differs from exact: $(echo "$gridbp" | grep '^average')"; fail=1; }
echo "$grid" | grep -q '^uniformity' || { echo "FAIL: no uniformity in grid summary: $grid"; fail=1; }
# Illuminance in lux: the luminance-weighted average (W/m²) × 179 lm/W.
avg=$(echo "$grid" | awk '/^average/ {print $2}')
lux=$(echo "$grid" | awk '/^illuminance/ {print $3}')
/usr/bin/python3 -c "import sys; a, l = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if a > 0 and abs(l - 179 * a) <= 1e-5 * l else 1)" \
  "$avg" "$lux" || { echo "FAIL: illuminance $lux lux is not 179 x $avg W/m²"; fail=1; }
printf 'x,y,z,nx,ny,nz\n0,0,0,0,0,1\n0,0,0,0,0\n' >"$work/bad.csv"
"$penumbra" probe "$src/scenes/occluder/occluder.json" --points "$work/bad.csv" 2>"$work/err" >/dev/null
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: bad points file exit code $rc"; fail=1; }
grep -q "bad.csv:3: error" "$work/err" || { echo "FAIL: bad points message: $(cat "$work/err")"; fail=1; }
[ $fail -eq 0 ] && echo "probe: 0.165979 and 0.175585 at the occluder points (exact and bp); lux columns; grid summary; bad input line named"
exit $fail
