#!/usr/bin/env python3
"""The scaling benchmark of issue 15 (item 4): offices of increasing size through `penumbra`.

    python3 bench/scaling.py --sizes 1000,5000,10000 --configs qt_rt --threads 2 [--speedup] [--timeout 300]

For each target size it generates an office (bench/office/generate.py, one light per cell unless
--lights room), runs each configuration once and prints wall time, CPU time (user + system of the
child), leaves, links and peak memory (the child's ru_maxrss, from os.wait4), then the growth exponent of
each configuration's wall time, solver time (stats.json's time_s.total), CPU time, links and memory against the polygon count (least squares on the
logarithms). --speedup runs the smallest size with --threads 1 as well and prints the 1 → N thread
speed-up of the wall time. Configurations: qt_rt (`solve --mesh quadtree --visibility rays`), dm
(`penumbra dm`), dm_bp (`solve --mesh dm --visibility bp`); --extra passes further options to `solve`
(e.g. "--clustering on"). A run over --timeout seconds is killed and reported as such. --json FILE keeps
the rows. Standard library only.
"""

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

CONFIGS = {
    "qt_rt": ["solve", "--mesh", "quadtree", "--visibility", "rays"],
    "dm": ["dm"],
    "dm_bp": ["solve", "--mesh", "dm", "--visibility", "bp"],
}


def run(cmd, timeout):
    """Runs cmd; returns (exit code or None on timeout, wall s, cpu s, peak RSS MB)."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    deadline = start + timeout
    while True:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline:
            os.killpg(proc.pid, signal.SIGKILL)
            pid, status, ru = os.wait4(proc.pid, 0)
            return None, time.monotonic() - start, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0
        time.sleep(0.05)
    wall = time.monotonic() - start
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.stderr.write(proc.stderr.read().decode(errors="replace")[-2000:])
    return code, wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0


def count_polygons(obj):
    with open(obj) as f:
        return sum(1 for line in f if line.startswith("f "))


def fit(xs, ys):
    """Slope of log y against log x (least squares), or None with fewer than two usable points."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def one(penumbra, config, scene, threads, timeout, extra, workdir):
    out = tempfile.mkdtemp(prefix=config + "_", dir=workdir)
    cmd = [penumbra, "--threads", str(threads)] + CONFIGS[config] + [scene, "--out", out]
    if config != "dm":
        cmd += ["--samples", "1"] + extra  # the images are not what is measured
    code, wall, cpu, rss = run(cmd, timeout)
    row = {"config": config, "threads": threads, "wall_s": wall, "cpu_s": cpu, "peak_mb": rss,
           "status": "timeout" if code is None else ("ok" if code == 0 else "exit %d" % code)}
    stats = os.path.join(out, "dm_stats.json" if config == "dm" else "stats.json")
    if code == 0 and os.path.exists(stats):
        with open(stats) as f:
            s = json.load(f)
        if config == "dm":
            row["faces"] = s.get("faces") or s.get("total", {}).get("faces")
        else:
            row.update(leaves=s.get("leaves"), links=(s.get("links") or 0) + (s.get("cluster_links") or 0),
                       iterations=s.get("iterations"), solver_s=s.get("time_s", {}).get("total"),
                       initial_linking_s=s.get("time_s", {}).get("initial_linking"),
                       peak_mb_self=s.get("peak_memory_mb"))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1000,5000,10000", help="target polygon counts")
    ap.add_argument("--configs", default="qt_rt", help="comma-separated: " + ", ".join(CONFIGS))
    ap.add_argument("--lights", choices=["cell", "room"], default="cell")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--speedup", action="store_true", help="also run the smallest size on 1 thread")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--extra", default="", help="further options for solve, e.g. '--clustering on'")
    ap.add_argument("--penumbra", default=os.path.join(ROOT, "build/release/src/cli/penumbra"))
    ap.add_argument("--json", help="write the rows here")
    a = ap.parse_args()
    workdir = tempfile.mkdtemp(prefix="penumbra_scaling_")
    sizes = [int(s) for s in a.sizes.split(",")]
    configs = a.configs.split(",")
    extra = a.extra.split()
    rows = []
    print("%-6s %7s %3s %9s %9s %9s %9s %11s %9s %8s" %
          ("config", "polys", "thr", "wall s", "solver s", "cpu s", "peak MB", "links", "leaves", "status"))
    for target in sizes:
        scene_dir = os.path.join(workdir, "office_%d" % target)
        subprocess.run([sys.executable, os.path.join(HERE, "office/generate.py"), "--polygons", str(target),
                        "--lights", a.lights, "--seed", str(a.seed), "--out", scene_dir],
                       check=True, stdout=subprocess.DEVNULL)
        scene = os.path.join(scene_dir, "office.json")
        polys = count_polygons(os.path.join(scene_dir, "office.obj"))
        thread_list = [a.threads] + ([1] if a.speedup and target == sizes[0] and a.threads != 1 else [])
        for config in configs:
            for threads in thread_list:
                row = one(a.penumbra, config, scene, threads, a.timeout, extra, workdir)
                row["polygons"] = polys
                rows.append(row)
                solver_s = row.get("solver_s")
                print("%-6s %7d %3d %9.2f %9s %9.2f %9.0f %11s %9s %8s" %
                      (config, polys, threads, row["wall_s"], "-" if solver_s is None else "%.2f" % solver_s,
                       row["cpu_s"], row["peak_mb"],
                       row.get("links", "-"), row.get("leaves", row.get("faces", "-")), row["status"]), flush=True)
    print()
    for config in configs:
        ok = [r for r in rows if r["config"] == config and r["threads"] == a.threads and r["status"] == "ok"]
        xs = [r["polygons"] for r in ok]
        parts = []
        for key in ("wall_s", "solver_s", "cpu_s", "links", "leaves", "peak_mb"):
            e = fit(xs, [r.get(key) for r in ok])
            if e is not None:
                parts.append("%s N^%.2f" % (key, e))
        print("%-6s growth: %s" % (config, ", ".join(parts) if parts else "(fewer than two runs)"))
        one_t = [r for r in rows if r["config"] == config and r["threads"] == 1 and r["status"] == "ok"]
        if one_t and a.threads != 1:
            many = [r for r in ok if r["polygons"] == one_t[0]["polygons"]]
            if many:
                print("%-6s speed-up 1 -> %d threads at %d polygons: %.2fx (wall)" %
                      (config, a.threads, one_t[0]["polygons"], one_t[0]["wall_s"] / many[0]["wall_s"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
