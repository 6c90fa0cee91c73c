#!/usr/bin/env bash
# Installs the dependencies, builds blastsim (release preset) and runs the default scene.
# Extra arguments go to the coupler (for example another scene file).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
scene=configs/demo/linear-ode.json
if [ $# -gt 0 ]; then scene="$1"; shift; fi
build/release/bin/coupler "$scene" "$@"
