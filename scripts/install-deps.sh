#!/usr/bin/env bash
# Installs the Debian 12 packages Penumbra builds against. Does nothing when they are all present.
# Usage: scripts/install-deps.sh   (uses sudo when not root)
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config python3
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libtinygltf-dev nlohmann-json3-dev libcli11-dev libstb-dev
  libopenexr-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  assimp-testmodels
  chromium-headless-shell
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
