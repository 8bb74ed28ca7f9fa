#!/bin/bash
# Every case file shipped in cases/ passes `sandflow check` (the whole config validated, nothing
# run): a key renamed or a bound tightened in the code cannot leave a shipped case behind.
# tests/cases/check_shipped_cases.sh SANDFLOW CASES_DIR
exe=$1; dir=$2; n=0; bad=0
while IFS= read -r f; do
  n=$((n + 1))
  if ! out=$("$exe" check "$f" 2>&1); then
    echo "FAILED: $f"; echo "$out"; bad=$((bad + 1))
  fi
done < <(find "$dir" -name '*.toml' | sort)
echo "$n case files, $bad failed"
[ "$n" -gt 0 ] && [ "$bad" -eq 0 ]
