#!/usr/bin/env bash
# penumbra solve --mesh dm: the mixed hierarchy's outputs exist and stats.json carries its figures
# (t_dm_s, t_c_s, n_init ≤ leaves, the hierarchy's counts), for DM/RT and DM/BP.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
for vis in rays bp; do
  out="$work/$vis"
  "$penumbra" solve "$src/scenes/occluder/occluder.json" --mesh dm --visibility "$vis" --samples 1 --out "$out" 2>"$work/log" ||
    { echo "FAIL: solve --mesh dm --visibility $vis exited $?"; cat "$work/log"; exit 1; }
  for f in image.png image.exr mesh.png mesh_initial.png solution.ply stats.json convergence.csv; do
    [ -s "$out/$f" ] || { echo "FAIL: $vis: missing $f"; fail=1; }
  done
  ls "$out"/hierarchy/receiver_*.svg >/dev/null 2>&1 || { echo "FAIL: $vis: no hierarchy SVG"; fail=1; }
  grep -q "<svg" "$out"/hierarchy/receiver_*.svg || { echo "FAIL: $vis: hierarchy SVG is not SVG"; fail=1; }
  /usr/bin/python3 - "$out/stats.json" "$vis" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
vis = sys.argv[2]
ok = True
def need(cond, what):
    global ok
    if not cond:
        print("FAIL:", vis, what); ok = False
need(s["config"] == ("DM/RT" if vis == "rays" else "DM/BP"), "config " + s["config"])
need(s["t_dm_s"] > 0 and s["t_c_s"] > 0, "t_dm_s and t_c_s positive")
need(0 < s["n_init"] <= s["leaves"], "0 < n_init <= leaves")
h = s["dm_hierarchy"]
need(h["receivers"] >= 1 and h["dm_triangles"] > 0 and h["lit_leaves"] > 0, "hierarchy counts")
sys.exit(0 if ok else 1)
PY
done
[ $fail -eq 0 ] && echo "solve --mesh dm: DM/RT and DM/BP outputs and statistics present"
exit $fail
