#!/usr/bin/env bash
# Every bad input of scenes/bad/ gives one line naming file:line, exit code 2, and writes nothing. The
# imperfect ones (non-planar, zero area, repeated vertex, Kd >= 1) are refused with --strict; without it
# they load repaired (tests/cli/tolerant_inputs.sh).
# Usage: bad_inputs.sh PENUMBRA SOURCE_DIR
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0

# input | file:line the message must start with | word the message must contain | global options
cases=(
  "nonplanar.obj|nonplanar.obj:19|not planar|--strict"
  "zero_area.obj|zero_area.obj:18|zero area|--strict"
  "repeated_vertex.obj|repeated_vertex.obj:18|repeats a vertex|--strict"
  "nan_coordinate.obj|nan_coordinate.obj:16|not finite|"
  "inf_coordinate.obj|inf_coordinate.obj:15|not finite|"
  "bad_kd.obj|bad_kd.mtl:10|Kd|--strict"
  "unknown_key.json|unknown_key.json:8|exposre|"
  "bad_json.json|bad_json.json:7|invalid JSON|"
  "missing_obj.json|missing_obj.json:3|does_not_exist.obj|"
  "nan_coordinate.obj|nan_coordinate.obj:16|not finite|--strict"
)
for c in "${cases[@]}"; do
  IFS='|' read -r input where word global <<<"$c"
  for cmd in info "render --direct" solve; do
    out="$work/out_${input}_${cmd%% *}"
    extra=()
    [ "$cmd" = info ] || extra=(--out "$out")
    # shellcheck disable=SC2086
    "$penumbra" $global $cmd "$src/scenes/bad/$input" "${extra[@]}" >"$work/stdout" 2>"$work/stderr"
    rc=$?
    lines=$(wc -l <"$work/stderr")
    msg=$(cat "$work/stderr")
    if [ $rc -ne 2 ]; then echo "FAIL $input ($cmd): exit code $rc, expected 2"; fail=1; fi
    if [ "$lines" -ne 1 ]; then echo "FAIL $input ($cmd): $lines lines on stderr, expected 1: $msg"; fail=1; fi
    case "$msg" in
      *"$where: error: "*"$word"*) ;;
      *) echo "FAIL $input ($cmd): message does not name $where or lacks '$word': $msg"; fail=1 ;;
    esac
    if [ -e "$out" ]; then echo "FAIL $input ($cmd): output folder $out was created"; fail=1; fi
    if [ -s "$work/stdout" ]; then echo "FAIL $input ($cmd): wrote to stdout"; fail=1; fi
  done
done
# view: a folder without solution.glb, or a three.js folder without the module: one line, exit 2, no viewer/
mkdir -p "$work/empty_solve"
for args in "$work/empty_solve" "$work/empty_solve --three $work/no_three"; do
  [ "$args" = "$work/empty_solve" ] || : >"$work/empty_solve/solution.glb"
  # shellcheck disable=SC2086
  "$penumbra" view $args >"$work/stdout" 2>"$work/stderr"
  rc=$?
  lines=$(wc -l <"$work/stderr")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q ": error: " "$work/stderr"; then
    echo "FAIL view $args: exit $rc, stderr: $(cat "$work/stderr")"; fail=1
  fi
  if [ -e "$work/empty_solve/viewer" ]; then echo "FAIL view $args: viewer/ was created"; fail=1; fi
done
[ $fail -eq 0 ] && echo "all bad inputs rejected with file:line, exit code 2, no output"
exit $fail
