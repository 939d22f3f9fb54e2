#!/usr/bin/env bash
# Tolerant loading from the command line: imperfect input loads repaired with one warning line per kind
# (count, file:line), also in `info --json` and in solve's stats.json; malformed numbers are errors
# (exit 2, one line, nothing written); --strict (global, before the command) refuses repairs.
# Usage: tolerant_inputs.sh PENUMBRA SOURCE_DIR
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
say() { echo "FAIL $*"; fail=1; }

# 1. The repairable files of scenes/bad/ load, with exactly one warning line naming file:line.
for c in "nonplanar.obj|nonplanar.obj:19|not planar" "zero_area.obj|zero_area.obj:18|zero area" \
         "repeated_vertex.obj|repeated_vertex.obj:18|repeats a vertex" "bad_kd.obj|bad_kd.mtl:10|clamped to 0.95"; do
  IFS='|' read -r input where word <<<"$c"
  "$penumbra" render "$src/scenes/bad/$input" --direct --samples 1 --out "$work/r_$input" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  [ $rc -eq 0 ] || say "$input: exit code $rc, expected 0: $(cat "$work/stderr")"
  n=$(grep -c ': warning: ' "$work/stderr")
  [ "$n" -eq 1 ] || say "$input: $n warning lines, expected 1: $(cat "$work/stderr")"
  grep -q "$where: warning: 1 .*$word" "$work/stderr" || say "$input: no warning '$where: warning: 1 ...$word': $(cat "$work/stderr")"
  [ -s "$work/r_$input/image.png" ] || say "$input: no image written"
done

# 2. The same in info --json (kind, count, line) and in stats.json of solve.
"$penumbra" info --json "$src/scenes/bad/repeated_vertex.obj" >"$work/info.json" 2>"$work/stderr" || say "info --json failed"
/usr/bin/python3 - "$work/info.json" <<'PY' || fail=1
import json, sys
w = json.load(open(sys.argv[1]))["warnings"]
ok = [x for x in w if x["kind"] == "repeated_vertex" and x["count"] == 1 and x["line"] == 18]
if not ok: print("FAIL info --json warnings:", w); sys.exit(1)
PY
"$penumbra" solve "$src/scenes/bad/zero_area.obj" --max-iterations 2 --out "$work/solve" >/dev/null 2>"$work/stderr" || say "solve zero_area.obj failed: $(cat "$work/stderr")"
/usr/bin/python3 - "$work/solve/stats.json" <<'PY' || fail=1
import json, sys
w = json.load(open(sys.argv[1]))["load_warnings"]
if not [x for x in w if x["kind"] == "zero_area_face" and x["count"] == 1 and x["line"] == 18]:
    print("FAIL stats.json load_warnings:", w); sys.exit(1)
PY

# 3. Issue 11, reproduction 3: an OBJ with old-Mac CR-only line ends aborted every command with an
# internal CHECK failure (exit 134). Now it loads like its LF original, in every command.
tr '\n' '\r' <"$src/scenes/bad/nonplanar.obj" >"$work/cr_only.obj"
cp "$src/scenes/bad/common.mtl" "$work/common.mtl"
for cmd in info "render --direct --samples 1" "solve --max-iterations 1" "dm"; do
  # shellcheck disable=SC2086
  "$penumbra" --strict $cmd "$work/cr_only.obj" --out "$work/cr_${cmd%% *}" >/dev/null 2>"$work/stderr"
  rc=$?
  [ "$cmd" = info ] && { "$penumbra" --strict info "$work/cr_only.obj" >/dev/null 2>"$work/stderr"; rc=$?; }
  # --strict: the CR file must give the same refusal at the same line as the LF file (not an abort).
  [ $rc -eq 2 ] || say "CR-only ($cmd): exit code $rc, expected 2 (strict refusal): $(cat "$work/stderr")"
  grep -q "cr_only.obj:19: error: face is not planar" "$work/stderr" || say "CR-only ($cmd): $(cat "$work/stderr")"
  "$penumbra" info "$work/cr_only.obj" >/dev/null 2>&1 || say "CR-only info (tolerant) failed"
done

# 4. Malformed numbers and options: one line, exit 2, nothing written.
printf 'v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nf 5 6 7 4294967301\n' >"$work/wrap.obj"
printf 'v 0 0 0\nv 1 0 0\nv 1e150 0 1\nf 1 2 3\n' >"$work/huge.obj"
printf '{\n  "obj": "wrap.obj",\n  "exposure": 1e400\n}\n' >"$work/exposure.json"
for c in "solve $work/wrap.obj|wrap.obj:8: error: " "solve $work/huge.obj|huge.obj:3: error: " \
         "solve $work/exposure.json|exposure.json:3: error: " \
         "solve $src/scenes/occluder/occluder.json --tolerance nan|nan" \
         "solve $src/scenes/occluder/occluder.json --min-area nan|nan" \
         "solve $src/scenes/occluder/occluder.json --bf-eps nan|nan" \
         "solve $src/scenes/occluder/occluder.json --bf-eps inf|--bf-eps: 'inf' is not a finite number" \
         "solve $src/scenes/occluder/occluder.json --min-area -1|--min-area: '-1' is not positive" \
         "solve $src/scenes/occluder/occluder.json --seed 99999999999999999999999|out of range"; do
  IFS='|' read -r args want <<<"$c"
  # shellcheck disable=SC2086
  "$penumbra" $args --out "$work/bad_out" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  [ $rc -eq 2 ] || say "'$args': exit code $rc, expected 2"
  grep -q -- "$want" "$work/stderr" || say "'$args': message lacks '$want': $(cat "$work/stderr")"
  [ -e "$work/bad_out" ] && { say "'$args': output written"; rm -rf "$work/bad_out"; }
done

# 5. A scene without a light solves at once (no linking of every pair) and says so.
printf 'v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\nf 5 8 7 6\n' >"$work/dark.obj"
"$penumbra" solve "$work/dark.obj" --out "$work/dark" >/dev/null 2>"$work/stderr" || say "solve without light failed"
grep -q "no light source" "$work/stderr" || say "no 'no light source' message: $(cat "$work/stderr")"
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s['links']==0 else 1)" \
  "$work/dark/stats.json" || say "solve without light made links"

# 6. The scene file lights it without editing any MTL: 1790 lm at 179 lm/W is 10 W (emitted_power), and
# the floor below receives light.
printf 'o lamp\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\no floor\nv 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nf 5 6 7 8\n' >"$work/lamp.obj"
printf '{\n  "obj": "lamp.obj",\n  "objects": {"lamp": {"flux": 1790}},\n  "materials": {"(default grey)": {"reflectance": 0.8}}\n}\n' >"$work/lamp.json"
"$penumbra" solve "$work/lamp.json" --samples 1 --out "$work/lamp" >/dev/null 2>"$work/stderr" || say "solve lamp.json failed: $(cat "$work/stderr")"
grep -q "warning" "$work/stderr" && grep -q "no light" "$work/stderr" && say "lamp.json: still no light: $(cat "$work/stderr")"
/usr/bin/python3 - "$work/lamp/stats.json" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
e, t = s["emitted_power"], s["total_power"]
# Emitted 10 W per channel; the floor (Kd 0.8, form factor ~0.2 to the lamp) adds ~1.6 W reflected.
if abs(e[0] - 10) > 1e-9 or not (t[0] - e[0] > 0.5):
    print("FAIL lamp.json: emitted_power", e, "total_power", t); sys.exit(1)
PY

[ $fail -eq 0 ] && echo "tolerant loading: repairs warned once per kind, malformed numbers refused, --strict refuses"
exit $fail
