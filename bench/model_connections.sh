#!/usr/bin/env bash
# Connections and wall time of 2,000 chat completions at 10 ms server latency, the model
# client keeping its connections (the default) and opening one per request (--no-keep-alive),
# 16 caller threads, max_concurrency 8; against a server with TCP_NODELAY (as asyncio servers)
# and one with Nagle's algorithm on (cpp-httplib's default). BENCHMARKS.md "Model cost: connections".
set -euo pipefail
bin=${1:-build/bin}
for mode in keep-alive no-keep-alive keep-alive-nagle no-keep-alive-nagle; do
  log=$(mktemp)
  nagle=""; case "$mode" in *nagle) nagle=--nagle ;; esac
  echo "$mode:"
  "$bin/travel-bench-model-server" --port 0 --delay-ms 10 --threads 32 $nagle > "$log" &
  server=$!
  for _ in $(seq 100); do grep -q listening "$log" && break; sleep 0.05; done
  port=$(awk '/listening/ {print $2}' "$log")
  flag=""; case "$mode" in no-keep-alive*) flag=--no-keep-alive ;; esac
  "$bin/travel-bench-model-calls" --base-url "http://127.0.0.1:$port/v1" --requests 2000 --threads 16 --max-concurrency 8 $flag
  echo "  server: $(curl -s "http://127.0.0.1:$port/stats")"
  kill "$server"; wait "$server" 2>/dev/null || true; rm -f "$log"
done
