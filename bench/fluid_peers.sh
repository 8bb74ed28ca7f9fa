#!/bin/bash
# LES throughput side by side: sandflow against OpenFOAM's pimpleFoam on the channel395
# tutorial (shipped in Debian's openfoam-examples) refined to the same mesh; see
# bench/README.md.
#
#   1. case (cached in bench/work/fluid/, FORCE=1 rebuilds it): the tutorial's two blocks of
#      40 x 25 x 30 become NX x NY/2 x NZ (same 4 x 2 x 2 domain, same wall grading), LES model
#      kEqn, time step DT, NSTEP steps, nothing written during the run; the initial field is
#      the tutorial's perturbed turbulent field, interpolated with mapFields from the shipped
#      60,000-cell case; decomposed for 2 ranks into the two halves of the channel
#   2. pimpleFoam on 1 and 2 MPI ranks, and sandflow bench fluid on 1 and 2 OpenMP threads,
#      REPS times, interleaved; pimpleFoam runs with
#        GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=4294967296
#      (as shipped it returns its large temporaries to the kernel every step and then spends
#      about a fifth of its time in page faults; this is its fair baseline)
#   3. a table, one JSON line per engine/cores, and the ratio sandflow / OpenFOAM at equal
#      core count, all from this invocation.
#
# pimpleFoam's loop time: it prints "ExecutionTime = T s" (CPU time of the master process)
# after every step; loop_s = T(after step NSTEP) - T(after step 1), so start-up (reading the
# mesh and fields) and the first step are left out and the rate counts NSTEP-1 steps. The
# wall time of the same steps (log lines stamped as they appear) is printed beside it.
#
# Knobs (environment): REPS (3), NSTEP (50), MESH (120x140x40), DT (0.03745, in the tutorial's
#   units: channel half-height 1, bulk velocity 0.1335; see below), CORES ("1 2"),
#   ENGINES ("openfoam sandflow"), FUNCTION_OBJECTS (0: -noFunctionObjects, the solver alone;
#   1: keep the tutorial's fieldAverage), SANDFLOW (build/sandflow), FORCE (0),
#   QUIET_WAIT_S (0; > 0: before each run wait up to that long for the machine to be quiet,
#   QUIET_CORES (0.3) cores busy at most), MPI_BIND (core: mpirun --bind-to; none on a
#   machine shared with other work)
# Output: bench/results/fluid_<date>.csv and fluid_<date>/ (every run's log)
set -u -o pipefail
source "$(dirname "$0")/lib.sh"
REPS=${REPS:-3}
NSTEP=${NSTEP:-50}
MESH=${MESH:-120x140x40}
# The same time step as sandflow bench fluid: its step (5e-4 s at U_b = 0.39 m/s in a channel
# 0.156 m long) advances the flow by the same fraction of a pass through the domain as DT does
# here (U_b = 0.1335 in a channel 4 long): DT U_b / L_x equal, hence the same streamwise
# Courant number on the same NX.
DT=${DT:-$(echo "0.0005 * 0.39 / 0.156 * 4 / 0.1335" | bc -l)}
CORES=${CORES:-"1 2"}
ENGINES=${ENGINES:-"openfoam sandflow"}
FUNCTION_OBJECTS=${FUNCTION_OBJECTS:-0}
SANDFLOW=$(realpath -m "${SANDFLOW:-$REPO_DIR/build/sandflow}")
FORCE=${FORCE:-0}
STAMP=$(date -u +%Y%m%dT%H%M%SZ)
RUNS=$BENCH_DIR/results/fluid_$STAMP
CSV=$BENCH_DIR/results/fluid_$STAMP.csv
FAIR_MALLOC=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=4294967296

need_packages openfoam openfoam-examples openmpi-bin bc time
# Debian's OpenFOAM applications are in /usr/bin; they only need to find etc/controlDict.
export WM_PROJECT_DIR=/usr/share/openfoam
IFS=x read -r NX NY NZ <<< "$MESH"
if ! [[ "$NX" =~ ^[0-9]+$ && "$NY" =~ ^[0-9]+$ && "$NZ" =~ ^[0-9]+$ ]] || [ $((NY % 2)) -ne 0 ]; then
  echo "MESH must be NXxNYxNZ with NY even (two blocks, one per channel half), got '$MESH'" >&2
  exit 2
