#!/bin/bash
# Weak-scaling ladder of the DEM step, for a cluster: the settled bed grows with the rank count
# (GRAINS_PER_RANK grains per rank, the peer benchmark's lattice of NX x 20 x NX/4 sites), one
# `sandflow bench dem` per rung, then a table of the rate per rank, the weak-scaling efficiency
# against one rank (rate per rank at P ranks / rate at 1) and the communication share per step
# (the largest fraction of a rank's time spent in communication: ghost refresh, migration, the
# rebuild vote). Each rung also times its bed on rank 0 alone (its strong-scaling efficiency is
# in the JSON line). The first run of each size settles its bed once and caches it
# (sandflow-bench-dem-*.chk in the working directory).
#
# Knobs (environment): RANKS ("1 2 4 8 16 32"), GRAINS_PER_RANK (20480), STEPS (2000), THREADS
#   (1, OpenMP threads per rank), SANDFLOW (build/sandflow), LAUNCHER ("mpirun": Open MPI's,
#   with MPI_BIND (core); "srun": Slurm's, inside an allocation of max(RANKS) tasks)
# Output: bench/results/dem_weak_<date>.jsonl (one JSON line per rung) and the table.
set -u -o pipefail
source "$(dirname "$0")/lib.sh"
RANKS=${RANKS:-"1 2 4 8 16 32"}
GRAINS_PER_RANK=${GRAINS_PER_RANK:-20480}
STEPS=${STEPS:-2000}
THREADS=${THREADS:-1}
LAUNCHER=${LAUNCHER:-mpirun}
SANDFLOW=$(realpath -m "${SANDFLOW:-$REPO_DIR/build/sandflow}")
OUT=$BENCH_DIR/results/dem_weak_$(date -u +%Y%m%dT%H%M%SZ).jsonl
mkdir -p "$BENCH_DIR/results"

machine_note | tee "$OUT.machine"
for np in $RANKS; do
  grains=$((GRAINS_PER_RANK * np))
  echo "[weak] $np ranks, $grains grains, $THREADS thread(s) per rank" >&2
  OMP_NUM_THREADS=$THREADS launch "$np" "$SANDFLOW" bench dem --grains "$grains" --steps "$STEPS" \
    --threads "$THREADS" 2> /dev/null | tail -1 >> "$OUT" || { echo "[weak] $np ranks failed" >&2; exit 1; }
done

/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
base = None
print(f"{'ranks':>5} {'grains':>9} {'grain-steps/s':>14} {'per rank':>10} {'efficiency':>10} {'comm share':>10}")
for r in rows:
    ranks = r.get("ranks", 1)
    per_rank = r["particle_steps_per_s"] / ranks
    if ranks == 1:
        base = per_rank
    eff = f"{per_rank / base:.3f}" if base else "-"
    print(f"{ranks:>5} {r['grains']:>9} {r['particle_steps_per_s']:>14.4g} {per_rank:>10.4g} {eff:>10} {r.get('comm_share', 0):>10.3f}")
PY
echo "results: $OUT"
