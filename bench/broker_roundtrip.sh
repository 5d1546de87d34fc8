#!/usr/bin/env bash
# Messaging alone: echo requests per second through travel-broker and two travel-echo-worker
# processes on ipc://, with and without batches (not a timed test).
#
#   bench/broker_roundtrip.sh [BIN_DIR] [REQUESTS]
#
# For each worker batch size (1: one request per message, the Majordomo way; 32: what
# services.worker_batch gives the stage workers) and 1 or 64 requests in flight, prints the
# line of travel-bench-broker-roundtrip.
set -euo pipefail
bin=${1:-build/bin}
requests=${2:-20000}
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$dir"' EXIT
for batch in 1 32; do
  "$bin/travel-broker" --bind "ipc://$dir/broker.ipc" --log-level warn >/dev/null &
  broker=$!
  sleep 0.3
  workers=()
  for _ in 1 2; do
    "$bin/travel-echo-worker" --broker "ipc://$dir/broker.ipc" --batch "$batch" --log-level warn >/dev/null &
    workers+=($!)
  done
  sleep 0.5
  for in_flight in 1 64; do
    echo -n "worker batch $batch: "
    "$bin/travel-bench-broker-roundtrip" --broker "ipc://$dir/broker.ipc" --in-flight "$in_flight" --requests "$requests"
  done
  kill "${workers[@]}" "$broker"
  wait "${workers[@]}" "$broker" 2>/dev/null || true
done