fi
DT=$(printf '%.8g' "$DT")
awk -v dt="$DT" 'BEGIN { exit !(dt > 0) }' || { echo "DT must be positive, got '$DT'" >&2; exit 2; }
END=$(awk -v n="$NSTEP" -v dt="$DT" 'BEGIN { printf "%.8g", n * dt }')
CASES=$BENCH_DIR/work/fluid
CASE=$CASES/channel_${MESH}_dt${DT}_n${NSTEP}

tutorial_dir() {
  find /usr/share/doc/openfoam-examples /usr/share/openfoam -type d \
    -path '*incompressible/pimpleFoam/LES/channel395' 2>/dev/null | head -1
}

copy_tutorial() {  # destination
  rm -rf "$1"
  cp -r "$TUTORIAL" "$1"
  chmod -R u+w "$1"
  find "$1" -name '*.gz' -exec gunzip -f {} +
}

set_entry() {  # dictionary entry value
  foamDictionary -entry "$2" -set "$3" "$1" > /dev/null || { echo "cannot set $2 in $1" >&2; exit 1; }
}

make_case() {
  [ "$FORCE" != 1 ] && [ -f "$CASE/ready" ] && return 0
  TUTORIAL=$(tutorial_dir)
  [ -n "$TUTORIAL" ] || { echo "channel395 tutorial not found (package openfoam-examples)" >&2; exit 1; }
  echo "[case] $MESH from $TUTORIAL -> $CASE"
  mkdir -p "$CASES"
  local coarse=$CASES/channel395_as_shipped
  copy_tutorial "$coarse"
  (cd "$coarse" && blockMesh > log.blockMesh 2>&1) || { echo "blockMesh failed in $coarse" >&2; exit 1; }
  copy_tutorial "$CASE"
  cd "$CASE" || exit 1
  grep -q '(40 25 30)' system/blockMeshDict || { echo "unexpected blockMeshDict in $TUTORIAL" >&2; exit 1; }
  sed -i "s/(40 25 30)/($NX $((NY / 2)) $NZ)/g" system/blockMeshDict
  set_entry constant/turbulenceProperties LES/LESModel kEqn
  set_entry system/controlDict deltaT "$DT"
  set_entry system/controlDict endTime "$END"
  set_entry system/controlDict writeInterval 1000000000
  set_entry system/decomposeParDict numberOfSubdomains 2
  set_entry system/decomposeParDict method simple
  set_entry system/decomposeParDict coeffs/n "(1 2 1)"
  blockMesh > log.blockMesh 2>&1 || { echo "blockMesh failed, see $CASE/log.blockMesh" >&2; exit 1; }
  # The shipped 0/ holds a developed turbulent field for 60,000 cells only: interpolate it.
  rm -rf 0 && cp -r 0.orig 0
  mapFields "$coarse" -consistent -sourceTime 0 > log.mapFields 2>&1 \
    || { echo "mapFields failed, see $CASE/log.mapFields" >&2; exit 1; }
  decomposePar -force > log.decomposePar 2>&1 || { echo "decomposePar failed" >&2; exit 1; }
  awk '/nCells:/{print $2; exit}' log.blockMesh > cells
  touch ready
  echo "[case] $(cat cells) cells, deltaT $DT, endTime $END"
}

clean_run_output() {  # every time directory but 0, serial and per processor
  local d
  for d in "$CASE" "$CASE"/processor*; do
    find "$d" -maxdepth 1 -mindepth 1 -type d ! -name 0 ! -name 0.orig ! -name constant \
      ! -name system ! -name 'processor*' -exec rm -rf {} +
  done
  rm -rf "$CASE/postProcessing"
}

# sandflow takes part if its CLI has `bench fluid --mesh`; checked at its first run.
SANDFLOW_OK=""
sandflow_ready() {
  if [ -z "$SANDFLOW_OK" ]; then
    SANDFLOW_OK=0
    if [ -x "$SANDFLOW" ] && "$SANDFLOW" bench fluid --help 2>&1 | grep -q -- '--mesh'; then
      SANDFLOW_OK=1
    else
      echo "  [sandflow] skipped: $SANDFLOW has no 'bench fluid --mesh' (build it with"
      echo "             cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && make -C build sandflow)"
    fi
  fi
  [ "$SANDFLOW_OK" = 1 ]
}

