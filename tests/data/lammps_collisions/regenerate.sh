#!/usr/bin/env bash
# Runs the collision cases in LAMMPS (lmp, Debian's lammps package) and writes every grain's
# state before and after each collision to one table: reference.txt beside this script, which
# tests/dem/lammps_collision_test.cpp reads (so the test itself needs no LAMMPS), or to the
# file given as the first argument.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/reference.txt}
lmp=${LMP:-lmp}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  echo "# LAMMPS $("$lmp" -h | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p')," \
    "written by tests/data/lammps_collisions/regenerate.sh"
  echo "# case stage id type radius mass x y z vx vy vz wx wy wz"
  # Each case under the linear law (named as the case) and under Hertz (hertz_ before it).
  for law in hooke hertz; do
    for c in head_on oblique fixed wall touching; do
      name=$c
      [ "$law" = hertz ] && name=hertz_$c
      (cd "$here" && "$lmp" -in "$c.lmp" -var OUT "$work/$name" -var LAW "$law" -log none -screen none)
      for stage in start end; do
        # The dump's atom lines follow its "ITEM: ATOMS" header.
        sed -n '/^ITEM: ATOMS/,$p' "$work/$name.$stage" | tail -n +2 | sed "s/^/$name $stage /"
      done
    done
  done
} > "$work/table"
mv "$work/table" "$out"
