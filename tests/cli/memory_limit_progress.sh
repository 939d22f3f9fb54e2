#!/usr/bin/env bash
# --memory-limit and the progress display (issue 15, items 3 and 5).
# A tiny limit on the Cornell box: one warning, stats.json says memory_limited with the limit, the
# solution is finite and non-negative with its invariants, fewer links than without the limit, and every
# output is still written. Bad sizes are refused (exit 2, nothing written).
# Progress: with stderr a file the plain lines appear (the linking summary, the iterations), never a
# terminal's carriage return; nothing on stdout; --quiet prints none of them; the outputs are the same
# bytes with and without --quiet, and with and without the progress display.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/scenes/cornell_box/cornell_box.json"
args=(solve "$scene" --samples 1)
"$penumbra" "${args[@]}" --out "$work/free" >"$work/free.out" 2>"$work/free.err" || { echo "FAIL: solve"; fail=1; }
"$penumbra" "${args[@]}" --memory-limit 1M --out "$work/lim" >"$work/lim.out" 2>"$work/lim.err" \
  || { echo "FAIL: solve --memory-limit 1M exited $?"; fail=1; }
n=$(grep -c "warning: memory limit 1 MiB reached" "$work/lim.err")
[ "$n" = 1 ] || { echo "FAIL: $n memory-limit warnings:"; cat "$work/lim.err"; fail=1; }
grep -q "iterations (stopped at the memory limit)" "$work/lim.err" || { echo "FAIL: the summary line does not say the run stopped at the limit"; fail=1; }
grep -q "memory limit" "$work/free.err" && { echo "FAIL: a warning without a limit"; fail=1; }
for f in image.png image.exr mesh.png solution.ply solution.glb stats.json convergence.csv; do
  [ -s "$work/lim/$f" ] || { echo "FAIL: limited run wrote no $f"; fail=1; }
done
/usr/bin/python3 - "$work/lim" "$work/free" <<'PY' || fail=1
import json, math, sys
lim, free = (json.load(open(d + "/stats.json")) for d in sys.argv[1:3])
ok = True
def check(cond, msg):
    global ok
    if not cond:
        print("FAIL:", msg); ok = False
check(lim["memory_limited"] is True, "memory_limited %s" % lim["memory_limited"])
check(lim["memory_limit_mb"] == 1.0, "memory_limit_mb %s" % lim["memory_limit_mb"])
check(lim["memory_limited_iteration"] == 1, "memory_limited_iteration %s" % lim.get("memory_limited_iteration"))
check(free["memory_limited"] is False and free["memory_limit_mb"] is None, "unlimited run: %s %s" % (free["memory_limited"], free["memory_limit_mb"]))
check(lim["links"] < free["links"], "links %d (limited) vs %d" % (lim["links"], free["links"]))
check(lim["leaves"] < free["leaves"], "leaves %d (limited) vs %d" % (lim["leaves"], free["leaves"]))
check(lim["converged"] is False, "a limited run is not converged")
inv = lim["invariants"]
check(inv["ok"] and inv["non_finite"] == 0 and inv["min_radiosity"] >= 0, "invariants %s" % inv)
check(all(math.isfinite(p) and p >= 0 for p in lim["total_power"]), "total power %s" % lim["total_power"])
sys.exit(0 if ok else 1)
PY
# Bad sizes: exit 2, nothing written
for bad in 0 -5 abc 4X 1e9 "" 4GG; do
  "$penumbra" "${args[@]}" --memory-limit "$bad" --out "$work/bad" >/dev/null 2>"$work/bad.err"
  rc=$?
  [ $rc -eq 2 ] || { echo "FAIL: --memory-limit '$bad' exited $rc"; fail=1; }
  grep -q "is not a size" "$work/bad.err" || { echo "FAIL: --memory-limit '$bad': no message"; cat "$work/bad.err"; fail=1; }
  [ -e "$work/bad" ] && { echo "FAIL: --memory-limit '$bad' wrote $work/bad"; fail=1; }
done
# Progress, stderr a file: plain lines, no carriage returns, nothing on stdout
grep -q "^penumbra: linking: pairs of polygons: [0-9]* in [0-9.]* s$" "$work/free.err" \
  || { echo "FAIL: no linking progress line:"; cat "$work/free.err"; fail=1; }
grep -q "^penumbra: iteration 1: " "$work/free.err" || { echo "FAIL: no iteration line"; fail=1; }
grep -q $'\r' "$work/free.err" && { echo "FAIL: a carriage return (a bar) in a file"; fail=1; }
[ -s "$work/free.out" ] && { echo "FAIL: stdout not empty:"; cat "$work/free.out"; fail=1; }
# --quiet: none of the progress or iteration lines, the same outputs
"$penumbra" --quiet "${args[@]}" --out "$work/quiet" >"$work/quiet.out" 2>"$work/quiet.err" || { echo "FAIL: --quiet solve"; fail=1; }
grep -Eq "^penumbra: (linking|iteration [0-9]+:)" "$work/quiet.err" && { echo "FAIL: --quiet printed progress:"; cat "$work/quiet.err"; fail=1; }
[ -s "$work/quiet.out" ] && { echo "FAIL: stdout not empty with --quiet"; fail=1; }
for f in image.png image.exr mesh.png solution.ply solution.glb; do
  cmp -s "$work/free/$f" "$work/quiet/$f" || { echo "FAIL: $f differs with --quiet"; fail=1; }
done
cut -d, -f1-6,8 "$work/free/convergence.csv" >"$work/a.csv"
cut -d, -f1-6,8 "$work/quiet/convergence.csv" >"$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" || { echo "FAIL: convergence.csv differs with --quiet"; fail=1; }
[ $fail -eq 0 ] && echo "memory limit: warning, stats, consistent solution, fewer links; progress: plain lines, quiet, same outputs"
exit $fail
