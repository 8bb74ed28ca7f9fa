#!/usr/bin/env bash
# Sets up sandflow (Debian packages, build) and runs the second demo: a dry grain avalanche
# (the paper's appendix test, reduced so it finishes in a few minutes on 2 cores). Leaves the
# run in runs/avalanche_demo/ with its figures in runs/avalanche_demo/figures/ and prints the
# repose angle.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${SANDFLOW_BUILD:-$here/build}
"$here/scripts/setup.sh"
cd "$here"
run=runs/avalanche_demo
"$build/sandflow" run cases/avalanche_demo.toml --out "$run" --overwrite
"$build/sandflow" analyze repose "$run"
/usr/bin/python3 scripts/plot_avalanche.py "$run"
echo "figures: $(ls "$run"/figures/*.png | tr '\n' ' ')"
