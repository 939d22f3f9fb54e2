#!/usr/bin/env bash
# Installs the npm tools the tests use into build/npm (not Debian packages): the Khronos glTF validator,
# and three.js, which `penumbra view` copies into its viewer folder.
# Does nothing when present or when npm is absent (the tests that need it are then skipped).
set -euo pipefail
dir="$(cd "$(dirname "$0")/.." && pwd)/build/npm"
[ -f "$dir/node_modules/gltf-validator/index.js" ] && [ -f "$dir/node_modules/three/build/three.module.js" ] && exit 0
command -v npm >/dev/null || { echo "install-npm-tools: npm not found; the glTF validator and viewer tests will be skipped" >&2; exit 0; }
mkdir -p "$dir"
echo "install-npm-tools: npm install gltf-validator three into $dir" >&2
npm install --prefix "$dir" --no-audit --no-fund gltf-validator three@0.187.0 >/dev/null || echo "install-npm-tools: npm install failed; the glTF validator and viewer tests will be skipped" >&2
