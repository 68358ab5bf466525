#!/usr/bin/env bash
# Runs the benchmarks and keeps their JSON under BUILD/bench/.
set -euo pipefail
build="${1:-build}"
mkdir -p "$build/bench"
"$build/bin/coilsim_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$build/bench/physics.json" --benchmark_out_format=json
echo "bench: JSON in $build/bench/physics.json"
