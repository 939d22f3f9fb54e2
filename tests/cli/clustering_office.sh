#!/usr/bin/env bash
# `solve --clustering on` on a generated office (bench/office/generate.py, 2 x 2 cells, 537 polygons):
# stats.json reports cluster links, peak memory and clustering in its options, the solution keeps its
# invariants (energy within [Φ_e, Φ_e/(1−ρ_max)], no negative radiosity) and the power agrees with the
# unclustered solution's to 1 % (0.02 % measured on the 1 067-polygon office); fewer links
# than the unclustered run, which links every facing pair of the 537 polygons; the oriented cluster bound
# (the default) fewer links than the sphere's (--cluster-bound sphere) for the same power to 1 %.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
/usr/bin/python3 "$src/bench/office/generate.py" --cells 2x2 --lights room --out "$work/office" >/dev/null || fail=1
for c in on off; do
  "$penumbra" solve "$work/office/office.json" --clustering $c --samples 1 --max-iterations 4 --out "$work/$c" 2>/dev/null \
    || { echo "FAIL: solve --clustering $c"; fail=1; }
done
"$penumbra" solve "$work/office/office.json" --clustering on --cluster-bound sphere --samples 1 --max-iterations 4 \
  --out "$work/sphere" 2>/dev/null || { echo "FAIL: solve --cluster-bound sphere"; fail=1; }
/usr/bin/python3 - "$work/on/stats.json" "$work/off/stats.json" "$work/sphere/stats.json" <<'PY' || fail=1
import json, sys
on, off, sphere = (json.load(open(p)) for p in sys.argv[1:4])
ok = True
def check(cond, msg):
    global ok
    if not cond:
        print("FAIL:", msg); ok = False
check(on["options"]["clustering"] is True and off["options"]["clustering"] is False, "options.clustering")
check(on["cluster_links"] > 0 and off["cluster_links"] == 0, "cluster_links %s / %s" % (on["cluster_links"], off["cluster_links"]))
check(on["peak_memory_mb"] > 0, "peak_memory_mb")
check(on["invariants"]["ok"], "invariants: %s" % on["invariants"]["violations"])
check(on["links"] + on["cluster_links"] < off["links"], "links %d + %d vs %d" % (on["links"], on["cluster_links"], off["links"]))
for c in range(3):
    a, b = on["total_power"][c], off["total_power"][c]
    check(abs(a - b) <= 0.01 * b, "total power channel %d: %g vs %g" % (c, a, b))
# The oriented bound (the default) is never above the sphere's: it opens fewer pairs, for the same power
# (both are bounds: the links they keep carry below eps_BF)
check(on["options"]["cluster_bound"] == "oriented" and sphere["options"]["cluster_bound"] == "sphere", "options.cluster_bound")
check(on["links"] + on["cluster_links"] < sphere["links"] + sphere["cluster_links"],
      "links oriented %d + %d vs sphere %d + %d" % (on["links"], on["cluster_links"], sphere["links"], sphere["cluster_links"]))
for c in range(3):
    a, b = on["total_power"][c], sphere["total_power"][c]
    check(abs(a - b) <= 0.01 * b, "total power channel %d, oriented vs sphere: %g vs %g" % (c, a, b))
sys.exit(0 if ok else 1)
PY
exit $fail
