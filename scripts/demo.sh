#!/usr/bin/env bash
# Sets up sandflow (Debian packages, build) and runs the demo case: a reduced bedform channel
# (cases/demo.toml: the paper's Case 3 flow and grains on a 40 x 33 x 6 d_p box, about 2,600
# grains) through its three stages: the grains settle, the water flows over the frozen bed, the
# grains are released. A few minutes on 2 cores. Leaves the run in runs/demo/ with its figures in
# runs/demo/figures/ (space-time diagram of the bed, particle flux over time, grains coloured by
# speed) and the bedform analysis in runs/demo/analysis/ (`sandflow analyze bedforms`: the
# summary table and its figures). The dry avalanche is the second demo: scripts/demo_avalanche.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${SANDFLOW_BUILD:-$here/build}
"$here/scripts/setup.sh"
cd "$here"
run=runs/demo
"$build/sandflow" run cases/demo.toml --out "$run" --overwrite
/usr/bin/python3 scripts/plot_coupled.py "$run"
"$build/sandflow" analyze bedforms "$run"
echo "figures: $(ls "$run"/figures/*.png "$run"/analysis/figures/*.png | tr '\n' ' ')"
