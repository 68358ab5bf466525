#!/usr/bin/env bash
# An MCAP file written by `coilsim record` during a live session is read by the
# official TypeScript reader @mcap/core (installed from npm into a scratch
# folder): channels, schemas and message counts must match what the recorder
# says it wrote. Exits 77 (skipped) when node or npm is missing or the npm
# registry cannot be reached.
# Usage: mcap_ts_test.sh SERVER CLI CASES_DIR READER_MJS
set -euo pipefail
server_bin=$1 cli=$2 cases=$3 reader=$4
domain=${COILSIM_TEST_DOMAIN:-176}
session=mcap-ts-$$
work=$(mktemp -d)
server_pid=
cleanup() {
  if [ -n "$server_pid" ]; then kill -TERM "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "SKIP: node or npm is not installed"; exit 77
fi
if ! (cd "$work" && timeout 240 npm install --no-audit --no-fund --silent @mcap/core >npm.log 2>&1); then
  echo "SKIP: npm could not install @mcap/core (registry unreachable?)"; tail -5 "$work/npm.log" || true; exit 77
fi
cp "$reader" "$work/read_mcap.mjs"

"$server_bin" --case "$cases/free-helical.json" --domain "$domain" --session "$session" \
  --no-session-log 2>"$work/server.err" &
server_pid=$!
"$cli" record --out "$work/session.mcap" --duration 4 --json --domain "$domain" --session "$session" \
  >"$work/recorded.json" &
record_pid=$!
sleep 1
"$cli" send push --speed-mm-per-s 10 --hold 1.5 --domain "$domain" --session "$session" --client-id mcap-ts
wait "$record_pid"
cat "$work/recorded.json"
(cd "$work" && node read_mcap.mjs session.mcap recorded.json)
