#!/usr/bin/env bash
# `study --points 2 --seeds 2` on a tiny scene: curves.csv has the issue's header and exactly one row per
# measured run (points × seeds for the ray-cast configuration, points for the exact one), the thresholds
# step by --sweep-step, N grows as the thresholds fall, every E is finite; the matched rows are the
# table's runs; the curves were extended towards the matched T by nextCurveExtension's rule; the figure
# and the report's curve tables exist.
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
import csv, json, math, struct, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/curves.csv")))
table = {r["config"]: r for r in csv.DictReader(open(d + "/table.csv"))}
bad = []
def check(ok, what):
    if not ok:
        bad.append(what)
study = json.load(open(d + "/study.json"))
extended = {c["config"]: c["extension_thresholds"] for c in study["configs"]}
t_star = study["curves"]["matched_T_s"]
# One row per run: QT/RT (2 + its extension) thresholds x 2 seeds, QT/BP (2 + its extension) x 1 seed
by = {}
for r in rows:
    by.setdefault(r["config"], []).append(r)
check(sorted(by) == ["QT/BP", "QT/RT"], "configurations %s" % sorted(by))
n_rt, n_bp = 2 + extended.get("QT/RT", -9), 2 + extended.get("QT/BP", -9)
check(len(by.get("QT/RT", [])) == 2 * n_rt, "QT/RT rows %d, %d expected" % (len(by.get("QT/RT", [])), 2 * n_rt))
check(len(by.get("QT/BP", [])) == n_bp, "QT/BP rows %d, %d expected" % (len(by.get("QT/BP", [])), n_bp))
# T* is the geometric mean of the two table runs' T; each curve was extended (--extend 3) until its
# runs' seed-averaged T bracket T*, or its budget was spent, or it could not get nearer (no more leaves
# finer, T no longer falling coarser): the rule of nextCurveExtension, checked on the runs themselves
tt = sorted(float(table[c]["T_s"]) for c in ("QT/RT", "QT/BP"))
check(abs(t_star - math.sqrt(tt[0] * tt[1])) <= 1e-4 * t_star, "matched T %g, table T %s" % (t_star, tt))
for c, rs in by.items():
    nodes = {}
    for r in rs:
        nodes.setdefault(float(r["eps_bf"]), []).append(r)
    node = sorted(((e, sum(float(r["T_s"]) for r in g) / len(g), sum(int(r["N"]) for r in g) / len(g))
                   for e, g in nodes.items()), reverse=True)  # coarse to fine
    ts = [n[1] for n in node]
    bracketed = min(ts) <= t_star <= max(ts)
    spent = extended[c] == 3
    stuck_fine = max(ts) < t_star and len(node) >= 2 and node[-1][2] <= 1.02 * node[-2][2]
    stuck_coarse = min(ts) > t_star and len(node) >= 2 and node[0][1] >= 0.9 * node[1][1]
    check(bracketed or spent or stuck_fine or stuck_coarse,
          "%s: T %s against T* %g after %d extension thresholds" % (c, ts, t_star, extended[c]))
    if extended[c] > 0:  # the curve without its last added threshold did not bracket T* yet
        eps_matched = [float(r["eps_bf"]) for r in rs if r["seed"] == "1" and r["N"] == table[c]["N"]]
        finer = eps_matched and node[-1][0] < min(eps_matched) * (1 - 1e-6)
        prev = ts[:-1] if finer else ts[1:]
        check(not (min(prev) <= t_star <= max(prev)), "%s: extended past a bracketed curve (T %s, T* %g)" % (c, ts, t_star))
check(sorted({r["seed"] for r in by.get("QT/RT", [])}) == ["1", "2"], "QT/RT seeds")
check({r["seed"] for r in by.get("QT/BP", [])} == {"1"}, "QT/BP seeds")
for r in rows:
    for k in ("E_true", "E_true_sigma", "E_direct", "T_s", "eps_bf", "eps_src"):
        check(math.isfinite(float(r[k])) and float(r[k]) >= 0, "%s %s = %s" % (r["config"], k, r[k]))
    check(float(r["E_true_sigma"]) > 0, "E_true_sigma 0")
    check(int(r["N"]) > 0 and int(r["links"]) > 0, "N or links 0")
# Per configuration and seed: thresholds a factor 4 apart (both ε), more leaves and links at the finer
for c, rs in by.items():
    for seed in {r["seed"] for r in rs}:
        s = sorted((r for r in rs if r["seed"] == seed), key=lambda r: -float(r["eps_bf"]))
        if len(s) != 2 + extended[c]:
            check(False, "%s seed %s: %d thresholds" % (c, seed, len(s)))
            continue
        for coarse, fine in zip(s, s[1:]):
            check(abs(float(coarse["eps_bf"]) / float(fine["eps_bf"]) - 4) < 1e-3, "%s ε_BF ratio" % c)
            if float(fine["eps_src"]) > 0:
                check(abs(float(coarse["eps_src"]) / float(fine["eps_src"]) - 4) < 1e-3, "%s ε_src ratio" % c)
            check(int(fine["N"]) >= int(coarse["N"]), "%s seed %s: N %s at ε/4 against %s" % (c, seed, fine["N"], coarse["N"]))
        check(int(s[-1]["N"]) > int(s[0]["N"]), "%s seed %s: N does not grow" % (c, seed))
        check(int(s[-1]["links"]) > int(s[0]["links"]), "%s: links do not grow" % c)
    # The table's run is a threshold with seed 1 (K = 2: the matched one and one coarser, then the extension)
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
