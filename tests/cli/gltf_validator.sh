#!/usr/bin/env bash
# solution.glb passes the Khronos glTF validator (npm package gltf-validator) with no error and no
# warning. Skipped (exit 77) when node or the validator is absent: scripts/install-npm-tools.sh installs
# it into build/npm (make test runs it).
# Usage: gltf_validator.sh PENUMBRA SOURCE_DIR
set -u
penumbra=$1
src=$2
validator=""
for d in "${PENUMBRA_NPM_DIR:-}" "$src/build/npm" "$PWD/../npm"; do
  [ -n "$d" ] && [ -f "$d/node_modules/gltf-validator/index.js" ] && { validator="$d/node_modules/gltf-validator"; break; }
done
if ! command -v node >/dev/null || [ -z "$validator" ]; then
  echo "SKIP: node or gltf-validator not found (scripts/install-npm-tools.sh installs it into build/npm)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
for scene in cornell_box/cornell_box.json occluder/occluder.json reading_room/reading_room.json; do
  "$penumbra" solve "$src/scenes/$scene" --max-iterations 2 --samples 1 --out "$work/s" >/dev/null 2>&1 ||
    { echo "FAIL solve $scene"; fail=1; continue; }
  node - "$validator" "$work/s/solution.glb" >"$work/report.json" <<'JS'
const fs = require('fs');
const validator = require(process.argv[2]);
validator.validateBytes(new Uint8Array(fs.readFileSync(process.argv[3])))
  .then(r => console.log(JSON.stringify(r.issues)))
  .catch(e => { console.error(e); process.exit(3); });
JS
  /usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
if r['numErrors'] or r['numWarnings']:
    print('FAIL $scene:', json.dumps(r['messages'][:5])); sys.exit(1)
print('$scene: solution.glb valid (%d infos, %d hints)' % (r['numInfos'], r['numHints']))
" "$work/report.json" || fail=1
done
exit $fail
