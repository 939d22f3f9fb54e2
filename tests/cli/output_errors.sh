#!/usr/bin/env bash
# An output that cannot be written is not bad input: exit code 3 (bad input is 2), one line naming the
# path, and no partial file or temporary left behind (every writer goes through core/atomic_file.h).
set -u
. "$(dirname "$0")/lib/prologue.bash"
fail=0
scene="$src/scenes/occluder/occluder.json"
echo "not a folder" > "$work/file"
# --out under a regular file: the folder cannot be created
"$penumbra" solve "$scene" --max-iterations 1 --out "$work/file/solve" 2>"$work/err" >/dev/null
rc=$?
[ $rc -eq 3 ] || { echo "FAIL: solve --out under a file exited $rc (3 expected)"; cat "$work/err"; fail=1; }
grep -q "^$work/file/solve: error: cannot create output folder" "$work/err" || { echo "FAIL: solve's message"; cat "$work/err"; fail=1; }
# A file that cannot be written (its folder is a file): probe --out
printf 'x,y,z,nx,ny,nz\n0,0,0,0,0,1\n' > "$work/points.csv"
"$penumbra" probe "$scene" --points "$work/points.csv" --out "$work/file/probe.csv" 2>"$work/err" >/dev/null
rc=$?
[ $rc -eq 3 ] || { echo "FAIL: probe --out under a file exited $rc (3 expected)"; cat "$work/err"; fail=1; }
grep -q "^$work/file/probe.csv: error: cannot write" "$work/err" || { echo "FAIL: probe's message"; cat "$work/err"; fail=1; }
# The same command with bad input still exits 2
"$penumbra" probe "$work/missing.json" --points "$work/points.csv" --out "$work/file/probe.csv" 2>/dev/null >/dev/null
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: bad input exited $rc (2 expected)"; fail=1; }
# Nothing but the inputs is left in the folder (no temporaries)
left=$(ls -A "$work" | sort | tr '\n' ' ')
[ "$left" = "err file points.csv " ] || { echo "FAIL: left behind: $left"; fail=1; }
[ $fail -eq 0 ] && echo "output errors: exit 3 with the path named (solve, probe), bad input still 2, nothing left behind"
exit $fail
