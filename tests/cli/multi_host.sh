#!/usr/bin/env bash
# Three hosts as Linux network namespaces on this machine, joined by a bridge in host A:
#   A (198.18.0.1): broker, coordinator, evaluator, landmarks/retrieval/paths/alignment workers
#   B (198.18.0.2), C (198.18.0.3): one grounding worker each
# over CURVE tcp on the bridge addresses (198.18.0.0/15 is the benchmarking range; the namespaces
# have no other interface and no default route, so no packet leaves them). The paper's five scans
# of val seen go through it, and episodes.jsonl must equal the in-process run's byte for byte.
# Also: a grounding worker in C whose key is not on the allow-list is refused (logged by the
# broker with its address and key) and serves nothing; a plain-tcp worker is refused at start.
# The clients' results come back over the wire: host A's processes run in a mount namespace of
# their own in which the clients' directory (their --out, and their TMPDIR) is an empty tmpfs,
# and `travel submit --out`, `travel navigate --coordinator` and `travel serve --coordinator`
# run on host B, each getting its full results there.
# Skips (77) when not root, when `ip netns` does not work here, or without any data.
set -euo pipefail
travel="$1"; source_dir="$2"
bin=$(cd "$(dirname "$travel")" && pwd)
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
data="${TRAVEL_DATA_ROOT:-$source_dir/../shared/data}"
if [ ! -f "$data/r2r/R2R_val_seen.json" ]; then
  data="$source_dir/data/demo"; scans=""
  [ -d "$data/r2r" ] || { echo "skipped: no R2R data at ${TRAVEL_DATA_ROOT:-$source_dir/../shared/data} and no demo world at $data"; exit 77; }
  echo "no R2R data: using the demo world $data"
fi
[ "$(id -u)" = 0 ] || { echo "skipped: network namespaces need root"; exit 77; }
command -v ip >/dev/null || { echo "skipped: no ip (iproute2)"; exit 77; }

