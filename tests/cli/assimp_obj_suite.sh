#!/usr/bin/env bash
# Debian's assimp-testmodels OBJ suite (/usr/share/assimp/models/OBJ and invalid/; installed by
# scripts/install-deps.sh): every file loads with warnings or fails with one line naming file:line, as
# tabled in docs/real-scenes.md (the table is checked against this list, and this list against the
# package's files); every file that loads solves (quickly: none has a light source, so the
# solver stops at once). Exit 77 (skipped) only when the package is absent.
# Usage: assimp_obj_suite.sh PENUMBRA SOURCE_DIR
set -u
penumbra=$1
src=$2
models=/usr/share/assimp/models
if [ ! -d "$models/OBJ" ]; then
  echo "SKIP: $models/OBJ not found (Debian package assimp-testmodels; scripts/install-deps.sh installs it)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
say() { echo "FAIL $*"; fail=1; }

# file | exit code | polygons (loads) or error line (fails) | warning kinds:count@line, or error text
expected=(
  "OBJ/WusonOBJ.obj|0|3732|no_material:3732@4205,snapped_coordinates:1013@0,no_light:1@0"
  "OBJ/box.obj|0|6|undefined_material:6@23,no_light:1@0"
  "OBJ/box_UTF16BE.obj|0|6|utf16:1@0,undefined_material:6@23,no_light:1@0"
  "OBJ/box_longline.obj|0|6|undefined_material:6@24,repeated_vertex:1@24,no_light:1@0"
  "OBJ/box_mat_with_spaces.obj|0|6|no_light:1@0"
  "OBJ/box_without_lineending.obj|0|6|undefined_material:6@23,no_light:1@0"
  "OBJ/concave_polygon.obj|0|64|repeated_vertex:1@77,no_light:1@0"
  "OBJ/cube_mtllib_after_g.obj|0|12|missing_mtllib:1@2,undefined_material:12@21,no_light:1@0"
  "OBJ/cube_usemtl.obj|0|12|reflectance_clamped:2@3,undefined_material:2@22,no_light:1@0"
  "OBJ/cube_with_vertexcolors.obj|0|12|no_material:12@19,no_light:1@0"
  "OBJ/cube_with_vertexcolors_uni.obj|0|12|no_material:12@19,no_light:1@0"
  "OBJ/empty_mat.obj|0|256|nameless_material:1@3,snapped_coordinates:449@0,no_light:1@0"
  "OBJ/multiple_spaces.obj|0|1|no_material:1@11,no_light:1@0"
  "OBJ/number_formats.obj|2|11|vertex coordinate '3.1+e2' is not a number"
  "OBJ/point_cloud.obj|2|17|the OBJ file has no faces (end of file reached after 3 vertices)"
  "OBJ/regr01.obj|0|2706|zero_area_face:4@2356,snapped_coordinates:2544@0,no_light:1@0"
  "OBJ/regr_3429812.obj|0|4|reflectance_clamped:1@6,non_planar_face:1@8,no_light:1@0"
  "OBJ/space_in_material_name.obj|0|64|repeated_vertex:1@77,no_light:1@0"
  "OBJ/spider.obj|0|1312|repeated_vertex:56@2902,degenerate_face:56@2902,snapped_coordinates:67@0,no_light:1@0"
  "OBJ/testline.obj|2|15|the OBJ file has no faces, only points and lines (the first here)"
  "OBJ/testmixed.obj|0|6|points_and_lines:12@15,undefined_material:6@25,no_light:1@0"
  "OBJ/testpoints.obj|2|15|the OBJ file has no faces, only points and lines (the first here)"
  "invalid/empty.obj|2||the OBJ file is empty"
  "invalid/malformed.obj|2|23|face refers to vertex 12, which does not exist (the file has 8 vertices)"
  "invalid/malformed2.obj|0|5|undefined_material:6@23,degenerate_face:1@23,no_light:1@0"
)
# The table of docs/real-scenes.md says the same, row for row, its summary counts them, and the package
# holds no OBJ file the table misses.
/usr/bin/python3 - "$src/docs/real-scenes.md" "$models" "${expected[@]}" <<'PY' || fail=1
import glob, os, re, sys
doc, models, expected = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = []
for line in open(doc, encoding="utf-8"):
    m = re.match(r"\| `([^`]+)` \| (loads|fails) \|\s*(\d*)\s*\| (.*) \|$", line.strip())
    if not m:
        continue
    file, result, polygons, detail = m.groups()
    if result == "loads":
        kinds = []
        for w in detail.split("; "):
            k = re.fullmatch(r"(\w+): (\d+)(?:, line (\d+))?", w)
            assert k, (file, w)
            kinds.append("%s:%s@%s" % (k.group(1), k.group(2), k.group(3) or 0))
        rows.append("%s|0|%s|%s" % (file, polygons, ",".join(kinds)))
    else:
        k = re.fullmatch(r"(?:line (\d+): |\(no line: [^)]*\) )`(.*)`", detail)
        assert k, (file, detail)
        rows.append("%s|2|%s|%s" % (file, k.group(1) or "", k.group(2)))