FOAM_ARGS=""
[ "$FUNCTION_OBJECTS" = 1 ] || FOAM_ARGS="-noFunctionObjects"

run_one() {  # engine cores rep
  local engine=$1 np=$2 rep=$3 pre=$RUNS/$1_c$2_r$3 cells steps loop rate
  cells=$(cat "$CASE/cells")
  case $engine in
    openfoam)
      local parallel=""
      [ "$np" -gt 1 ] && parallel="-parallel"
      clean_run_output
      # Each output line gets the wall clock of its arrival, for the wall time of the loop.
      GLIBC_TUNABLES=$FAIR_MALLOC OMP_NUM_THREADS=1 timed "$pre" bash -c \
        "$(mpi_prefix "$np") pimpleFoam $parallel $FOAM_ARGS -case '$CASE' 2>&1 |
         while IFS= read -r l; do printf '%s %s\n' \"\$EPOCHREALTIME\" \"\$l\"; done" || return 1
      clean_run_output
      # fields: steps, CPU loop s, wall loop s, p iterations per step, max Courant number
      local stats n wall_loop pit co
      stats=$(awk '
        $2 == "ExecutionTime" { n++; if (n == 1) { c1 = $4; w1 = $1 } cN = $4; wN = $1 }
        /Solving for p,/ { for (i = 1; i <= NF; i++) if ($i == "Iterations") pit += $(i + 1) }
        /Courant Number mean/ { for (i = 1; i <= NF; i++) if ($i == "max:") co = $(i + 1) }
        END { printf "%d %.4f %.4f %.1f %s", n, cN - c1, wN - w1, pit / (n > 0 ? n : 1), co }' "$pre.log")
      read -r n loop wall_loop pit co <<< "$stats"
      if [ "$n" -ne "$NSTEP" ]; then
        echo "  pimpleFoam ran $n steps, expected $NSTEP: see $pre.log" >&2
        return 1
      fi
      steps=$((n - 1))
      printf '  %-8s cores=%d rep=%d  %d steps: cpu %7.2f s (%.4g cell-steps/s), wall %7.2f s (%.4g),' \
        "$engine" "$np" "$rep" "$steps" "$loop" "$(ratio $((cells * steps)) "$loop")" \
        "$wall_loop" "$(ratio $((cells * steps)) "$wall_loop")"
      printf ' p iterations/step %s, Co max %s  (other load %s cpu-s)\n' "$pit" "$co" "$OTHER_CPU_S" ;;
    sandflow)
      sandflow_ready || return 0
      OMP_NUM_THREADS=$np timed "$pre" "$SANDFLOW" bench fluid --mesh "$MESH" --steps "$NSTEP" \
        --threads "$np" || return 1
      rate=$(grep -o '"cell_steps_per_s": *[0-9.eE+-]*' "$pre.log" | tail -1 | sed 's/.*: *//')
      [ -n "$rate" ] || { echo "  no cell_steps_per_s in $pre.log" >&2; return 1; }
      steps=$NSTEP
      loop=$(ratio $((cells * steps)) "$rate")
      printf '  %-8s cores=%d rep=%d  %.4g cell-steps/s  (other load %s cpu-s)\n' \
        "$engine" "$np" "$rep" "$rate" "$OTHER_CPU_S" ;;
  esac
  record "$CSV" fluid "$engine" "$MESH" "$cells" "$np" "$rep" "$steps" "$loop" "$WALL_S" "$OTHER_CPU_S"
}

make_case
mkdir -p "$RUNS"
cd "$RUNS" || exit 1
{ machine_note; echo "# pimpleFoam: $(dpkg-query -W -f='${Package} ${Version}' openfoam)"; } | tee machine.txt
echo "bench,engine,case,size,cores,rep,steps,loop_s,wall_s,other_cpu_s" > "$CSV"
echo "[fluid] REPS=$REPS NSTEP=$NSTEP MESH=$MESH DT=$DT CORES=($CORES) ENGINES=($ENGINES) MPI_BIND=${MPI_BIND:-core} $FOAM_ARGS -> $CSV"
for rep in $(seq 1 "$REPS"); do
  for engine in $ENGINES; do
    for np in $CORES; do
      run_one "$engine" "$np" "$rep"
    done
  done
done
echo
python3 "$BENCH_DIR/summarize.py" "$CSV"