id="trv$$"  # unique per run: parallel runs get their own namespaces
ns_a="$id-a"; ns_b="$id-b"; ns_c="$id-c"
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  for ns in "$ns_a" "$ns_b" "$ns_c"; do ip netns del "$ns" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/logs/*.log "$work"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done; exit 1; }

if ! ip netns add "$ns_a" 2>"$work/netns.err"; then echo "skipped: ip netns add failed: $(cat "$work/netns.err")"; exit 77; fi
ip netns add "$ns_b"; ip netns add "$ns_c"
for ns in "$ns_a" "$ns_b" "$ns_c"; do ip -n "$ns" link set lo up; done
if ! ip -n "$ns_a" link add br0 type bridge 2>"$work/bridge.err"; then
  echo "skipped: no bridge device in network namespaces: $(cat "$work/bridge.err")"; exit 77
fi
ip -n "$ns_a" addr add 198.18.0.1/24 dev br0
ip -n "$ns_a" link set br0 up
host_number=2
for ns in "$ns_b" "$ns_c"; do
  port="v$host_number"
  ip -n "$ns_a" link add "$port" type veth peer name eth0 netns "$ns"
  ip -n "$ns_a" link set "$port" master br0 up
  ip -n "$ns" addr add "198.18.0.$host_number/24" dev eth0
  ip -n "$ns" link set eth0 up
  host_number=$((host_number + 1))
done
for ns in "$ns_b" "$ns_c"; do
  ! ip -n "$ns" route | grep -q '^default' || fail "$ns has a default route"
done

# Keys: the servers (broker and coordinator, host A), the client, one per grounding host, a stranger.
for name in server client grounding-b grounding-c stranger; do "$travel" keygen --out "$work/keys/$name" >/dev/null; done
{ echo "# accepted by the broker and the coordinator"
  for name in server client grounding-b grounding-c; do grep -v '^#' "$work/keys/$name.pub"; done; } > "$work/keys/allowed"
broker=tcp://198.18.0.1:5555
coordinator=tcp://198.18.0.1:5556
config="$work/config.yaml"
cat "$source_dir/configs/local.yaml" > "$config"
cat >> "$config" <<YAML
services:
  broker: $broker
  coordinator: $coordinator
  workers: {grounding: 0}
  security:
    secret_key: $work/keys/server.key
    server_public_key: $work/keys/server.pub
    allow_list: $work/keys/allowed
YAML
selection=(--data "$data" --split val_seen)
[ -n "$scans" ] && selection+=(--scans "$scans")

# Baseline, in process (root namespace, no network).
start=$EPOCHREALTIME
"$travel" run --config "$source_dir/configs/local.yaml" "${selection[@]}" --out "$work/in-process" > "$work/in-process.log" 2>&1 ||
  fail "in-process run"
in_process_s=$(awk "BEGIN {print $EPOCHREALTIME - $start}")

# Host A: the launcher's processes (no grounding workers of its own), which cannot see the
# clients' directory: the evaluator cannot write their results for them.
mkdir -p "$work/logs" "$work/client/tmp"
touch "$work/client/on-the-clients-file-system"
ip netns exec "$ns_a" unshare --mount --propagation private \
  bash -c 'mount -t tmpfs travel-host-a "$1" && shift && exec "$@"' hide "$work/client" \
  "$bin/travel-launch" --config "$config" --data "$data" --log-dir "$work/logs" \
  > "$work/launch.out" 2> "$work/launch.log" &
pids+=($!)
wait_for_line() {  # FILE TEXT SECONDS
  for ((i = 0; i < $3 * 10; i++)); do grep -qF -- "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  return 1
}
wait_for_line "$work/launch.out" "ready coordinator=$coordinator" 120 || fail "host A's services not ready"

# A worker with plain tcp off loopback is refused before it starts.
plain_config="$work/plain.yaml"
printf 'services:\n  broker: %s\n' "$broker" > "$plain_config"
if ip netns exec "$ns_b" "$bin/travel-grounding" --config "$plain_config" --data "$data" > "$work/plain.log" 2>&1; then
  fail "a plain-tcp worker to $broker started"
fi
grep -qF "refusing plain tcp on $broker" "$work/plain.log" || fail "no plain-tcp refusal naming $broker in plain.log"

# Hosts B and C: one grounding worker each; and the stranger in C.
ip netns exec "$ns_b" "$bin/travel-grounding" --config "$config" --data "$data" \
  --secret-key "$work/keys/grounding-b.key" > "$work/grounding-b.out" 2> "$work/grounding-b.log" &
pids+=($!)
ip netns exec "$ns_c" "$bin/travel-grounding" --config "$config" --data "$data" \
  --secret-key "$work/keys/grounding-c.key" > "$work/grounding-c.out" 2> "$work/grounding-c.log" &
pids+=($!)
ip netns exec "$ns_c" "$bin/travel-grounding" --config "$config" --data "$data" \
  --secret-key "$work/keys/stranger.key" > "$work/stranger.out" 2> "$work/stranger.log" &
stranger_pid=$!
pids+=($stranger_pid)
stranger_key=$(grep -v '^#' "$work/keys/stranger.pub")
wait_for_line "$work/logs/broker.log" "refused CURVE peer 198.18.0.3 with public key $stranger_key" 60 ||
  fail "the broker did not log refusing the stranger (198.18.0.3, $stranger_key)"

# The run, submitted from host A with the client's key.
start=$EPOCHREALTIME
ip netns exec "$ns_a" "$travel" submit --coordinator "$coordinator" "${selection[@]}" --out "$work/multi-host" \
  --secret-key "$work/keys/client.key" --server-public-key "$work/keys/server.pub" > "$work/submit.log" 2>&1 ||
  fail "travel submit across hosts"
multi_host_s=$(awk "BEGIN {print $EPOCHREALTIME - $start}")

cmp "$work/in-process/episodes.jsonl" "$work/multi-host/episodes.jsonl" ||
  fail "episodes.jsonl differs between the in-process and the multi-host run"
episodes=$(wc -l < "$work/multi-host/episodes.jsonl")
errors=$(python3 -c "import json; print(json.load(open('$work/multi-host/summary.json'))['errors'])")
[ "$errors" = 0 ] || fail "$errors episodes ended in error"

# Clients on host B, their directory out of host A's sight.
ip netns exec "$ns_a" nsenter --target "$(pgrep -f "travel-evaluator.*$config" | head -1)" --mount \
  test -e "$work/client/on-the-clients-file-system" && fail "host A's evaluator sees the clients' directory"
client_keys=(--secret-key "$work/keys/client.key" --server-public-key "$work/keys/server.pub")
export TMPDIR="$work/client/tmp"
start=$EPOCHREALTIME
ip netns exec "$ns_b" "$travel" submit --coordinator "$coordinator" "${selection[@]}" --out "$work/client/submit" \
  "${client_keys[@]}" > "$work/submit-b.log" 2>&1 || fail "travel submit from host B"
client_submit_s=$(awk "BEGIN {print $EPOCHREALTIME - $start}")
for file in episodes.jsonl predictions.json summary.md; do
  cmp "$work/in-process/$file" "$work/client/submit/$file" || fail "host B's $file differs from the in-process run's"
done
# One episode of the split, asked of the services by travel navigate and travel serve on host B.
read -r scan start heading instruction < <(python3 - "$data/r2r/R2R_val_seen.json" "$scans" <<'PY'
import json, sys
scans = set(filter(None, sys.argv[2].split(",")))
e = next(e for e in json.load(open(sys.argv[1])) if not scans or e["scan"] in scans)
print(e["scan"], e["path"][0], e.get("heading", 0.0), e["instructions"][0].replace("\n", " "))
PY
)
"$travel" navigate --config "$source_dir/configs/local.yaml" --data "$data" --scan "$scan" --start "$start" \
  --heading "$heading" --json "$instruction" > "$work/navigate-here.json" 2> "$work/navigate-here.log" ||
  fail "travel navigate in process"
ip netns exec "$ns_b" "$travel" navigate --config "$config" --data "$data" --coordinator "$coordinator" \
  "${client_keys[@]}" --scan "$scan" --start "$start" --heading "$heading" --json "$instruction" \
  > "$work/navigate-b.json" 2> "$work/navigate-b.log" || fail "travel navigate --coordinator from host B"
cmp "$work/navigate-here.json" "$work/navigate-b.json" || fail "host B's navigate record differs from the in-process one"
ip netns exec "$ns_b" "$travel" serve --config "$config" --data "$data" --coordinator "$coordinator" \
  "${client_keys[@]}" --http 127.0.0.1:0 > "$work/serve-b.out" 2> "$work/serve-b.log" &
serve_pid=$!
pids+=($serve_pid)
wait_for_line "$work/serve-b.out" "listening http://127.0.0.1:" 60 || fail "travel serve on host B did not listen"
url=$(sed -n 's/^listening //p' "$work/serve-b.out")
for round in 1 2; do
  ip netns exec "$ns_b" python3 - "$url" "$scan" "$start" "$heading" "$instruction" > "$work/serve-b-$round.json" <<'PY' ||
import json, sys, urllib.request
url, scan, start, heading, instruction = sys.argv[1:]
body = json.dumps({"scan": scan, "start": start, "heading": float(heading), "instruction": instruction}).encode()
request = urllib.request.Request(url + "/v1/navigate", body, {"Content-Type": "application/json"})
print(json.dumps(json.load(urllib.request.urlopen(request, timeout=60)), sort_keys=True))
PY
    fail "travel serve --coordinator on host B: request $round"
  python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1])), sort_keys=True))" "$work/navigate-here.json" |
    cmp - "$work/serve-b-$round.json" || fail "host B's serve answer $round differs from the in-process record"
done
kill "$serve_pid"; wait "$serve_pid" 2>/dev/null || true
[ -z "$(ls -A "$work/client/tmp")" ] || fail "the clients left files in their TMPDIR: $(ls "$work/client/tmp")"
echo "host B: travel submit ($episodes episodes, ${client_submit_s}s), travel navigate and two travel serve requests got their full results over the wire"

# Both remote hosts served grounding; the stranger served nothing.
kill "$stranger_pid"; wait "$stranger_pid" 2>/dev/null || true
grep -q "stopped after 0 requests" "$work/stranger.log" || fail "the stranger worker served requests"
for host in b c; do
  pid_index=$([ $host = b ] && echo 1 || echo 2)
  kill "${pids[$pid_index]}"; wait "${pids[$pid_index]}" 2>/dev/null || true
  served=$(sed -n 's/.*stopped after \([0-9]*\) requests.*/\1/p' "$work/grounding-$host.log")
  [ -n "$served" ] && [ "$served" -gt 0 ] || fail "the grounding worker on host $host served no requests"
  echo "grounding worker on host $host served $served requests"
done
echo "multi-host: $episodes episodes submitted, $episodes completed, 0 lost, $errors errors; identical to in-process"
printf 'time: in-process %.1f s, multi-host submission %.1f s\n' "$in_process_s" "$multi_host_s"
