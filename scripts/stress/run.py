#!/usr/bin/env python3
"""make stress: the discontinuity mesh and the DM/BP solver on seeded degenerate scenes (issue 11).

For each seed, scripts/stress/scenes.py writes a scene; then
  penumbra dm SCENE --check 4                                  (completeness check)
  penumbra dm SCENE --check 4 --contact-split true             (the same on the scene with its receivers
                                                                split along hidden contact footprints,
                                                                as every study meshes it: "dm_split")
  penumbra solve SCENE --mesh dm --visibility bp --out DIR     (DM/BP solve)
run under a timeout, and the outcome of each is classified:
  ok, ok_guarded (a solve that needed DiscontinuityMesh::evaluate's invariant check: backprojected form
  factors outside [0, F_unoccluded] answered by the oracle instead), mismatch (check failed: label-only
  or form factor, as the check reports), resolution (a mismatch whose every point is within the DM's
  resolution, tol::kWeld x diagonal, of a DM edge), crash (a signal or an unexpected exit code), timeout,
  input (exit 2: the generator wrote something the loader refuses),
  nonsense (negative or non-finite radiosity in solution.ply, or energy outside
  [emitted, emitted / (1 - rho_max)]), slow (every --exact-every-th seed is also solved with QT/exact: a
  DM/BP solve over 1 s taking more than SLOW_FACTOR times as long).
Prints a table of outcomes by command and by scene feature, and every failure with the command that
reproduces it. Exit code 1 when anything failed.

  scripts/stress/run.py --penumbra build/release/src/cli/penumbra --count 1000 [--start 0] [--jobs 2]
  scripts/stress/run.py --penumbra ... --seed 17 --keep       (one scene, outputs kept in --out)
Standard library only.
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenes  # noqa: E402

RHO_MAX = 0.7  # the largest reflectance scenes.py writes (the walls)
SLOW_FACTOR = 4.0  # a DM/BP solve (over 1 s) slower than QT/exact by more than this is a failure


def read_ply_radiosity(path):
    """(min, all finite) over the vertex and face radiosity of a Penumbra solution.ply."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii")
    nv = int(re.search(r"element vertex (\d+)", header).group(1))
    nf = int(re.search(r"element face (\d+)", header).group(1))
    lo, finite = math.inf, True
    off = end
    for _ in range(nv):
        x, y, z, r, g, b = struct.unpack_from("<6f", data, off)
        off += 27
        for v in (r, g, b):
            finite = finite and math.isfinite(v)
            lo = min(lo, v)
    for _ in range(nf):
        n = data[off]
        off += 1 + 4 * n
        r, g, b = struct.unpack_from("<3f", data, off)
        off += 12
        for v in (r, g, b):
            finite = finite and math.isfinite(v)
            lo = min(lo, v)
    return lo, finite


def run(cmd, timeout):
    t = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                           start_new_session=True)
        return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace"), \
            time.monotonic() - t
    except subprocess.TimeoutExpired as e:
        return None, (e.stdout or b"").decode(errors="replace"), (e.stderr or b"").decode(errors="replace"), \
            time.monotonic() - t


def classify_exit(rc):
    if rc is None:
        return "timeout"
    if rc < 0:
        return "crash"
    if rc == 2:
        return "input"
    if rc not in (0, 1):
        return "crash"
    return None


def dm_check(args, base, path, d, scene, extra, key):
    """`penumbra dm --check` on one scene (with `extra` options): (outcome, seconds, detail, command, size)."""
    cmd = base + ["dm", path, "--check", str(args.check)] + extra
    rc, out, err, secs = run(cmd, args.timeout)
    outcome = classify_exit(rc) or ("ok" if rc == 0 else "mismatch")
    detail = ""
    if outcome == "mismatch":
        m = re.search(r"mismatching points (\d+) in (\d+) faces \(([^)]*)\)", out)
        kinds = re.search(r"form factor wrong (\d+), label only (\d+).*resolution of a DM edge (\d+)", out)
        detail = m.group(0) if m else out.strip().splitlines()[-1:]
        if kinds:
            detail = "%s; form factor wrong %s, label only %s, within the resolution %s" % (
                detail, kinds.group(1), kinds.group(2), kinds.group(3))
            if m and int(kinds.group(3)) == int(m.group(1)):
                outcome = "resolution"  # every mismatching point within the DM's resolution of an edge
    elif outcome in ("crash", "input"):
        detail = (err.strip().splitlines() or ["rc %s" % rc])[-1][:200] + " (rc %s)" % rc
    if outcome != "ok":
        with open(os.path.join(d, key + "_check.txt"), "w") as f:
            f.write(out + err)
    fm = re.search(r"check \(\d+ points per face\): (\d+) faces", out)
    rm = re.search(r"structural regions (\d+)", out)
    size = (int(fm.group(1)), int(rm.group(1)), len(scene.polygons)) if fm and rm else None
    return (outcome, secs, detail, " ".join(cmd), size)


