#!/usr/bin/env python3
"""Reduces a failing stress scene to a minimal one: removes polygons (OBJ `o` blocks, the light kept)
one at a time while `penumbra dm SCENE --check K` still fails, until no single removal keeps the
failure. Writes DIR/reduced/scene.{obj,mtl,json} and prints the remaining polygons.

  scripts/stress/reduce.py --penumbra build/release/src/cli/penumbra out/stress/seed_17 [--check 4]
      [--seed S] [--min-area PCT] [--min-df X] [--extra "--contact-split true"] [--match REGEX]

--min-area and --min-df keep the failure being reduced: a removal counts only while the check's mismatched
area stays at least PCT % of the receivers' area and its largest |dF| / F_unoccluded at least X (a big
mismatch otherwise reduces to whatever tiny one the smaller scene has left).
Standard library only.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys


def parse(obj_path):
    header, blocks, cur = [], [], None
    for line in open(obj_path):
        if line.startswith("o "):
            cur = [line]
            blocks.append(cur)
        elif cur is None:
            header.append(line)
        else:
            cur.append(line)
    return header, blocks


def write(directory, src, header, blocks):
    os.makedirs(directory, exist_ok=True)
    out, n = list(header), 0
    for b in blocks:
        verts = [l for l in b if l.startswith("v ")]
        for l in b:
            if l.startswith("f "):
                out.append("f " + " ".join(str(n + 1 + i) for i in range(len(verts))) + "\n")
            else:
                out.append(l)
        n += len(verts)
    open(os.path.join(directory, "scene.obj"), "w").writelines(out)
    for f in ("scene.mtl", "scene.json"):
        shutil.copy(os.path.join(src, f), os.path.join(directory, f))


def fails(args, directory):
    cmd = [args.penumbra, "--threads", "2", "dm", os.path.join(directory, "scene.json"), "--check", str(args.check),
           "--seed", str(args.seed)] + args.extra.split()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        return True
    if args.match:
        # Reduce while the output matches (e.g. a count that must stay above zero), whatever the exit code
        return p.returncode != 2 and re.search(args.match, p.stdout.decode(errors="replace")) is not None
    if p.returncode in (0, 2):
        return False
    if args.min_area > 0 or args.min_df > 0:
        out = p.stdout.decode(errors="replace")
        area = re.search(r"mismatching points \d+ in \d+ faces \(([0-9.e+-]+)% of the area\)", out)
        df = re.search(r"largest \|dF\| / F_unoccluded ([0-9.e+-]+|inf|nan)\)", out)
        if area and float(area.group(1)) < args.min_area:
            return False
        if df and float(df.group(1)) < args.min_df:
            return False
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--penumbra", required=True)
    ap.add_argument("dir")
    ap.add_argument("--check", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--min-area", type=float, default=0, help="mismatched area (%%) a failure must keep")
    ap.add_argument("--extra", default="", help="more options of penumbra dm, e.g. '--contact-split true'")
    ap.add_argument("--match", default=None, help="reduce while dm's output matches this regular expression "
                    "instead of while the check fails")
    ap.add_argument("--min-df", type=float, default=0, help="largest |dF| / F_unoccluded a failure must keep")
    args = ap.parse_args()
    header, blocks = parse(os.path.join(args.dir, "scene.obj"))
    work = os.path.join(args.dir, "reduced")
    write(work, args.dir, header, blocks)
    if not fails(args, work):
        print("the scene does not fail")
        return 1
    changed = True
    while changed:
        changed = False
        i = 0
        while i < len(blocks):
            if blocks[i][0].strip() == "o light":
                i += 1
                continue
            trial = blocks[:i] + blocks[i + 1:]
            write(work, args.dir, header, trial)
            if fails(args, work):
                blocks = trial
                changed = True
                print("removed; %d polygons left" % len(blocks), file=sys.stderr)
            else:
                i += 1
    write(work, args.dir, header, blocks)
    print("".join("".join(b) for b in blocks))
    return 0


if __name__ == "__main__":
    sys.exit(main())
