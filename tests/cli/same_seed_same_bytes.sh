#!/usr/bin/env bash
# The same seed gives the same bytes: images, mesh picture and PLY of `penumbra solve` are identical with
# 1 and 2 worker threads, and change with the seed.
# Usage: same_seed_same_bytes.sh PENUMBRA SOURCE_DIR
set -eu
. "$(dirname "$0")/lib/prologue.bash"
scene="$src/scenes/cornell_box/cornell_box.json"
args=(solve "$scene" --bf-eps 0.001 --min-area 0.0005 --samples 1)
"$penumbra" --threads 1 "${args[@]}" --out "$work/a" 2>/dev/null
"$penumbra" --threads 2 "${args[@]}" --out "$work/b" 2>/dev/null
"$penumbra" --threads 2 "${args[@]}" --seed 7 --out "$work/c" 2>/dev/null
fail=0
for f in image.png image.exr mesh.png solution.ply; do
  cmp -s "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs between 1 and 2 threads"; fail=1; }
done
# Everything in convergence.csv but the time column.
cut -d, -f1-6,8 "$work/a/convergence.csv" >"$work/a.csv"
cut -d, -f1-6,8 "$work/b/convergence.csv" >"$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" || { echo "FAIL: convergence.csv differs"; fail=1; }
cmp -s "$work/a/solution.ply" "$work/c/solution.ply" && { echo "FAIL: another seed gave the same PLY"; fail=1; }
[ $fail -eq 0 ] && echo "same seed, same bytes (1 and 2 threads); another seed differs"
exit $fail
