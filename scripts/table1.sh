#!/bin/sh
# The first-coil CESR trend of the paper's Table 1 (docs/metrics.md): each
# case of the three phantom sacs run in batch, one at a time, at low priority,
# then the metrics of each result (coilsim-plan metrics).
# Usage: scripts/table1.sh [BUILD_DIR]   (default build; results in BUILD_DIR/table1/)
set -eu
build=${1:-build}
out="$build/table1"
mkdir -p "$out"
for case in sphere5-3d sphere5-helical sidewall-3d sidewall-helical sphere-3d sphere-helical; do
  if [ ! -s "$out/$case.json" ]; then
    nice -n 10 "${SERVER:-$build/bin/coilsim-server}" --batch --case "server/cases/$case.json" \
      --result "$out/$case.json" > "$out/$case.log" 2>&1 || true
  fi
done
