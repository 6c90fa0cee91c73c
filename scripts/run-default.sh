#!/usr/bin/env bash
# Installs the dependencies, builds blastsim (release preset: the coupler, both solvers and the
# participant library, not the tests; docs/CONTRIBUTING.md, "Build and test") and runs the
# default scene: the paper's Example 2 on G-mesh 3 (configs/examples/example2-gmesh3.json:
# 1 x 1 m rock block, 0.33 m hole of ANFO, Rankine fracture and contact, 1 ms, rock elements
# of 0.01 m), then draws its plots into results/<scene name>/plots/.
# Extra arguments: another scene file, then options for the coupler.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
scene=configs/examples/example2-gmesh3.json
if [ $# -gt 0 ]; then scene="$1"; shift; fi
build/release/bin/coupler "$scene" "$@"
results=$(build/release/bin/coupler --print-config "$scene" | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)["scene"]
print(s["output"]["folder"] or "results/" + s["name"])')
if [ -f "$results/histories.csv" ]; then
  /usr/bin/python3 scripts/plot_results.py "$results" || echo "run-default: the plots failed (the run's results are in $results)"
fi
