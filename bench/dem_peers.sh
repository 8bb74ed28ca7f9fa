#!/bin/bash
# DEM throughput side by side: sandflow, LAMMPS (gran/hooke/history) and LIGGGHTS
# (hooke/stiffness, tangential history) on the same settled beds, same contact law and
# parameters (dem/grains.in), same time step; see bench/README.md.
#
#   1. beds (cached in bench/work/dem/, FORCE=1 rebuilds them): LAMMPS pours a loose lattice
#      and lets it settle (dem/settle.lmp, 2 ranks), writing bed<N>.data
#   2. NSTEP steps from that data file in every engine, REPS times, interleaved (repetition
#      outermost, so a burst of machine load spreads over all configurations):
#        LAMMPS and LIGGGHTS on 1 and 2 MPI ranks, rate = grains x steps / "Loop time"
#        sandflow bench dem --bed on 1 and 2 OpenMP threads, its particle_steps_per_s
#   3. a table, one JSON line per engine/bed/cores, and the ratio sandflow / peer at equal
#      core count, all from this invocation.
#
# Before timing, a head-on impact of two grains checks that both peers give the same
# restitution coefficient (they turn e_n into the same damping).
#
# Knobs (environment): REPS (3), NSTEP (2000), SIZES ("20480 81920"), CORES ("1 2"),
#   ENGINES ("lammps liggghts sandflow"), SANDFLOW (build/sandflow), FORCE (0),
#   QUIET_WAIT_S (0; > 0: before each run wait up to that long for the machine to be quiet,
#   QUIET_CORES (0.3) cores busy at most), MPI_BIND (core: mpirun --bind-to; none on a
#   machine shared with other work), MODEL (hooke; hertz: LAMMPS gran/hertz/history,
#   dem/contact_hertz.lmp, beside sandflow's --model hertz_mindlin; LIGGGHTS not run)
# Output: bench/results/dem_<date>.csv and dem_<date>/ (every engine's log)
set -u -o pipefail
source "$(dirname "$0")/lib.sh"
REPS=${REPS:-3}
NSTEP=${NSTEP:-2000}
SIZES=${SIZES:-"20480 81920"}
CORES=${CORES:-"1 2"}
ENGINES=${ENGINES:-"lammps liggghts sandflow"}
SANDFLOW=$(realpath -m "${SANDFLOW:-$REPO_DIR/build/sandflow}")
FORCE=${FORCE:-0}
MODEL=${MODEL:-hooke}
case $MODEL in
  hooke) CONTACT_LMP=$BENCH_DIR/dem/contact.lmp SANDFLOW_MODEL=clamped ;;
  hertz) CONTACT_LMP=$BENCH_DIR/dem/contact_hertz.lmp SANDFLOW_MODEL=hertz_mindlin
         ENGINES=${ENGINES//liggghts/} ;;
  *) echo "MODEL=$MODEL: hooke or hertz" >&2; exit 2 ;;
esac
GRAINS=$BENCH_DIR/dem/grains.in
BEDS=$BENCH_DIR/work/dem
STAMP=$(date -u +%Y%m%dT%H%M%SZ)
RUNS=$BENCH_DIR/results/dem_$STAMP
CSV=$BENCH_DIR/results/dem_$STAMP.csv

need_packages lammps liggghts openmpi-bin bc time
mkdir -p "$BEDS" "$RUNS"

lattice_of() {  # grains -> lattice sites "NX NY NZ" (spacing 1.25 d_p, 20 layers)
  case $1 in
    20480) echo "64 20 16" ;;   # footprint 80 d x 20 d
    81920) echo "128 20 32" ;;  # footprint 160 d x 40 d
    *) echo "unknown bed size $1 (SIZES takes 20480 and 81920)" >&2; exit 2 ;;
  esac
}

make_bed() {
  local n=$1 bed=$BEDS/bed$1.data nx ny nz
  [ "$FORCE" != 1 ] && [ -s "$bed" ] && return 0
  read -r nx ny nz <<< "$(lattice_of "$n")"
  cd "$BEDS" || exit 1  # the engines drop log files in their working directory
  echo "[bed] settling $n grains ($nx x $ny x $nz lattice) with LAMMPS on 2 ranks -> $bed"
  timed "$BEDS/settle$n" $(mpi_prefix 2) lmp -nocite -in "$BENCH_DIR/dem/settle.lmp" \
    -var GRAINS "$GRAINS" -var CONTACT "$BENCH_DIR/dem/contact.lmp" -var NX "$nx" -var NY "$ny" -var NZ "$nz" -var SEED 4711 \
    -var OUT "$bed.tmp" -log none || exit 1
  mv "$bed.tmp" "$bed"
  echo "[bed] done in ${WALL_S} s; last thermo line (step atoms ke ke_rot y_top):"
  grep -E '^ +[0-9]+ +[0-9]+ ' "$BEDS/settle$n.log" | tail -1
}

