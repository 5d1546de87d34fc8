#!/usr/bin/env bash
# Throughput of services that are already running (the deployment's steady state; not a timed
# test): travel-launch once, then `travel submit` of the whole split several times, against
# one in-process run of the same config.
#
#   bench/running_services.sh [BIN_DIR] [OUT_DIR] [CONFIG] [SUBMISSIONS]
#
# Prints, per submission, the client's episodes/s and latency (from sending an episode to its
# EpisodeDone) and the CPU seconds each service process spent on it (utime + stime from /proc);
# the first submission finds every worker without the split's scans loaded, the later ones
# find them loaded. Checks that every submission's episodes.jsonl is byte-identical to the
# in-process run's. Extra `travel-launch` options go in TRAVEL_LAUNCH_ARGS. PAIRED=1 runs the
# in-process command again before each submission (the services idle meanwhile) and prints
# the submission's wall time over that run's: a ratio from one phase of a noisy machine.
set -euo pipefail
bin=${1:-build/bin}
out=${2:-out/bench-running}
config=${3:-configs/paper.yaml}
submissions=${4:-3}
data=${TRAVEL_DATA_ROOT:-../shared/data}
split=${SPLIT:-val_seen}
rm -rf "$out"
mkdir -p "$out"
"$bin/travel" run --config "$config" --data "$data" --split "$split" --out "$out/in-process" >"$out/in-process.log" 2>&1
grep -h "timing (" "$out/in-process.log" | sed "s/^.*timing/in-process: timing/"

# shellcheck disable=SC2086
"$bin/travel-launch" --config "$config" --data "$data" --ipc-dir "$out/ipc" --log-dir "$out/logs" ${TRAVEL_LAUNCH_ARGS:-} \
  >"$out/launch.out" 2>"$out/launch.err" &
launcher=$!
trap 'kill -TERM $launcher 2>/dev/null || true; wait $launcher 2>/dev/null || true' EXIT
started=$(date +%s.%N)
for _ in $(seq 1 600); do grep -q '^ready' "$out/launch.out" 2>/dev/null && break; sleep 0.2; done
grep -q '^ready' "$out/launch.out" || { echo "services did not start:" >&2; tail -5 "$out/launch.err" >&2; exit 1; }
echo "services ready after $(echo "$(date +%s.%N) - $started" | bc) s"

cpu() {  # pid name cpu-ticks, of every service process
  for p in $(pgrep -P "$launcher"); do
    echo "$p $(basename "$(tr '\0' ' ' </proc/$p/cmdline | cut -d' ' -f1)") $(awk '{print $14 + $15}' /proc/$p/stat)"
  done | sort
}
bad=0
for i in $(seq 1 "$submissions"); do
  if [ "${PAIRED:-0}" = 1 ]; then
    "$bin/travel" run --config "$config" --data "$data" --split "$split" --out "$out/in-process-$i" >"$out/in-process-$i.log" 2>&1
    paired=$(grep -ho "timing (in-process): wall [0-9.]* s" "$out/in-process-$i.log" | grep -o "[0-9.]* s$" | cut -d' ' -f1)
  fi
  cpu >"$out/cpu-before"
  "$bin/travel" submit --coordinator "ipc://$out/ipc/coordinator.ipc" --data "$data" --split "$split" \
    --out "$out/submission-$i" >"$out/submission-$i.log" 2>&1
  cpu >"$out/cpu-after"
  same=yes
  cmp -s "$out/in-process/episodes.jsonl" "$out/submission-$i/episodes.jsonl" || { same=NO; bad=1; }
  echo "submission $i: $(grep -ho '[0-9.]* episodes/s, latency p50 [0-9]* ms, p99 [0-9]* ms' "$out/submission-$i.log"), identical to in-process: $same"
  if [ "${PAIRED:-0}" = 1 ]; then
    took=$(grep -ho '[0-9.]* episodes/s' "$out/submission-$i.log" | head -1 | cut -d' ' -f1)
    episodes=$(wc -l <"$out/submission-$i/episodes.jsonl")
    echo "  paired: in-process wall $paired s, submission $(echo "scale=3; $episodes / $took" | bc) s, ratio $(echo "scale=2; $episodes / $took / $paired" | bc)x"
  fi
  join "$out/cpu-before" "$out/cpu-after" |
    awk '{cpu[$2] += ($5 - $3) / 100; total += ($5 - $3) / 100}
         END {line = ""; for (n in cpu) line = line sprintf(" %s %.2f", n, cpu[n]); printf "  CPU s:%s; all %.2f\n", line, total}'
done
exit $bad
