#!/usr/bin/env bash
# penumbra reference: its outputs (image.exr/png, sigma.exr, reference.json with the batch figures), the
# same bytes on 1 and 2 threads (--threads after the subcommand too), another seed differs, --target-error
# stops once reached, and a bad camera name is exit code 2 with nothing written. A 32×32 view of the
# Cornell box so that it takes a fraction of a second.
# Usage: reference_outputs.sh PENUMBRA SOURCE_DIR
set -eu
. "$(dirname "$0")/lib/prologue.bash"
cat >"$work/small.json" <<JSON
{"obj": "$src/scenes/cornell_box/cornell_box.obj",
 "cameras": [{"name": "main", "position": [0.278, 0.273, -0.8], "look_at": [0.278, 0.273, 0.2796],
              "up": [0.0, 1.0, 0.0], "fov_y_deg": 39.3076, "width": 32, "height": 32}],
 "exposure": 1.5}
JSON
fail=0
"$penumbra" reference "$work/small.json" --spp 16 --batches 4 --out "$work/a" --threads 1 2>/dev/null
"$penumbra" --threads 2 reference "$work/small.json" --spp 16 --batches 4 --out "$work/b" 2>/dev/null
"$penumbra" reference "$work/small.json" --spp 16 --batches 4 --seed 9 --out "$work/c" 2>/dev/null
for f in image.exr image.png sigma.exr reference.json; do
  [ -s "$work/a/$f" ] || { echo "FAIL: $f missing"; fail=1; }
done
for f in image.exr sigma.exr; do
  cmp -s "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs between 1 and 2 threads"; fail=1; }
done
cmp -s "$work/a/image.exr" "$work/c/image.exr" && { echo "FAIL: another seed gave the same image"; fail=1; }
/usr/bin/python3 - "$work/a/reference.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
ok = j["spp"] == 16 and j["batches"] == 4 and j["samples_per_batch"] == 4 and j["width"] == 32
ok = ok and j["sigma_E"] > 0 and j["sigma_E_split"] > 0 and 0 < j["sigma_relative_l2"] < 1 and j["rays"] > 0
if not ok:
    print("FAIL: reference.json", j)
sys.exit(0 if ok else 1)
PY
# --target-error: more batches than the minimum, and the target met
"$penumbra" reference "$work/small.json" --target-error 4 --batch-spp 4 --batches 4 --out "$work/t" 2>/dev/null
/usr/bin/python3 - "$work/t/reference.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
ok = j["target_reached"] and j["sigma_E"] <= 4 and j["batches"] > 4 and j["spp"] == 4 * j["batches"]
if not ok:
    print("FAIL: --target-error", j)
sys.exit(0 if ok else 1)
PY
# Bad input: exit 2, no output folder
set +e
"$penumbra" reference "$work/small.json" --camera nope --out "$work/bad" 2>/dev/null
code=$?
set -e
[ $code -eq 2 ] || { echo "FAIL: unknown camera gave exit code $code"; fail=1; }
[ -e "$work/bad" ] && { echo "FAIL: output written for bad input"; fail=1; }
[ $fail -eq 0 ] && echo "reference outputs, thread independence, seeds, target error and bad input as expected"
exit $fail
