#!/usr/bin/env bash
# `sandflow run` on 2 ranks, stopped halfway, `sandflow restart` on 3 ranks to the end, against
# the same run on one rank without mpirun: the same run directory (files and snapshot numbering),
# diagnostics.csv (and bed_surface.csv) equal to round-off (1e-9 relative or absolute; measured ~1e-12 for the channel,
# ~1e-15 for grains, whose trajectories are the one-rank ones to the bit).
# Usage: run_restart.sh SANDFLOW MPIEXEC WORK_DIR CASE STEPS FIRST [--set key=value ...]
# (STEPS in all, the first FIRST of them before the restart)
set -euo pipefail
exe=$1 mpiexec=$2 work=$3 case=$4 steps=$5 half=$6
shift 6
sets=("$@")
rm -rf "$work"
mkdir -p "$work"
"$exe" run "$case" --out "$work/one" "${sets[@]}" --set run.max_steps=$steps > "$work/one.log"
"$mpiexec" -np 2 --oversubscribe "$exe" run "$case" --out "$work/many" \
  "${sets[@]}" --set run.max_steps=$half > "$work/many.log"
"$mpiexec" -np 3 --oversubscribe "$exe" restart "$work/many" --set run.max_steps=$((steps - half)) \
  > "$work/restart.log"
listing() { (cd "$1" && find snapshots checkpoints -type f | sort); }
if ! diff <(listing "$work/one") <(listing "$work/many"); then
  echo "the run directories hold different files"; exit 1
fi
for index in "$work"/one/snapshots/*.xmf; do cmp "$index" "$work/many/snapshots/$(basename "$index")"; done
for table in diagnostics.csv bed_surface.csv; do
  [ -f "$work/one/$table" ] || continue
  python3 - "$work/one/$table" "$work/many/$table" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
assert a[0] == b[0], (a[0], b[0])
assert len(a) == len(b), f"{len(a)} rows against {len(b)}"
worst = 0.0
for ra, rb in zip(a[1:], b[1:]):
    for name, x, y in zip(a[0], ra, rb):
        x, y = float(x), float(y)
        d = abs(x - y) / max(1.0, abs(x))
        worst = max(worst, d)
        assert d <= 1e-9, f"{name}: {x} against {y}"
print(f"{sys.argv[1].split('/')[-1]}: {len(a) - 1} rows, largest difference {worst:.2e}")
PY
done
