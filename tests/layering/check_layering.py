#!/usr/bin/env python3
"""The layering test: src/layering.txt declares which module may use which; this checks the tree against it.

usage: check_layering.py SOURCE_DIR LINK_FILE
  SOURCE_DIR  the project root (src/, tests/)
  LINK_FILE   written by src/CMakeLists.txt at generate time: one line per module, "module: lib lib ..."
              (the LINK_LIBRARIES of its library target)

Checks, each violation printed as file:line or target: message, exit 1 if any:
  - the declaration: every src/ folder declared, every dependency a declared module listed above it;
  - #include "m/..." in src/<module>/ and tests/<module>/ only for m = module, a declared dependency
    (tests also their support/ folder);
  - every penumbra_<m> link library of a module's target a declared dependency;
  - the `external` lines: third-party include prefixes only in the modules named (and only in .cpp files
    when marked `cpp`).
Standard library only (Debian's /usr/bin/python3).
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def parse_declaration(path):
    order, deps, externals, errors = [], {}, [], []
    with open(path, encoding="utf-8") as f:
        for lineno, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            where = f"{path}:{lineno}"
            if line.startswith("external "):
                head, _, rest = line[len("external "):].partition(":")
                words = rest.split()
                externals.append((head.strip(), set(w for w in words if w != "cpp"), "cpp" in words, where))
                continue
            name, sep, rest = line.partition(":")
            name = name.strip()
            if not sep or not re.fullmatch(r"[a-z_]+", name):
                errors.append(f"{where}: cannot read '{raw.rstrip()}'")
                continue
            for d in rest.split():
                if d not in deps:
                    errors.append(f"{where}: {name} may use '{d}', which is not a module declared above it")
            deps[name] = set(rest.split())
            order.append(name)
    for _, mods, _, where in externals:
        for m in mods:
            if m not in deps:
                errors.append(f"{where}: unknown module '{m}'")
    return order, deps, externals, errors


def sources(folder):
    for root, _, files in os.walk(folder):
        for name in sorted(files):
            if name.endswith((".h", ".cpp")):
                yield os.path.join(root, name)


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield lineno, m.group(1), m.group(2)


def check_includes(root, order, deps, externals):
    errors = []
    modules = set(order)
    for folder in ("src", "tests"):
        for module in order:
            base = os.path.join(root, folder, module)
            if not os.path.isdir(base):
                continue
            allowed = deps[module] | {module} | ({"support"} if folder == "tests" else set())
            for path in sources(base):
                rel = os.path.relpath(path, root)
                for lineno, kind, target in includes(path):
                    first = target.split("/", 1)[0]
                    if kind == '"' and "/" in target and first in modules | {"support"} and first not in allowed:
                        errors.append(f"{rel}:{lineno}: {module} includes \"{target}\": {module} may not use {first}"
                                      f" (src/layering.txt)")
                    for prefix, mods, cpp_only, _ in externals:
                        if first != prefix:
                            continue
                        if module not in mods:
                            errors.append(f"{rel}:{lineno}: {module} includes <{target}>: {prefix} is for "
                                          f"{', '.join(sorted(mods))} only (src/layering.txt)")
                        elif cpp_only and folder == "src" and path.endswith(".h"):
                            errors.append(f"{rel}:{lineno}: the header includes <{target}>: {prefix} only in .cpp "
                                          f"files (src/layering.txt)")
    return errors


def check_links(link_file, order, deps):
    errors, seen = [], set()
    with open(link_file, encoding="utf-8") as f:
        for line in f:
            module, _, libs = line.partition(":")
            module = module.strip()
            if not module:
                continue
            seen.add(module)
            for lib in libs.split():
                m = re.fullmatch(r"(?:\$<LINK_ONLY:)?penumbra_([a-z_]+)>?", lib)
                if not m or m.group(1) in ("options", "warnings", "sanitizers"):
                    continue
                if m.group(1) not in deps.get(module, set()):
                    errors.append(f"target of {module}: links penumbra_{m.group(1)}: {module} may not use "
                                  f"{m.group(1)} (src/layering.txt)")
    for module in order:
        if module not in seen:
            errors.append(f"{link_file}: no link libraries recorded for module {module}")
    return errors


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    root, link_file = sys.argv[1], sys.argv[2]
    order, deps, externals, errors = parse_declaration(os.path.join(root, "src", "layering.txt"))
    for name in sorted(os.listdir(os.path.join(root, "src"))):
        if os.path.isdir(os.path.join(root, "src", name)) and name not in deps:
            errors.append(f"src/{name}/: a module not declared in src/layering.txt")
    errors += check_includes(root, order, deps, externals)
    errors += check_links(link_file, order, deps)
    for e in errors:
        print(e)
    print(f"layering: {len(order)} modules, {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
