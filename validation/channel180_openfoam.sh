#!/bin/bash
# The Re_tau 180 closed channel with OpenFOAM's one-equation model (pimpleFoam, LESModel kEqn,
# vanDriest delta: the same model, constants and wall damping as sandflow's k_equation) on the
# same box and cell counts as a sandflow run of the same case: tells the model's behaviour on a
# grid from that of sandflow's implementation (docs/fluid.md, Validation).
#
#   1. case (in validation/work/, ignored by git): Debian's channel395 tutorial (box 4h x 2h x 2h,
#      half-height 1, U_b = 0.1335, meanVelocityForce keeps U_b) with nu = 2 U_b h / Re_b for
#      Re_b = 5,600, mesh NX x NY x NZ (two blocks, geometric grading GRADING from the wall to
#      the centre), LESModel kEqn with delta vanDriest; the initial field is the tutorial's
#      turbulent field interpolated with mapFields;
#   2. pimpleFoam on one core for END time units (h/U_b = 7.49 units), dt DT;
#   3. C_f = 2 u_tau^2 / U_b^2 with u_tau^2 = h <dP/dx> from the pressure gradient that
#      meanVelocityForce prints every step, averaged from START; against Dean's correlation.
#   4. with SANDFLOW_RUN=1 (default), sandflow_validation on the same box, cell counts, Re_b and
#      averaging window (in its units: h = 0.01 m, U_b = 0.28 m/s).
#
# Knobs: MODEL (kEqn; laminar: no subgrid model, for the numerics alone), MESH (32x48x32),
#   GRADING (19.5: last/first cell of each half, near sandflow's tanh_both beta 2.2 at ny 48),
#   DT (0.25), END (4200), START (800), SANDFLOW_RUN (1), FORCE (0). The defaults are the run of
#   docs/fluid.md (about 1 h of pimpleFoam on one core, then a few minutes of sandflow).
set -u -o pipefail
source "$(dirname "$0")/../bench/lib.sh"
MODEL=${MODEL:-kEqn}
case $MODEL in kEqn|laminar) ;; *) echo "MODEL must be kEqn or laminar, got '$MODEL'" >&2; exit 2 ;; esac
MESH=${MESH:-32x48x32}
GRADING=${GRADING:-19.5}
DT=${DT:-0.25}
END=${END:-4200}
START=${START:-800}
SANDFLOW_RUN=${SANDFLOW_RUN:-1}
FORCE=${FORCE:-0}
RE_B=5600
UB=0.1335

need_packages openfoam openfoam-examples bc
export WM_PROJECT_DIR=/usr/share/openfoam
IFS=x read -r NX NY NZ <<< "$MESH"
if ! [[ "$NX" =~ ^[0-9]+$ && "$NY" =~ ^[0-9]+$ && "$NZ" =~ ^[0-9]+$ ]] || [ $((NY % 2)) -ne 0 ]; then
  echo "MESH must be NXxNYxNZ with NY even (two blocks, one per channel half), got '$MESH'" >&2
  exit 2
fi
NU=$(awk -v u="$UB" -v r="$RE_B" 'BEGIN { printf "%.8g", 2 * u / r }')
WORK=$REPO_DIR/validation/work
CASE=$WORK/openfoam_channel180_${MODEL}_${MESH}_g${GRADING}
TUTORIAL=$(find /usr/share/doc/openfoam-examples /usr/share/openfoam -type d \
  -path '*incompressible/pimpleFoam/LES/channel395' 2>/dev/null | head -1)
[ -n "$TUTORIAL" ] || { echo "channel395 tutorial not found (package openfoam-examples)" >&2; exit 1; }

copy_tutorial() {  # destination
  rm -rf "$1" && cp -r "$TUTORIAL" "$1" && chmod -R u+w "$1"
  find "$1" -name '*.gz' -exec gunzip -f {} +
}
set_entry() {  # dictionary entry value
  foamDictionary -entry "$2" -set "$3" "$1" > /dev/null || { echo "cannot set $2 in $1" >&2; exit 1; }
}

if [ "$FORCE" = 1 ] || [ ! -f "$CASE/ready" ]; then
  echo "[case] $MESH, grading $GRADING, nu $NU -> $CASE"
  mkdir -p "$WORK"
  coarse=$WORK/channel395_as_shipped
  copy_tutorial "$coarse"
  (cd "$coarse" && blockMesh > log.blockMesh 2>&1) || { echo "blockMesh failed in $coarse" >&2; exit 1; }
  copy_tutorial "$CASE"
  cd "$CASE" || exit 1
  inv=$(awk -v g="$GRADING" 'BEGIN { printf "%.8g", 1 / g }')
  sed -i "s/(40 25 30) simpleGrading (1 10.7028 1)/($NX $((NY / 2)) $NZ) simpleGrading (1 $GRADING 1)/;
          s/(40 25 30) simpleGrading (1 0.0934 1)/($NX $((NY / 2)) $NZ) simpleGrading (1 $inv 1)/" \
    system/blockMeshDict
  grep -q "simpleGrading (1 $GRADING 1)" system/blockMeshDict || { echo "unexpected blockMeshDict" >&2; exit 1; }
  set_entry constant/transportProperties nu "$NU"
  set_entry constant/turbulenceProperties LES/LESModel kEqn
  set_entry constant/turbulenceProperties LES/delta vanDriest
  [ "$MODEL" = laminar ] && set_entry constant/turbulenceProperties simulationType laminar
  blockMesh > log.blockMesh 2>&1 || { echo "blockMesh failed, see $CASE/log.blockMesh" >&2; exit 1; }
  rm -rf 0 && cp -r 0.orig 0
  mapFields "$coarse" -consistent -sourceTime 0 > log.mapFields 2>&1 \
    || { echo "mapFields failed, see $CASE/log.mapFields" >&2; exit 1; }
  touch ready
