#!/usr/bin/env bash
# An end-to-end study of a tiny scene: every output exists, the table has one row per configuration,
# report.html refers only to files that exist, and a second run reuses the cached reference.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/scenes/degenerate_contact/degenerate_contact.json"
args=(study "$scene" --reference-level 0 --samples 1 --max-tuning-runs 6 --target-leaves 300 --cache "$work/cache"
      --truth-batch-spp 1 --truth-max-spp 8 --truth-target-error 0.5 --reference-gather 2)
"$penumbra" "${args[@]}" --out "$work/s" 2>"$work/log" || { echo "FAIL: study exited $?"; cat "$work/log"; exit 1; }
for f in table.md table.csv study.json regions.csv convergence.svg convergence.png report.html reference.png \
         truth.png truth.exr truth_sigma.exr direct.png ratio_reference.png; do
  [ -s "$work/s/$f" ] || { echo "FAIL: missing $f"; fail=1; }
done
configs=$(tail -n +3 "$work/s/table.csv" | cut -d, -f1)
sed -n 2p "$work/s/table.csv" | grep -q "^radiosity reference," || { echo "FAIL: no radiosity reference row"; fail=1; }
n=$(echo "$configs" | wc -l)
[ "$n" -eq 5 ] || { echo "FAIL: $n rows in table.csv (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP expected)"; fail=1; }
[ "$(echo "$configs" | sort -u | wc -l)" -eq "$n" ] || { echo "FAIL: repeated configurations"; fail=1; }
head -1 "$work/s/table.csv" | grep -qx "config,T_s,t_dm_s,t_c_s,N_init,N,links,rays,iterations,E,E_true,E_true_sigma,E_direct,E_indirect,mean_ratio" || { echo "FAIL: header"; fail=1; }
for c in $configs; do
  slug=$(echo "$c" | tr 'A-Z/' 'a-z_')
  for f in image mesh diff ratio; do [ -s "$work/s/${f}_$slug.png" ] || { echo "FAIL: missing ${f}_$slug.png"; fail=1; }; done
done
for ref in $(grep -o 'src="[^"]*"' "$work/s/report.html" | cut -d'"' -f2); do
  [ -e "$work/s/$ref" ] || { echo "FAIL: report.html refers to missing $ref"; fail=1; }
done
"$penumbra" "${args[@]}" --out "$work/s2" 2>"$work/log2" || fail=1
grep -q "reference from cache" "$work/log2" || { echo "FAIL: second study did not reuse the cached reference"; fail=1; }
grep -q "truth from cache" "$work/log2" || { echo "FAIL: second study did not reuse the cached truth"; fail=1; }
# A damaged cache is not trusted: a changed image and an unreadable index are misses, recomputed
for f in "$work"/cache/*/exact.exr; do printf 'x' >> "$f"; done
for f in "$work"/cache/*/truth.json; do head -c 20 "$f" > "$f.cut" && mv "$f.cut" "$f"; done
"$penumbra" "${args[@]}" --out "$work/s3" 2>"$work/log3" || { echo "FAIL: study on a damaged cache exited $?"; fail=1; }
grep -q "reference cache .* not used: exact.exr does not match its index" "$work/log3" || { echo "FAIL: damaged reference image used"; fail=1; }
grep -q "truth cache .* not used: its index is unreadable" "$work/log3" || { echo "FAIL: damaged truth index used"; fail=1; }
grep -q "reference from cache\|truth from cache" "$work/log3" && { echo "FAIL: a damaged entry was read"; fail=1; }
# Every row has its truth figures: E_true and its sigma, E_direct, E_indirect, a mean ratio near 1
/usr/bin/python3 - "$work/s/table.csv" <<'PY' || fail=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
bad = [r["config"] for r in rows if not (float(r["E_true"]) >= 0 and float(r["E_true_sigma"]) > 0
       and float(r["E_direct"]) >= 0 and float(r["E_indirect"]) >= 0 and 0.8 < float(r["mean_ratio"]) < 1.2)]
if bad:
    print("FAIL: truth figures of", bad)
# The radiosity reference is the exact direct image plus the solution's indirect part, so its direct
# part is the exact direct image itself: (direct + indirect) − indirect in doubles can move a value
# sitting on an 8-bit rounding boundary by one level, nothing more (a few such pixels give E ~0.01; a
# vertex-interpolated direct part gives E_direct of whole levels)
ref = [r for r in rows if r["config"] == "radiosity reference"]
if not ref or float(ref[0]["E_direct"]) > 0.05:
    print("FAIL: the radiosity reference's direct part is not the exact direct image:", ref and ref[0]["E_direct"])
    bad = True
sys.exit(1 if bad else 0)
PY
grep -q '"display_against_truth"' "$work/s/study.json" || { echo "FAIL: study.json lacks the reference's own display figures"; fail=1; }
# The final-gathered row says so, and the row without the gather is reported beside it
grep -q '^| radiosity reference (final gather, 4 rays/sample, 2×2 samples, 3 bounces (16 rays/vertex), direct light at the hits) |' "$work/s/table.md" || { echo "FAIL: the reference row does not name its final gather"; fail=1; }
grep -q '"gather_vertex_points": [1-9]' "$work/s/study.json" || { echo "FAIL: study.json lacks the gather's vertex points"; fail=1; }
grep -q '"cpu_seconds_gather": ' "$work/s/study.json" || { echo "FAIL: study.json lacks the gather's CPU time"; fail=1; }
grep -q '"without_final_gather_against_truth"' "$work/s/study.json" || { echo "FAIL: study.json lacks the row without the final gather"; fail=1; }
head -1 "$work/s/regions.csv" | grep -q ',radiosity reference without final gather$' || { echo "FAIL: regions.csv lacks the row without the final gather"; fail=1; }
[ $fail -eq 0 ] && echo "study: $n configurations ($(echo $configs)), all outputs present, cache reused, a damaged cache recomputed"
exit $fail
