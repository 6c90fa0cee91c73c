#!/usr/bin/env bash
# Installs the dependencies, builds blastsim (development preset: asserts on, warnings as
# errors) and runs the whole test suite. This is the README's test command and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset dev
cmake --build --preset dev -j "$(nproc)"
ctest --preset dev "$@"
