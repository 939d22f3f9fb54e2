#!/usr/bin/env bash
# An end-to-end study of a tiny scene: every output exists, the table has one row per configuration,
# report.html refers only to files that exist, and a second run reuses the cached reference.
set -u
penumbra=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
scene="$src/scenes/degenerate_contact/degenerate_contact.json"
args=(study "$scene" --reference-level 0 --samples 1 --max-tuning-runs 6 --target-leaves 300 --cache "$work/cache")
"$penumbra" "${args[@]}" --out "$work/s" 2>"$work/log" || { echo "FAIL: study exited $?"; cat "$work/log"; exit 1; }
for f in table.md table.csv study.json convergence.svg convergence.png report.html reference.png; do
  [ -s "$work/s/$f" ] || { echo "FAIL: missing $f"; fail=1; }
done
configs=$(tail -n +2 "$work/s/table.csv" | cut -d, -f1)
n=$(echo "$configs" | wc -l)
[ "$n" -eq 5 ] || { echo "FAIL: $n rows in table.csv (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP expected)"; fail=1; }
[ "$(echo "$configs" | sort -u | wc -l)" -eq "$n" ] || { echo "FAIL: repeated configurations"; fail=1; }
head -1 "$work/s/table.csv" | grep -qx "config,T_s,t_dm_s,t_c_s,N_init,N,links,rays,iterations,E" || { echo "FAIL: header"; fail=1; }
for c in $configs; do
  slug=$(echo "$c" | tr 'A-Z/' 'a-z_')
  for f in image mesh diff; do [ -s "$work/s/${f}_$slug.png" ] || { echo "FAIL: missing ${f}_$slug.png"; fail=1; }; done
done
for ref in $(grep -o 'src="[^"]*"' "$work/s/report.html" | cut -d'"' -f2); do
  [ -e "$work/s/$ref" ] || { echo "FAIL: report.html refers to missing $ref"; fail=1; }
done
"$penumbra" "${args[@]}" --out "$work/s2" 2>"$work/log2" || fail=1
grep -q "reference from cache" "$work/log2" || { echo "FAIL: second study did not reuse the cached reference"; fail=1; }
[ $fail -eq 0 ] && echo "study: $n configurations ($(echo $configs)), all outputs present, cache reused"
exit $fail
