#!/bin/bash
# The flat-bed transport sweep of docs/ripples.md: q*(theta) on the reduced box, one point per
# U_b, each from the same settled bed (docs/coupling.md, "Turbulence before release": BED below).
#
#   validation/flat_bed_sweep.sh BED.h5 OUT_DIR [SANDFLOW]
#   validation/flat_bed_transport.py validation/data/flat_bed_transport.csv \
#       docs/figures/flat_bed_transport.png U_b=0.30=OUT_DIR/ub0300 ...
#
# Each point: the shipped case file on 104 x 33 x 16 d_p, frozen stage until developed, 0.8 s of
# transport at dt_p = 2e-6 s. U_b = 0.27 from the perturbed start laminarized over the frozen bed
# (u*' 0.0146 m/s, v'/u*' 0.175 after 3 s), so the low points start from Case 1's developed flow
# at 1.0 s and lower U_b for 1.6 s more before the release. One point repeats Case 2 at Table 1's
# dt_p = 1e-6 s. About 20 min a point on one thread (Case 3: 25 min, dt_f 1e-4 s).
set -e
bed=$1; out=$2; bin=${3:-build/sandflow}
mkdir -p "$out"
C="--set domain.hi=[0.052,0.0165,0.008] --set grid.nx=80 --set grid.nz=16 --set bed.initial.from=$bed --set run.t_end=0.8 --set output.snapshot_interval=0.1 --set output.checkpoint_interval=0.2 --threads 1"
DT2="--set dem.dt=2e-6 --set dem.allow_large_dt=true"
point() { "$bin" run cases/paper/$2.toml --out "$out/$1" $C $3 > "$out/$1.log" 2>&1; }
point ub0391 case1 "$DT2"
point ub0522 case2 "$DT2"
point ub0652 case3 "$DT2"
# the shared start of the low points: Case 1's frozen stage to 1.4 s (its release of 1e-4 s takes no step)
"$bin" run cases/paper/case1.toml --out "$out/prefix" $C $DT2 --set coupling.frozen_end=duration \
  --set coupling.frozen_duration=1.4 --set run.t_end=1e-4 > "$out/prefix.log" 2>&1
low() {
  rm -rf "$out/$1"; cp -r "$out/prefix" "$out/$1"
  ls "$out/$1"/checkpoints/*.bin | sort | tail -n 2 | xargs rm -f   # keep the one at 1.0 s (the last two: 1.2 and 1.4 s)
  "$bin" restart "$out/$1" --threads 1 --set fluid.u_bulk=$2 --set coupling.frozen_duration=2.6 \
    --set run.t_end=0.8 > "$out/$1.log" 2>&1
}
low ub0330 0.33
point ub0522_dt1 case2 ""
low ub0300 0.30
