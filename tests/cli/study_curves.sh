#!/usr/bin/env bash
# `study --points 2 --seeds 2` on a tiny scene: curves.csv has the issue's header and exactly one row per
# measured run (points × seeds for the ray-cast configuration, points for the exact one), the thresholds
# step by --sweep-step, N grows as the thresholds fall, every E is finite; the matched rows are the
# table's runs; the figure and the report's curve tables exist.
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/scenes/degenerate_contact/degenerate_contact.json"
"$penumbra" study "$scene" --reference-level 0 --samples 1 --max-tuning-runs 6 --target-leaves 300 \
    --cache "$work/cache" --truth-batch-spp 1 --truth-max-spp 8 --truth-target-error 0.5 \
    --configs QT/RT,QT/BP --points 2 --seeds 2 --sweep-step 4 --out "$work/s" 2>"$work/log" \
    || { echo "FAIL: study exited $?"; cat "$work/log"; exit 1; }
for f in curves.csv curves.svg curves.png table.csv table.md report.html; do
  [ -s "$work/s/$f" ] || { echo "FAIL: missing $f"; fail=1; }
done
head -1 "$work/s/curves.csv" | grep -qx "config,seed,eps_src,eps_bf,N,links,T_s,E_true,E_true_sigma,E_direct" \
  || { echo "FAIL: curves.csv header: $(head -1 "$work/s/curves.csv")"; fail=1; }
grep -q 'src="curves.svg"' "$work/s/report.html" || { echo "FAIL: report.html does not show curves.svg"; fail=1; }
grep -q "Pareto front" "$work/s/report.html" || { echo "FAIL: report.html has no Pareto front"; fail=1; }
grep -q "E_true at N = " "$work/s/table.md" || { echo "FAIL: table.md has no matched-N table"; fail=1; }
/usr/bin/python3 - "$work/s" <<'PY' || fail=1
import csv, math, struct, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/curves.csv")))
table = {r["config"]: r for r in csv.DictReader(open(d + "/table.csv"))}
bad = []
def check(ok, what):
    if not ok:
        bad.append(what)
# One row per run: QT/RT 2 thresholds x 2 seeds, QT/BP 2 thresholds x 1 seed
by = {}
for r in rows:
    by.setdefault(r["config"], []).append(r)
check(sorted(by) == ["QT/BP", "QT/RT"], "configurations %s" % sorted(by))
check(len(by.get("QT/RT", [])) == 4, "QT/RT rows %d, 4 expected" % len(by.get("QT/RT", [])))
check(len(by.get("QT/BP", [])) == 2, "QT/BP rows %d, 2 expected" % len(by.get("QT/BP", [])))
check(sorted({r["seed"] for r in by.get("QT/RT", [])}) == ["1", "2"], "QT/RT seeds")
check({r["seed"] for r in by.get("QT/BP", [])} == {"1"}, "QT/BP seeds")
for r in rows:
    for k in ("E_true", "E_true_sigma", "E_direct", "T_s", "eps_bf", "eps_src"):
        check(math.isfinite(float(r[k])) and float(r[k]) >= 0, "%s %s = %s" % (r["config"], k, r[k]))
    check(float(r["E_true_sigma"]) > 0, "E_true_sigma 0")
    check(int(r["N"]) > 0 and int(r["links"]) > 0, "N or links 0")
# Per configuration and seed: two thresholds a factor 4 apart (both ε), more leaves and links at the finer
for c, rs in by.items():
    for seed in {r["seed"] for r in rs}:
        s = sorted((r for r in rs if r["seed"] == seed), key=lambda r: -float(r["eps_bf"]))
        if len(s) != 2:
            check(False, "%s seed %s: %d thresholds" % (c, seed, len(s)))
            continue
        coarse, fine = s
        check(abs(float(coarse["eps_bf"]) / float(fine["eps_bf"]) - 4) < 1e-3, "%s ε_BF ratio" % c)
        if float(fine["eps_src"]) > 0:
            check(abs(float(coarse["eps_src"]) / float(fine["eps_src"]) - 4) < 1e-3, "%s ε_src ratio" % c)
        check(int(fine["N"]) > int(coarse["N"]), "%s seed %s: N %s at ε/4 against %s" % (c, seed, fine["N"], coarse["N"]))
        check(int(fine["links"]) > int(coarse["links"]), "%s: links do not grow" % c)
    # The table's run is the finer threshold with seed 1 (K = 2: the matched one and one coarser)
    t = table[c]
    m = [r for r in rs if r["seed"] == "1" and r["N"] == t["N"] and abs(float(r["E_true"]) - float(t["E_true"])) < 1e-4]
    check(len(m) == 1, "%s: the table's run (N %s, E_true %s) is not one row of curves.csv" % (c, t["N"], t["E_true"]))
# The two seeds of QT/RT are different solutions (ray-cast links), at the same thresholds
rt = by.get("QT/RT", [])
for eps in {r["eps_bf"] for r in rt}:
    e = [r["E_true"] for r in rt if r["eps_bf"] == eps]
    check(len(set(e)) == 2, "QT/RT seeds give the same E_true at ε_BF %s" % eps)
# The PNG is a real image, three panels wide
png = open(d + "/curves.png", "rb").read(24)
w, h = struct.unpack(">II", png[16:24])
check(png[:8] == b"\x89PNG\r\n\x1a\n" and w > 2 * h, "curves.png %dx%d" % (w, h))
if bad:
    print("FAIL:", "; ".join(bad))
    sys.exit(1)
print("curves.csv: %d rows, N %s" % (len(rows), [r["N"] for r in rows]))
PY
[ $fail -eq 0 ] && echo "study --points 2 --seeds 2: curves.csv, curves.svg/png and the report's curve tables as expected"
exit $fail
