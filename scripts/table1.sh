#!/bin/sh
# The first-coil CESR trend of the paper's Table 1 (docs/metrics.md): each
# case of the four phantom sacs run in batch, one at a time, at low priority,
# then the metrics of each result (coilsim-plan metrics).
# Usage: [CASES="ellipsoid-3d ellipsoid-helical"] scripts/table1.sh [BUILD_DIR]
#   (default build; results in BUILD_DIR/table1/; CASES: a subset, default all;
#   a case whose result is already there is not run again)
set -eu
build=${1:-build}
out="$build/table1"
mkdir -p "$out"
cases=${CASES:-"sphere5-3d sphere5-helical sidewall-3d sidewall-helical sphere-3d sphere-helical ellipsoid-3d ellipsoid-helical"}
for case in $cases; do
  if [ ! -s "$out/$case.json" ]; then
    nice -n 10 "${SERVER:-$build/bin/coilsim-server}" --batch --case "server/cases/$case.json" \
      --result "$out/$case.json" > "$out/$case.log" 2>&1 || true
  fi
done

# The metrics of each result: CESR at three coverage distances, 2D CESR in the
# AP and lateral (LAO 90) views, packing density, neck coverage; AP pictures.
plan="$build/bin/coilsim-plan"
for case in $cases; do
  [ -s "$out/$case.json" ] || continue
  for d in 0.1 0.25 0.5; do
    nice -n 10 "$plan" metrics --case "server/cases/$case.json" --result "$out/$case.json" \
      --coverage-distance-mm $d > "$out/$case.metrics-$d.json"
  done
  nice -n 10 "$plan" metrics --case "server/cases/$case.json" --result "$out/$case.json" \
    --view-lao-deg 90 > "$out/$case.metrics-lao90.json"
  nice -n 10 "$plan" metrics --case "server/cases/$case.json" --result "$out/$case.json" \
    --fluoro-png "$out/$case.png" > /dev/null
done
python3 - "$out" $cases <<'PY'
import json, os, sys
out = sys.argv[1]
pct = lambda x: "–" if x is None else f"{100 * x:.1f} %"
print("| case | status | CESR δ=0.10 | CESR δ=0.25 | CESR δ=0.50 | 2D CESR AP | 2D CESR LAO 90 | packing density | L inside | neck coverage (δ=0.25) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for case in sys.argv[2:]:
    if not os.path.exists(f"{out}/{case}.metrics-0.25.json"):
        continue
    m = {d: json.load(open(f"{out}/{case}.metrics-{d}.json")) for d in ["0.1", "0.25", "0.5", "lao90"]}
    status = json.load(open(f"{out}/{case}.json")).get("status", "?")
    r = m["0.25"]
    print(f"| {case} | {status} | {pct(m['0.1']['cesr'])} | {pct(r['cesr'])} | {pct(m['0.5']['cesr'])} | "
          f"{pct(r['cesr_2d'])} | {pct(m['lao90']['cesr_2d'])} | {pct(r['packing_density'])} | "
          f"{1e3 * r['length_inside_m'][0]:.1f} mm | {pct(r['neck_coverage'])} |")
PY

# CESR (%) against the coverage distance for the closed sacs (spheres, ellipsoid).
echo
echo "| δ (mm) | 0.10 | 0.15 | 0.20 | 0.25 | 0.30 | 0.35 | 0.40 | 0.50 |"
echo "|---|---|---|---|---|---|---|---|---|"
for case in $cases; do
  case $case in sidewall-*) continue ;; esac
  [ -s "$out/$case.json" ] || continue
  row="| $case |"
  for d in 0.10 0.15 0.20 0.25 0.30 0.35 0.40 0.50; do
    v=$(nice -n 10 "$plan" metrics --case "server/cases/$case.json" --result "$out/$case.json" \
          --coverage-distance-mm $d | python3 -c 'import json, sys; print("%.1f" % (100 * json.load(sys.stdin)["cesr"]))')
    row="$row $v |"
  done
  echo "$row"
done
