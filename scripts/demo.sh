#!/usr/bin/env bash
# The demo on built-in defaults: the whole system on one machine (loopback).
#   1. coilsim-server (live) on its built-in phantom, with a session log;
#   2. coilsim record: the session's topics into an MCAP file;
#   3. coilsim gesture: a client deploys the first coil over DDS;
#   4. the server stops (SIGINT); its session log is replayed in lockstep and
#      must give the live run's final coil bit for bit;
#   5. the clinical metrics of the final coil and its simulated fluoroscopic
#      view (coilsim-plan metrics); coilsim export: the recording as a VTK
#      time series for ParaView;
#   6. the segmentation of a phantom angiography (coilsim-segment);
#   7. batch runs of the free-space default case and a gesture.
# Everything it writes goes under BUILD/demo/; the paths are printed at the end.
set -euo pipefail
build="${1:-build}"
bin="$build/bin"
out="$build/demo"
domain="${COILSIM_DEMO_DOMAIN:-42}"
session="demo-$$"
mkdir -p "$out"
rm -rf "$out/vtk"
server_pid=""
record_pid=""
cleanup() {
  [ -n "$record_pid" ] && kill -INT "$record_pid" 2>/dev/null || true
  [ -n "$server_pid" ] && kill -INT "$server_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT

echo "demo: live server on the built-in phantom (domain $domain, session $session)"
"$bin/coilsim-server" --domain "$domain" --session "$session" --session-log "$out/session.jsonl" \
  2>"$out/server.log" &
server_pid=$!
"$bin/coilsim" record --out "$out/session.mcap" --domain "$domain" --session "$session" >"$out/record.txt" 2>&1 &
record_pid=$!
sleep 1
echo "demo: a gesture client deploys the coil over DDS (the server runs slower than real time"
echo "      once the coil touches the wall; the gesture follows its simulated time)"
"$bin/coilsim" gesture server/gestures/deploy-phantom.json --wait-settle 0.3 --domain "$domain" \
  --session "$session" --client-id demo-gesture
echo "demo: the last metrics of the session:"
"$bin/coilsim" monitor --topics metrics --duration 0.5 --domain "$domain" --session "$session" | tail -1 || true
kill -INT "$record_pid"; wait "$record_pid" || true; record_pid=""
kill -INT "$server_pid"; wait "$server_pid" || true; server_pid=""
cat "$out/record.txt"
tail -2 "$out/server.log"

echo "demo: lockstep replay of the session log"
"$bin/coilsim-server" --replay "$out/session.jsonl" --result "$out/replay.json"
echo "demo: clinical metrics of the final coil and the simulated fluoroscopic view"
"$bin/coilsim-plan" metrics --case server/cases/phantom-sphere.json --result "$out/replay.json" \
  --fluoro-png "$out/fluoro.png" >"$out/metrics.json"
grep -E '"(cesr|cesr_2d|packing_density|neck_coverage)"' "$out/metrics.json" | tr -d ' ,' | sed 's/^/  /' || true
echo "demo: the recording as VTK files"
"$bin/coilsim" export "$out/session.mcap" --out "$out/vtk" --every 5

echo "demo: segmentation of a phantom angiography (volume -> threshold -> marching cubes -> active surface -> sac)"
"$bin/coilsim-segment" phantom --out "$out/phantom"
# seed and neck plane of the default (sidewall) phantom, as phantom.json gives them
"$bin/coilsim-segment" run --input "$out/phantom/volume.mha" --out "$out/segmentation" \
  --seed 0,0,4.236 --neck-point 0,0,2.25 --neck-normal 0,0,1

echo "demo: batch runs: the free-space default case, then a gesture"
"$bin/coilsim-server" --batch --result "$out/result.json" 2>&1 | tail -2
"$bin/coilsim-server" --batch --case server/cases/free-helical.json \
  --gesture server/gestures/push-pause-pull.json --result "$out/gesture.json" 2>&1 | tail -2

echo
echo "demo: files to open:"
echo "  $out/session.mcap      the recorded session (MCAP: Foxglove, coilsim replay/export)"
echo "  $out/session.jsonl     the server's session log (coilsim-server --replay)"
echo "  $out/replay.json       the lockstep replay (matches_live)"
echo "  $out/vtk/coil.pvd      the coil over time, with $out/vtk/wall.vtp (ParaView)"
echo "  $out/fluoro.png        the simulated fluoroscopic view (front), $out/metrics.json its metrics"
echo "  $out/segmentation/     wall.stl, sac.stl, morphology.json of the segmented phantom ($out/phantom/)"
echo "  $out/result.json, $out/gesture.json   batch results"