# sandflow takes part once its CLI has `bench dem --bed`.
SANDFLOW_OK=0
if [[ " $ENGINES " == *" sandflow "* ]]; then
  if [ -x "$SANDFLOW" ] && "$SANDFLOW" bench dem --help 2>&1 | grep -q -- '--bed'; then
    SANDFLOW_OK=1
  else
    echo "[sandflow] skipped: $SANDFLOW has no 'bench dem --bed' (build it with"
    echo "           cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && make -C build sandflow);"
    echo "           the peers run alone and no ratio is printed"
  fi
fi

# "Loop time of T on P procs for N steps with M atoms" (LIGGGHTS appends a finish time).
loop_time_of() { grep 'Loop time of' "$1" | tail -1 | awk '{print $4, $9, $12}' | tr -d ,; }

run_one() {  # engine grains cores rep
  local engine=$1 n=$2 np=$3 rep=$4 bed=$BEDS/bed$2.data
  local pre=$RUNS/${engine}_${n}_c${np}_r${rep} loop steps atoms rate
  case $engine in
    lammps|liggghts)
      local exe=lmp ext=lmp contact=$CONTACT_LMP
      [ "$engine" = liggghts ] && exe=liggghts ext=liggghts contact=$BENCH_DIR/dem/contact.liggghts
      OMP_NUM_THREADS=1 timed "$pre" $(mpi_prefix "$np") $exe -nocite -in "$BENCH_DIR/dem/run.$ext" \
        -var GRAINS "$GRAINS" -var CONTACT "$contact" -var BED "$bed" \
        -var NSTEP "$NSTEP" -log none || return 1
      read -r loop steps atoms <<< "$(loop_time_of "$pre.log")"
      if [ "$atoms" != "$n" ] || [ "$steps" != "$NSTEP" ]; then
        echo "  $engine ran $steps steps with $atoms grains, expected $NSTEP with $n" >&2
        return 1
      fi ;;
    sandflow)
      [ $SANDFLOW_OK = 1 ] || return 0
      # --relax-steps 0: start from the data file with empty contact history, as the peers do.
      OMP_NUM_THREADS=$np timed "$pre" "$SANDFLOW" bench dem --bed "$bed" --steps "$NSTEP" \
        --threads "$np" --relax-steps 0 --model "$SANDFLOW_MODEL" || return 1
      rate=$(grep -o '"particle_steps_per_s": *[0-9.eE+-]*' "$pre.log" | tail -1 | sed 's/.*: *//')
      [ -n "$rate" ] || { echo "  no particle_steps_per_s in $pre.log" >&2; return 1; }
      loop=$(ratio $((n * NSTEP)) "$rate") ;;
  esac
  record "$CSV" dem "$engine" "bed$n$([ "$MODEL" = hertz ] && echo -hertz)" "$n" "$np" "$rep" "$NSTEP" "$loop" "$WALL_S" "$OTHER_CPU_S"
  printf '  %-8s bed%-6s cores=%d rep=%d  loop %8.3f s  %10.4g particle-steps/s  (other load %s cpu-s)\n' \
    "$engine" "$n" "$np" "$rep" "$loop" "$(ratio $((n * NSTEP)) "$loop")" "$OTHER_CPU_S"
}

for n in $SIZES; do make_bed "$n"; done
cd "$RUNS" || exit 1
# Both peers must turn e_n into the same damping: a head-on impact of two grains.
echo "[check] restitution of a head-on impact at dt_run (e_n = 0.3 in grains.in):" \
  "$(lmp -nocite -in "$BENCH_DIR/dem/restitution.lmp" -var GRAINS "$GRAINS" \
       -var CONTACT "$BENCH_DIR/dem/contact.lmp" -log none | grep RESTITUTION)," \
  "$(liggghts -nocite -in "$BENCH_DIR/dem/restitution.liggghts" -var GRAINS "$GRAINS" \
       -var CONTACT "$BENCH_DIR/dem/contact.liggghts" -log none | grep RESTITUTION)"
{ machine_note; lmp -h | grep -m1 'Large-scale'; liggghts -h | grep -m1 Version; } | tee "$RUNS/machine.txt"
echo "bench,engine,case,size,cores,rep,steps,loop_s,wall_s,other_cpu_s" > "$CSV"
echo "[dem] REPS=$REPS NSTEP=$NSTEP SIZES=($SIZES) CORES=($CORES) ENGINES=($ENGINES) MPI_BIND=${MPI_BIND:-core} -> $CSV"
for rep in $(seq 1 "$REPS"); do
  for n in $SIZES; do
    for engine in $ENGINES; do
      for np in $CORES; do
        run_one "$engine" "$n" "$np" "$rep"
      done
    done
  done
done
echo
python3 "$BENCH_DIR/summarize.py" "$CSV"
