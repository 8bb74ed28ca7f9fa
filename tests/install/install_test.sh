#!/usr/bin/env bash
# sandflow installed into a temporary prefix and used from another directory, as on a cluster:
# --version names the version and the commit; `check` validates an installed case; a small run
# of the installed demo case (shrunk: a few seconds), then `analyze bedforms`, which must find
# its plotting script under the prefix and leave its figures.
#   tests/install/install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d) work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
exe=$prefix/bin/sandflow
cases=$prefix/share/sandflow/cases
for f in "$exe" "$prefix/share/sandflow/scripts/plot_bedforms.py" "$cases/demo.toml" \
         "$cases/paper/case1.toml" "$prefix/share/doc/sandflow/index.md"; do
  [ -e "$f" ] || { echo "not installed: $f"; exit 1; }
done
cd "$work"
version=$("$exe" --version)
echo "$version"
[[ $version =~ ^sandflow\ [0-9]+\.[0-9]+\.[0-9]+\ \(commit\ [0-9a-f]{12}(-dirty)?\)$|\(commit\ unknown\)$ ]] ||
  { echo "unexpected --version: $version"; exit 1; }
"$exe" check "$cases/paper/case2.toml" > check.log || { cat check.log; exit 1; }
grep -q "is valid" check.log
"$exe" run "$cases/demo.toml" --out run --threads 1 \
  --set bed.settle.t_max=0.005 --set coupling.frozen_duration=0.005 --set run.t_end=0.01 \
  --set output.snapshot_interval=0.005 --set output.diagnostics_every=1 \
  --set output.bed_interval=0.0005 > run.log 2>&1 || { tail -20 run.log; exit 1; }
"$exe" analyze bedforms run > analyze.log 2>&1 || { cat analyze.log; exit 1; }
grep -q "wrote the figures" analyze.log || { cat analyze.log; exit 1; }
# The installed script drew them, not the source tree's (the last place looked).
grep -qF "figures by $prefix/share/sandflow/scripts/plot_bedforms.py" analyze.log ||
  { cat analyze.log; exit 1; }
n=$(find run/analysis/figures -name '*.png' | wc -l)
[ "$n" -gt 0 ] || { echo "no figures in run/analysis/figures"; cat analyze.log; exit 1; }
echo "installed sandflow: check, run and analyze bedforms from $work: $n figures"
