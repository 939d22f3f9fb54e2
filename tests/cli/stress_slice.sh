#!/usr/bin/env bash
# The stress corpus's CI slice (issue 11): seeds 0..99 of scripts/stress/scenes.py, `dm --check 4` and a
# DM/BP solve of each. A ratchet: nothing may crash, time out (60 s), give negative or non-finite
# radiosity or energy out of bounds, and no more scenes than the limit may fail the completeness check
# (34 of 100 when it was set, 26 after the edge crossings and the oracle's in-plane rule, 21 after one horizon per receiver and the narrow and hidden EEE runs, 18 after the EEE critical parameters, 17 after the EEE tags from centres on the light and the coplanar pairs of edges on the light; lower it as the discontinuity mesh improves, never raise it). Since session 8 the loader snaps
# near-coincident coordinates (--snap, default 1e-6): with it at most 2 scenes may fail (2 when set); and
# the mesh's own robustness is held too, on the scenes as generated (--snap 0, dm only): at most 17.
# Since session 13 also the mesh of the contact-split scenes (dm --contact-split true, as every study
# builds for its exact direct image): at most 2 (seeds 58, 83 when set).
set -euo pipefail
penumbra=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
/usr/bin/python3 "$src/scripts/stress/run.py" --penumbra "$penumbra" --count 100 --jobs 2 --timeout 60 \
  --out "$out" --max-mismatching 2
/usr/bin/python3 "$src/scripts/stress/run.py" --penumbra "$penumbra" --count 100 --jobs 2 --timeout 60 \
  --out "$out/raw" --snap 0 --commands dm --max-mismatching 17
/usr/bin/python3 "$src/scripts/stress/run.py" --penumbra "$penumbra" --count 100 --jobs 2 --timeout 60 \
  --out "$out/split" --commands dm_split --max-mismatching 2
