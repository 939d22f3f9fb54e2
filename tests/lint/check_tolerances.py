#!/usr/bin/env python3
"""ctest `tolerance_lint` (issue 11): no raw epsilon in the geometric code.

Every tolerance of geometry/, visibility/, dm/ and hierarchy/ is named once, with its reason and unit, in
src/geometry/tolerances.h. This fails, naming file and line, on a floating literal below 1e-3 (1e-9,
2.5E-7, 0.0001; coefficients such as 8.75e-01 are not tolerances) in the code of those modules,
comments and string literals excepted. The header itself is exempt. A line that must carry a literal (a
documented option default) says so with a trailing `// lint: literal (reason)`.

  check_tolerances.py SOURCE_DIR            lint the tree
  check_tolerances.py --self-test           show that it catches what it must and passes what it may
Standard library only.
"""
import os
import re
import sys

MODULES = ("geometry", "visibility", "dm", "hierarchy")
EXEMPT = {os.path.join("geometry", "tolerances.h")}
LITERAL = re.compile(r"(?<![\w.])(\d+(?:\.\d*)?|\.\d+)[eE]-\d+|(?<![\w.])0\.000\d*")
ALLOW = "// lint: literal ("


def strip(line, in_block):
    """The code of one line: comments and string/char literals blanked; returns (code, in_block)."""
    out, i, n = [], 0, len(line)
    while i < n:
        if in_block:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out), True
            i, in_block = j + 2, False
            continue
        c = line[i]
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            in_block, i = True, i + 2
            continue
        if c in "\"'":
            j = i + 1
            while j < n and line[j] != c:
                j += 2 if line[j] == "\\" else 1
            out.append(" ")
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out), in_block


def findings(text):
    """(line number, literal) of every raw tolerance in a C++ source text."""
    found, in_block = [], False
    for no, line in enumerate(text.splitlines(), 1):
        code, in_block = strip(line, in_block)
        if ALLOW in line:
            continue
        for m in LITERAL.finditer(code):
            if 0 < float(m.group(0)) < 1e-3:
                found.append((no, m.group(0)))
    return found


def self_test():
    bad = ["x <= 1e-9 * s;", "if (d < 2.5E-7) f();", "a = 0.0001;", "b = .5e-3;"]
    good = ["x <= tol::kTouch * s;  // 1e-13", "p = -8.750608600031904122785e-01;", "/* 1e-9 */ y = 2;", 'printf("%g 1e-9");', "z = 1e3;",
            "w = 0.5;", "v = 1e-9;  // lint: literal (an option default)", "k = x1e-9;"]
    ok = True
    for s in bad:
        if not findings(s):
            print("self-test: missed", s)
            ok = False
    for s in good:
        if findings(s):
            print("self-test: false alarm on", s)
            ok = False
    if findings("/* start\n 1e-9 \n end */ q = 1;"):
        print("self-test: false alarm in a block comment")
        ok = False
    print("self-test", "passed" if ok else "FAILED")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.join(sys.argv[1], "src")
    bad = 0
    for module in MODULES:
        for dirpath, _, files in os.walk(os.path.join(root, module)):
            for f in sorted(files):
                if not f.endswith((".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, f)
                rel = os.path.relpath(path, root)
                if rel in EXEMPT:
                    continue
                with open(path, encoding="utf-8") as fh:
                    for no, lit in findings(fh.read()):
                        print(f"src/{rel}:{no}: raw tolerance {lit}: name it in src/geometry/tolerances.h")
                        bad += 1
    if bad:
        print(f"tolerance_lint: {bad} raw tolerance literal(s)")
        return 1
    print("tolerance_lint: no raw tolerance in " + ", ".join(MODULES))
    return 0


if __name__ == "__main__":
    sys.exit(main())
