#!/usr/bin/env bash
# Two builds of sandflow on the same bed, back to back, many times: the ratio of their DEM rates
# on a machine whose speed drifts (a shared VM). Each round runs both (their order alternating),
# so a slow spell slows both members of a pair; the median of the per-pair ratios is the figure
# to quote, the spread says how much to trust it, and the best rates are the quietest moments.
#
#   bash bench/dem_ab.sh BUILD_A BUILD_B
#
# Knobs: ROUNDS (10), GRAINS (20480: a bed of bench/dem_peers.sh, made by it), NSTEP (1000),
# THREADS (1), EXTRA (more `bench dem` options, e.g. "--model hertz_mindlin").
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
[ $# -eq 2 ] || { echo "usage: $0 BUILD_A BUILD_B (two sandflow executables)" >&2; exit 2; }
A=$1 B=$2
ROUNDS=${ROUNDS:-10} GRAINS=${GRAINS:-20480} NSTEP=${NSTEP:-1000} THREADS=${THREADS:-1}
BED="$REPO_DIR/bench/work/dem/bed$GRAINS.data"
[ -f "$BED" ] || { echo "no $BED: make it with SIZES=$GRAINS bash bench/dem_peers.sh" >&2; exit 2; }

rate() {
  # shellcheck disable=SC2086  # EXTRA is a list of options
  "$1" bench dem --bed "$BED" --steps "$NSTEP" --threads "$THREADS" ${EXTRA:-} 2>&1 |
    grep -o '"particle_steps_per_s":[0-9.e+]*' | cut -d: -f2 || true  # checked by the caller
}

pairs=$(mktemp)
trap 'rm -f "$pairs"' EXIT
for r in $(seq "$ROUNDS"); do
  if [ $((r % 2)) -eq 1 ]; then a=$(rate "$A"); b=$(rate "$B"); else b=$(rate "$B"); a=$(rate "$A"); fi
  [ -n "$a" ] && [ -n "$b" ] || { echo "round $r: a build printed no rate" >&2; exit 1; }
  echo "round $r: A $a B $b"
  echo "$a $b" >> "$pairs"
done
machine_note
# Median and range of the per-pair ratios (mawk has no sort: sort(1) orders them).
awk '{ printf "%.6f\n", $2 / $1 }' "$pairs" | sort -g |
  awk -v g="$GRAINS" -v t="$THREADS" -v best="$(awk '$1 > a { a = $1 } $2 > b { b = $2 } END { print a, b }' "$pairs")" '
    { q[NR] = $1 }
    END {
      split(best, m, " ")
      med = NR % 2 ? q[(NR + 1) / 2] : (q[NR / 2] + q[NR / 2 + 1]) / 2
      printf "grains %d, threads %d, %d pairs: B/A median %.3f (range %.3f-%.3f); best rates A %.3e, B %.3e (ratio %.3f)\n",
             g, t, NR, med, q[1], q[NR], m[1], m[2], m[2] / m[1]
    }'
