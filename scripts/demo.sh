#!/usr/bin/env bash
# The demo on built-in defaults: the server in batch mode deploys the
# built-in case (a 100 mm helical coil into free space) and writes its result.
set -euo pipefail
build="${1:-build}"
out="$build/demo"
mkdir -p "$out"
echo "demo: batch run of the built-in default case"
"$build/bin/coilsim-server" --batch --result "$out/result.json"
echo "demo: the same coil with the 3D (framing) shape"
"$build/bin/coilsim-server" --batch --case server/cases/free-3d.json --result "$out/free-3d.json"
echo "demo: a gesture (push, pause, pull, rotate, target length)"
"$build/bin/coilsim-server" --batch --case server/cases/free-helical.json \
  --gesture server/gestures/push-pause-pull.json --result "$out/gesture.json"
echo
echo "demo: results (final node positions, step times, status):"
ls -1 "$out"/*.json