def one_seed(args, seed):
    scene = scenes.generate(seed)
    d = os.path.join(args.out, "seed_%d" % seed)
    shutil.rmtree(d, ignore_errors=True)
    scenes.write(scene, d)
    path = os.path.join(d, "scene.json")
    results = {}
    base = [args.penumbra, "--threads", str(args.threads)]
    if args.snap is not None:
        base += ["--snap", repr(args.snap)]
    for key, extra in (("dm", []), ("dm_split", ["--contact-split", "true"])):
        if key in args.commands:
            results[key] = dm_check(args, base, path, d, scene, extra, key)
    if "solve" in args.commands:
        sol = os.path.join(d, "solve")
        cmd = base + ["solve", path, "--mesh", "dm", "--visibility", "bp", "--samples", "1", "--out", sol]
        rc, out, err, secs = run(cmd, args.timeout)
        outcome = classify_exit(rc) or ("ok" if rc == 0 else "crash")
        detail = ""
        if outcome == "ok":
            try:
                lo, finite = read_ply_radiosity(os.path.join(sol, "solution.ply"))
                stats = json.load(open(os.path.join(sol, "stats.json")))
                emitted = stats["emitted_power"]
                total = stats["total_power"]
                bad = []
                if not finite:
                    bad.append("non-finite radiosity")
                if lo < 0:
                    bad.append("negative radiosity %.3g" % lo)
                for c in range(3):
                    e, t = emitted[c], total[c]
                    # Σ A·B ≥ emitted (B ≥ E on lights, ≥ 0 elsewhere), ≤ emitted / (1 − ρ_max); 1e-6 for
                    # the float sums.
                    if not (t >= e * (1 - 1e-6) and t <= e / (1 - RHO_MAX) * (1 + 1e-6)):
                        bad.append("energy %.6g outside [%.6g, %.6g]" % (t, e, e / (1 - RHO_MAX)))
                        break
                guarded = stats.get("dm_queries", {}).get("inconsistent", 0)
                if guarded:
                    detail = "%d backprojection answers outside [0, F_unoccluded] went to the oracle" % guarded
                inv = stats.get("invariants")
                if inv is not None and not inv.get("ok", True):
                    bad.append("solver invariants: %s" % inv.get("violations"))
                if bad:
                    outcome, detail = "nonsense", "; ".join(bad)
            except Exception as ex:  # a missing or unreadable output is a failure too
                outcome, detail = "crash", "outputs unreadable: %s" % ex
        elif outcome in ("crash", "input"):
            detail = (err.strip().splitlines() or ["rc %s" % rc])[-1][:200] + " (rc %s)" % rc
        if outcome == "ok" and detail:
            outcome = "ok_guarded"
        results["solve"] = (outcome, secs, detail, " ".join(cmd))
    if args.exact_every and seed % args.exact_every == 0 and "solve" in results and results["solve"][0].startswith("ok"):
        # The same scene with QT/exact: a DM/BP solve must not be more than SLOW_FACTOR slower
        sol = os.path.join(d, "solve_exact")
        cmd = base + ["solve", path, "--mesh", "quadtree", "--visibility", "exact", "--samples", "1", "--out", sol]
        rc, out, err, secs = run(cmd, args.timeout)
        outcome = classify_exit(rc) or ("ok" if rc == 0 else "crash")
        ratio = results["solve"][1] / max(secs, 1e-3)
        detail = "DM/BP %.2f s, QT/exact %.2f s: x%.2f" % (results["solve"][1], secs, ratio)
        if outcome == "timeout":
            # The baseline over the time limit: the DM/BP solve, within it, is at most as slow (the ratio is
            # an upper bound), so nothing failed here (seed 0's QT/exact solve takes 55-60 s on a loaded
            # machine, and timed the CI slice out)
            outcome = "ok"
            detail = "DM/BP %.2f s, QT/exact over %.0f s: at most x%.2f" % (results["solve"][1], args.timeout, ratio)
        if outcome == "ok" and ratio > SLOW_FACTOR and results["solve"][1] > 1.0:
            outcome = "slow"
        results["exact"] = (outcome, secs, detail, " ".join(cmd), ratio)
    ok = all(r[0] in ("ok", "ok_guarded") for r in results.values())
    if ok and not args.keep:
        shutil.rmtree(d, ignore_errors=True)
    return seed, scene.features, results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--penumbra", required=True)
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--seed", type=int, action="append", help="only these seeds")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--threads", type=int, default=1, help="--threads of each penumbra run")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--snap", type=float, default=None,
                    help="penumbra's --snap for every run (default: penumbra's own, 1e-6; 0: the input as "
                         "generated, to measure the discontinuity mesh's own robustness to near-coincidences)")
    ap.add_argument("--check", type=int, default=4, help="points per face of dm --check")
    ap.add_argument("--commands", default="dm,solve", help="comma-separated: dm, dm_split, solve")
    ap.add_argument("--out", default="out/stress")
    ap.add_argument("--keep", action="store_true", help="keep the outputs of passing seeds too")
    ap.add_argument("--exact-every", type=int, default=10,
                    help="also solve every K-th seed with QT/exact and compare the times (0: never)")
    ap.add_argument("--max-mismatching", type=int, default=None,
                    help="ratchet: pass when nothing crashes, times out or is nonsense and at most this many "
                         "scenes fail the completeness check")
    args = ap.parse_args()
    args.commands = args.commands.split(",")
    args.penumbra = os.path.abspath(args.penumbra)
    os.makedirs(args.out, exist_ok=True)
    seeds = args.seed or list(range(args.start, args.start + args.count))
    t0 = time.monotonic()
    table = collections.OrderedDict((c, collections.Counter()) for c in args.commands)
    by_feature = collections.defaultdict(collections.Counter)
    failures = []
    guarded = []
    ratios = []
    sizes = []  # (DM faces per polygon, over-splitting = faces / structural regions, seed, faces, polygons)
    times = collections.defaultdict(list)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for seed, features, results in pool.map(lambda s: one_seed(args, s), seeds):
            failed = False
            for c, (outcome, secs, detail, cmd, *extra) in results.items():
                if c == "exact":
                    ratios.append(extra[0])
                if c == "dm" and extra and extra[0]:
                    faces, regions, polygons = extra[0]
                    sizes.append((faces / max(polygons, 1), faces / max(regions, 1), seed, faces, polygons))
                table.setdefault(c, collections.Counter())
                table[c][outcome] += 1
                times[c].append(secs)
                if outcome == "ok_guarded":
                    guarded.append((seed, detail))
                elif outcome != "ok":
                    failed = True
                    failures.append((seed, c, outcome, detail, cmd))
            for f in features:
                by_feature[f]["scenes"] += 1
                by_feature[f]["failed"] += failed
    wall = time.monotonic() - t0
    kinds = ["ok", "ok_guarded", "mismatch", "resolution", "crash", "timeout", "nonsense", "slow", "input"]
    print("stress: %d scenes (seeds %s), %.0f s wall with %d jobs" %
          (len(seeds), "%d..%d" % (seeds[0], seeds[-1]) if not args.seed else seeds, wall, args.jobs))
    print("| command | scenes | " + " | ".join(kinds) + " | median s | max s |")
    print("|---|---:|" + "---:|" * len(kinds) + "---:|---:|")
    for c, counts in table.items():
        ts = sorted(times[c])
        print("| %s | %d | %s | %.2f | %.1f |" % (c, sum(counts.values()), " | ".join(str(counts[k]) for k in kinds),
                                                   ts[len(ts) // 2] if ts else 0, ts[-1] if ts else 0))
    print("\n| feature | scenes | failed |\n|---|---:|---:|")
    for f in sorted(by_feature):
        print("| %s | %d | %d |" % (f, by_feature[f]["scenes"], by_feature[f]["failed"]))
    if ratios:
        ratios.sort()
        print("\nDM/BP time / QT/exact time over %d scenes: median %.2f, max %.2f" %
              (len(ratios), ratios[len(ratios) // 2], ratios[-1]))
    if sizes:
        # Output size (issue 11, item 5): faces per input polygon, and faces per region of constant
        # visibility structure (dm --check's "structural regions"): 1 when the mesh holds exactly what
        # the structure requires
        per = sorted(sizes)
        over = sorted(sizes, key=lambda x: x[1])
        print("\nDM faces per input polygon over %d scenes: median %.1f, max %.1f (seed %d: %d faces, %d polygons); "
              "over-splitting (faces / structural regions): median %.2f, max %.2f (seed %d)" %
              (len(per), per[len(per) // 2][0], per[-1][0], per[-1][2], per[-1][3], per[-1][4],
               over[len(over) // 2][1], over[-1][1], over[-1][2]))
    if guarded:
        print("\nsolves that passed only because DiscontinuityMesh::evaluate sent inconsistent answers to the oracle:")
        for seed, detail in guarded:
            print("  seed %d: %s" % (seed, detail))
    if failures:
        print("\nfailures (reproduce: scripts/stress/run.py --penumbra P --seed S --keep, outputs in %s/seed_S):"
              % args.out)
        for seed, c, outcome, detail, cmd in sorted(failures):
            print("  seed %d %s: %s: %s\n    %s" % (seed, c, outcome, detail, cmd))
    if args.max_mismatching is not None:
        # A ratchet (CI): no crash, timeout, nonsense or refused input at all, and no more scenes whose
        # discontinuity mesh fails the check than the limit (the count when the limit was last lowered)
        mismatching = sum(1 for f in failures if f[2] in ("mismatch", "resolution"))
        others = [f for f in failures if f[2] not in ("mismatch", "resolution")]
        print("\nratchet: %d scenes with a mismatching discontinuity mesh (limit %d), %d other failures"
              % (mismatching, args.max_mismatching, len(others)))
        return 1 if others or mismatching > args.max_mismatching else 0
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
