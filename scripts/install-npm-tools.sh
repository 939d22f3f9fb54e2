#!/usr/bin/env bash
# Installs the npm tools the tests use into build/npm (not a Debian package): the Khronos glTF validator.
# Does nothing when present or when npm is absent (the tests that need it are then skipped).
set -euo pipefail
dir="$(cd "$(dirname "$0")/.." && pwd)/build/npm"
[ -f "$dir/node_modules/gltf-validator/index.js" ] && exit 0
command -v npm >/dev/null || { echo "install-npm-tools: npm not found; the glTF validator test will be skipped" >&2; exit 0; }
mkdir -p "$dir"
echo "install-npm-tools: npm install gltf-validator into $dir" >&2
npm install --prefix "$dir" --no-audit --no-fund gltf-validator >/dev/null || echo "install-npm-tools: npm install failed; the glTF validator test will be skipped" >&2