bad = 0
for a, b in zip(rows, expected):
    if a != b:
        print("FAIL docs/real-scenes.md: %s\n  the test expects %s" % (a, b)); bad = 1
if len(rows) != len(expected):
    print("FAIL docs/real-scenes.md has %d rows, the test %d" % (len(rows), len(expected))); bad = 1
present = sorted(os.path.relpath(f, models) for f in glob.glob(models + "/OBJ/*.obj") + glob.glob(models + "/invalid/*.obj"))
listed = sorted(e.split("|")[0] for e in expected)
if present != listed:
    print("FAIL the package's OBJ files and the table differ: %s" % sorted(set(present) ^ set(listed))); bad = 1
loads = sum(1 for e in expected if e.split("|")[1] == "0")
summary = "of %d files, **%d load**" % (len(expected), loads)
if summary not in open(doc, encoding="utf-8").read():
    print("FAIL docs/real-scenes.md's summary does not say '%s'" % summary); bad = 1
sys.exit(bad)
PY
for e in "${expected[@]}"; do
  IFS='|' read -r file rc what detail <<<"$e"
  path="$models/$file"
  [ -f "$path" ] || { say "$file: missing from the package"; continue; }
  "$penumbra" info --json "$path" >"$work/info.json" 2>"$work/stderr"
  got=$?
  [ "$got" -eq "$rc" ] || { say "$file: exit code $got, expected $rc: $(head -c 300 "$work/stderr")"; continue; }
  if [ "$rc" -eq 2 ]; then
    n=$(wc -l <"$work/stderr")
    [ "$n" -eq 1 ] || say "$file: $n lines on stderr, expected 1"
    where="$path${what:+:$what}: error: $detail"
    [ "$(cat "$work/stderr")" = "$where" ] || say "$file: '$(cat "$work/stderr")', expected '$where'"
    continue
  fi
  /usr/bin/python3 - "$work/info.json" "$what" "$detail" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
got = ",".join("%s:%d@%d" % (w["kind"], w["count"], w["line"]) for w in j["warnings"])
if j["polygons"] != int(sys.argv[2]) or got != sys.argv[3]:
    print("FAIL %s: %d polygons, warnings %s; expected %s polygons, %s" % (sys.argv[1], j["polygons"], got, sys.argv[2], sys.argv[3]))
    sys.exit(1)
PY
  # It solves, at once (no light source: no links), and says why the result is black.
  out="$work/solve_$(basename "$file" .obj)"
  "$penumbra" solve "$path" --samples 1 --out "$out" >/dev/null 2>"$work/stderr" || { say "$file: solve failed: $(tail -1 "$work/stderr")"; continue; }
  grep -q "warning: no light source" "$work/stderr" || say "$file: solve did not say it has no light source"
  for f in image.png solution.ply solution.glb stats.json; do [ -s "$out/$f" ] || say "$file: solve wrote no $f"; done
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s['links']==0 and s['time_s']['command']<30 else 1)" \
    "$out/stats.json" || say "$file: solve linked pairs or took 30 s or more"
done
[ $fail -eq 0 ] && echo "assimp OBJ suite: ${#expected[@]} files, each loads with its warnings or fails with its one line"
exit $fail
