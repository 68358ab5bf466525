#!/usr/bin/env bash
# Runs the benchmarks, keeps their outputs under BUILD/bench/ and writes
# docs/BENCHMARKS.md (scripts/bench_report.py). Takes 15 to 25 minutes on the
# 2-core machine: most of it is the whole deployments (set COILSIM_BENCH_QUICK=1
# to skip them; COILSIM_BENCH_KEEP=1 keeps a whole deployment whose result is
# already in BUILD/bench/, from an earlier run of the same code). The five-coil
# embolization (each of its five runs) is stopped after COILSIM_BENCH_EMBOLIZATION_S seconds of wall
# time (default 1500): among the rigid detached coils a coil can jam step after
# step at about 0.8 s a step, and the report then tabulates the steps run.
set -euo pipefail
build="${1:-build}"
out="$build/bench"
mkdir -p "$out"
# A provenance note (figures measured apart from this run) holds only for the run it was written for.
[ "${COILSIM_BENCH_KEEP:-0}" = 1 ] || rm -f "$out/provenance.md"
echo "bench: coil mechanics (free motion, block solve)"
"$build/bin/coilsim_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/physics.json" --benchmark_out_format=json
echo "bench: step time against active contacts (deploys the coil first: several minutes)"
"$build/bin/coilsim_contact_bench" --benchmark_out="$out/contacts.json" --benchmark_out_format=json
echo "bench: live server (loop rate with 0 and 10 subscribers, command-to-state latency, deadman)"
"$build/bin/coilsim_live_bench" | tee "$out/live.json"
echo "bench: segmentation of the 256^3 aneurism.vti, end to end and per stage (skipped when the data is absent)"
if [ -e ../shared/data/volumes/aneurism.vti ]; then
  "$build/bin/coilsim_segment_bench" | tee "$out/segment.txt"
fi
keep() { [ "${COILSIM_BENCH_KEEP:-0}" = 1 ] && [ -s "$out/$1.result.json" ] && [ -s "$out/$1.timeline.csv" ]; }
if [ "${COILSIM_BENCH_QUICK:-0}" != 1 ]; then
  echo "bench: whole first-coil deployment into the 6 mm sphere at h = 1 ms and h = 10 ms (timelines)"
  keep sphere-3d-h1ms || "$build/bin/coilsim-server" --batch --case server/cases/sphere-3d.json \
    --result "$out/sphere-3d-h1ms.result.json" --timeline "$out/sphere-3d-h1ms.timeline.csv" || true
  echo "bench: the same deployment with the catheter tilted (1.5, 3 and 6 degrees either way about x and about y): other trajectories"
  for tilt in x+1.5 x-1.5 x+3 x-3 x+6 x-6 y+1.5 y-1.5 y+3 y-3 y+6 y-6; do
    python3 scripts/tilt_case.py server/cases/sphere-3d.json "$out/sphere-3d-tilt-$tilt.json" "${tilt:0:1}" "${tilt:1}" \
      "sphere-3d-tilt-$tilt"
    keep "sphere-3d-tilt-$tilt" || "$build/bin/coilsim-server" --batch --case "$out/sphere-3d-tilt-$tilt.json" \
      --result "$out/sphere-3d-tilt-$tilt.result.json" --timeline "$out/sphere-3d-tilt-$tilt.timeline.csv" || true
  done
  python3 - "$out/sphere-3d-h10ms.json" <<'PY'
import json, sys
c = json.load(open("server/cases/sphere-3d.json"))
c["name"] = "sphere-3d-h10ms"
c["time_step_s"] = 0.01
json.dump(c, open(sys.argv[1], "w"), indent=1)
PY
  keep sphere-3d-h10ms || "$build/bin/coilsim-server" --batch --case "$out/sphere-3d-h10ms.json" \
    --result "$out/sphere-3d-h10ms.result.json" --timeline "$out/sphere-3d-h10ms.timeline.csv" || true
  echo "bench: a whole embolization, five coils of 200 beams (1000 beams) into a 7 mm sphere (timeline)"
  # (a run stopped by the timeout writes no result: an older one must not stand beside its timeline)
  keep embolization-7mm || { rm -f "$out/embolization-7mm.result.json"; timeout "${COILSIM_BENCH_EMBOLIZATION_S:-1500}" \
    "$build/bin/coilsim-server" --batch --case server/cases/embolization-7mm.json \
    --gesture server/gestures/embolize-5.json --result "$out/embolization-7mm.result.json" \
    --timeline "$out/embolization-7mm.timeline.csv" || true; }
  echo "bench: the same embolization with the catheter tilted 2 degrees either way about x and about y: other trajectories"
  for tilt in x+2 x-2 y+2 y-2; do
    python3 scripts/tilt_case.py server/cases/embolization-7mm.json "$out/embolization-7mm-tilt-$tilt.json" "${tilt:0:1}" \
      "${tilt:1}" "embolization-7mm-tilt-$tilt"
    keep "embolization-7mm-tilt-$tilt" || { rm -f "$out/embolization-7mm-tilt-$tilt.result.json"
      timeout "${COILSIM_BENCH_EMBOLIZATION_S:-1500}" \
      "$build/bin/coilsim-server" --batch --case "$out/embolization-7mm-tilt-$tilt.json" \
      --gesture server/gestures/embolize-5.json --result "$out/embolization-7mm-tilt-$tilt.result.json" \
      --timeline "$out/embolization-7mm-tilt-$tilt.timeline.csv" || true; }
  done
fi
python3 scripts/bench_report.py "$build" docs/BENCHMARKS.md
echo "bench: outputs in $out/, summary in docs/BENCHMARKS.md"
