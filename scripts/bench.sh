#!/usr/bin/env bash
# Runs the benchmarks and keeps their JSON under BUILD/bench/.
set -euo pipefail
build="${1:-build}"
mkdir -p "$build/bench"
"$build/bin/coilsim_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$build/bench/physics.json" --benchmark_out_format=json
echo "bench: contact steps in the sphere case (deploys the coil first: several minutes)"
"$build/bin/coilsim_contact_bench" --benchmark_out="$build/bench/contacts.json" --benchmark_out_format=json
echo "bench: live server (loop rate with 0 and 10 subscribers, deadman latency: about 40 s)"
"$build/bin/coilsim_live_bench" | tee "$build/bench/live.json"
echo "bench: segmentation of the 256^3 aneurism.vti, end to end and per stage (skipped when the data is absent)"
if [ -e ../shared/data/volumes/aneurism.vti ]; then
  "$build/bin/coilsim_segment_bench" | tee "$build/bench/segment.txt"
fi
echo "bench: JSON in $build/bench/physics.json, contacts.json and live.json; segment.txt"