fi
cd "$CASE" || exit 1
set_entry system/controlDict deltaT "$DT"
set_entry system/controlDict endTime "$END"
# Written once, at the end: the final nu_t field for the profile below.
set_entry system/controlDict writeInterval "$(awk -v e="$END" -v d="$DT" 'BEGIN { printf "%d", e / d + 0.5 }')"
find . -maxdepth 1 -mindepth 1 -type d ! -name 0 ! -name 0.orig ! -name constant ! -name system \
  -exec rm -rf {} +
echo "[openfoam] pimpleFoam, $MESH, dt $DT, to t = $END (log: $CASE/log.pimpleFoam)"
GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=4294967296 \
  pimpleFoam -noFunctionObjects > log.pimpleFoam 2>&1 || { echo "pimpleFoam failed, see log" >&2; exit 1; }
# "Time = t" starts a step; the step's last "pressure gradient = g" is its driving force. The
# standard error comes from 8 batch means (equal time windows), as in ChannelValidation.
foam_cf() {  # log
  awk -v t0="$START" -v ub="$UB" -v re="$RE_B" -v model="$MODEL" '
    function keep() { if (have && t >= t0) { n++; ts[n] = t; gs[n] = g } }
    /^Time = / { keep(); t = $3; have = 0 }
    /Pressure gradient source/ { for (i = 1; i <= NF; i++) if ($i == "gradient") g = $(i + 2); have = 1 }
    END {
      keep()
      if (n == 0) { print "[openfoam] no steps after START"; exit 1 }
      nb = 8
      for (i = 1; i <= n; i++) {
        b = int(nb * (ts[i] - ts[1]) / (ts[n] - ts[1] + 1e-12)); if (b >= nb) b = nb - 1
        bs[b] += gs[i]; bn[b]++; s += gs[i]
      }
      if (s <= 0) { print "[openfoam] no positive mean pressure gradient after START"; exit 1 }
      for (b = 0; b < nb; b++) { c = 2 * bs[b] / bn[b] / (ub * ub); m += c / nb; q += c * c / nb }
      err = sqrt((q - m * m > 0 ? q - m * m : 0) / (nb - 1))
      utau = sqrt(s / n); cf = 2 * utau * utau / (ub * ub); dean = 0.073 * re ^ -0.25
      printf "[openfoam] %s, t = %s..%s (%d steps): Re_tau %.1f  C_f %.5f +- %.5f  Dean %.5f (%+.1f %% +- %.1f %%)\n",
             model, ts[1], ts[n], n, utau / (2 * ub / re), cf, err, dean, 100 * (cf / dean - 1), 100 * err / dean
    }' "$1"
}
foam_cf log.pimpleFoam
[ "$MODEL" = laminar ] || {
# nu_t / nu of the final field, x-z mean per cell row, both halves folded onto the bottom one.
last=$(foamListTimes -latestTime 2>/dev/null | tail -1)
/usr/bin/python3 - "$last/nut" "$NX" "$((NY / 2))" "$NZ" "$NU" <<'PY'
import re, sys
import numpy as np
path, nx, nyh, nz, nu = sys.argv[1], *map(int, sys.argv[2:5]), float(sys.argv[5])
text = open(path).read()
m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
v = np.array(text[m.end():].split(")")[0].split(), float)
half = nx * nyh * nz
prof = 0.5 * (v[:half].reshape(nz, nyh, nx).mean(axis=(0, 2)) +
              v[half:].reshape(nz, nyh, nx)[:, ::-1, :].mean(axis=(0, 2)))
print("[openfoam] nu_t/nu by cell row from the wall:", " ".join(f"{x:.3f}" for x in prof / nu))
PY
}

if [ "$SANDFLOW_RUN" = 1 ]; then
  # The same box (4h x 2h x 2h), cells, Re_b and window; time unit h/U_b = 0.01 / 0.28 s.
  tu=$(awk -v u="$UB" 'BEGIN { printf "%.8g", 0.01 / 0.28 * u }')
  t_end=$(awk -v e="$END" -v tu="$tu" 'BEGIN { printf "%.6g", e * tu }')
  t_start=$(awk -v s="$START" -v tu="$tu" 'BEGIN { printf "%.6g", s * tu }')
  echo "[sandflow] same box and cells: t_end $t_end s, statistics from $t_start s"
  mkdir -p "$WORK/sandflow_$MESH" && cd "$WORK/sandflow_$MESH" || exit 1
  OMP_NUM_THREADS=1 CHANNEL180_OVERRIDES="grid.nx=$NX grid.ny=$NY grid.nz=$NZ grid.lx=0.04 grid.lz=0.02 \
    run.t_end=$t_end statistics.start=$t_start fluid.sgs=$([ "$MODEL" = laminar ] && echo none || echo k_equation)" \
    "$REPO_DIR/build/sandflow_validation" --gtest_filter=ChannelValidation.ReTau180 > log.txt 2>&1
  grep -E "^Re_b|^y\+" log.txt | sed 's/^/[sandflow] /'
fi
