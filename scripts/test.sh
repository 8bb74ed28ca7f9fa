#!/usr/bin/env bash
# Sets up (Debian packages, configure, build) and runs every CI test through ctest.
# Long validation runs are not part of it: see docs/validation.md (ctest -L validation).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${SANDFLOW_BUILD:-$here/build}
"$here/scripts/setup.sh"
cd "$build"
ctest -LE validation --output-on-failure -j "$(nproc)" --timeout 900
