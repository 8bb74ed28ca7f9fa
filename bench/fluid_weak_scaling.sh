#!/bin/bash
# Weak-scaling ladder of the fluid step, for a cluster: the mesh grows with the rank count
# (NX x NY fixed, NZ_PER_RANK z planes per rank: each rank keeps the same slab), one
# `sandflow bench fluid` per rung, then a table of the rate per rank, the weak-scaling
# efficiency against one rank (rate per rank at P ranks / rate at 1) and the communication
# share per step (the largest fraction of a rank's step spent in communication).
#
# Knobs (environment): RANKS ("1 2 4 8 16 32"), NX (120), NY (140), NZ_PER_RANK (8), STEPS (20),
#   THREADS (1, OpenMP threads per rank), SANDFLOW (build/sandflow), LAUNCHER ("mpirun": Open
#   MPI's, with MPI_BIND (core); "srun": Slurm's, inside an allocation of max(RANKS) tasks)
# Output: bench/results/fluid_weak_<date>.jsonl (one JSON line per rung) and the table.
set -u -o pipefail
source "$(dirname "$0")/lib.sh"
RANKS=${RANKS:-"1 2 4 8 16 32"}
NX=${NX:-120}
NY=${NY:-140}
NZ_PER_RANK=${NZ_PER_RANK:-8}
STEPS=${STEPS:-20}
THREADS=${THREADS:-1}
LAUNCHER=${LAUNCHER:-mpirun}
SANDFLOW=$(realpath -m "${SANDFLOW:-$REPO_DIR/build/sandflow}")
OUT=$BENCH_DIR/results/fluid_weak_$(date -u +%Y%m%dT%H%M%SZ).jsonl
mkdir -p "$BENCH_DIR/results"

machine_note | tee "$OUT.machine"
for np in $RANKS; do
  mesh=${NX}x${NY}x$((NZ_PER_RANK * np))
  echo "[weak] $np ranks, mesh $mesh, $THREADS thread(s) per rank" >&2
  OMP_NUM_THREADS=$THREADS launch "$np" "$SANDFLOW" bench fluid --mesh "$mesh" --steps "$STEPS" \
    --threads "$THREADS" 2> /dev/null | tail -1 >> "$OUT" || { echo "[weak] $np ranks failed" >&2; exit 1; }
done

/usr/bin/python3 - "$OUT" <<'EOF'
import json, sys
rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
base = None
print(f"{'ranks':>5} {'cells':>10} {'cell-steps/s':>13} {'per rank':>10} {'efficiency':>10} {'comm share':>10}")
for r in rows:
    per_rank = r["cell_steps_per_s"] / r["ranks"]
    if r["ranks"] == 1:
        base = per_rank
    eff = f"{per_rank / base:.3f}" if base else "-"
    print(f"{r['ranks']:>5} {r['cells']:>10} {r['cell_steps_per_s']:>13.4g} {per_rank:>10.4g} {eff:>10} {r['comm_share']:>10.3f}")
EOF
echo "results: $OUT"
