#!/usr/bin/env bash
# Load drill: 20,000 episodes submitted at once to the service pipeline (travel-launch over
# ipc://), then a run against a slow grounding stage. Shows the coordinator's memory does not
# grow with the submission (it holds at most `services.window` episodes in flight and, per
# run, `window` unfinished; the client streams under that credit) and that a slow stage slows
# the submission instead of growing queues.
#
#   bench/load_20k.sh [BIN_DIR] [OUT_DIR] [DATA_ROOT]
#
# Defaults: build/bin, out/load, ../shared/data. EPISODES (20000) are the five paper scans'
# val-seen episodes replicated with new path ids; CONFIG (configs/paper.yaml) is the config of
# the 20,000; SLOW_EPISODES (500) the episodes of the slow phase, run with SLOW_CONFIG
# (configs/local.yaml: every node within 7 steps is grounded, so grounding is the heavy stage)
# and one grounding worker throttled to a tenth of its speed (SIGSTOP 900 ms / SIGCONT 100 ms,
# in a loop; STOP_S / CONT_S change it). PHASES ("full slow") picks the phases.
# Every second it samples VmRSS and VmHWM (/proc/PID/status) of the coordinator, the evaluator
# and the client, and the coordinator journal's length (= episodes finished); the coordinator
# logs "load: ... in flight, ... queued" every 5 s. Writes OUT/<phase>/samples.csv, the
# client's `/usr/bin/time -v` in OUT/<phase>/time.txt, and prints a Markdown summary.
set -euo pipefail
bin=$(realpath "${1:-build/bin}")
out=$(realpath -m "${2:-out/load}")
data=$(realpath "${3:-../shared/data}")
config=$(realpath "${CONFIG:-configs/paper.yaml}")
episodes=${EPISODES:-20000}
slow_episodes=${SLOW_EPISODES:-500}
slow_config=$(realpath "${SLOW_CONFIG:-configs/local.yaml}")
stop_s=${STOP_S:-0.9}
cont_s=${CONT_S:-0.1}
phases=${PHASES:-full slow}
mkdir -p "$out"
launcher_pid=
throttle_pid=
cleanup() {
  [ -n "$throttle_pid" ] && kill "$throttle_pid" 2>/dev/null
  [ -n "$launcher_pid" ] && kill -TERM "$launcher_pid" 2>/dev/null && wait "$launcher_pid" 2>/dev/null
  true
}
trap cleanup EXIT

make_episodes() {  # $1 = count, $2 = file
  python3 - "$data" "$1" "$2" <<'PY'
import json, sys
data, count, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
scans = {"8WUmhLawc2A", "JeFG25nYj2p", "mJXqzFtmKg4", "r1Q1Z4BcV1o", "sT4fr6TAbpF"}
base = [e for e in json.load(open(f"{data}/r2r/R2R_val_seen.json")) if e["scan"] in scans]
out, made, copy = [], 0, 0
while made < count:
    for e in base:
        if made >= count: break
        e = dict(e, path_id=e["path_id"] + 100000 * copy)
        e["instructions"] = e["instructions"][: count - made]
        made += len(e["instructions"])
        out.append(e)
    copy += 1
json.dump(out, open(path, "w"))
PY
}

pid_of() { grep -o "$2: ready (pid [0-9]*)" "$1" | tail -1 | grep -o '[0-9]*)' | tr -d ')'; }
kib() { awk -v k="$2" '$1 == k":" {print $2}' "/proc/$1/status" 2>/dev/null || true; }

# One phase: $1 = name, $2 = episodes file, $3 = extra travel-launch args, $4 = throttle (yes/no),
# $5 = config.
phase() {
  local name=$1 file=$2 extra=$3 throttle=$4 config=$5 dir=$out/$1
  rm -rf "$dir" && mkdir -p "$dir"
  # shellcheck disable=SC2086
  "$bin/travel-launch" --config "$config" --data "$data" --ipc-dir "$dir/ipc" --log-dir "$dir/logs" $extra \
    >"$dir/launch.stdout" 2>"$dir/launch.log" &
  launcher_pid=$!
  for _ in $(seq 1200); do grep -q '^ready coordinator=' "$dir/launch.stdout" && break; sleep 0.1; done
  local coordinator coord_pid eval_pid
  coordinator=$(sed -n 's/^ready coordinator=//p' "$dir/launch.stdout")
  [ -n "$coordinator" ] || { tail "$dir/launch.log" >&2; exit 1; }
  coord_pid=$(pid_of "$dir/launch.log" coordinator)
  eval_pid=$(pid_of "$dir/launch.log" evaluator)
  if [ "$throttle" = yes ]; then
    local worker
    worker=$(pid_of "$dir/launch.log" grounding-0)
    ( while kill -STOP "$worker" 2>/dev/null; do sleep "$stop_s"; kill -CONT "$worker"; sleep "$cont_s"; done ) &
    throttle_pid=$!
  fi
  local started
  started=$(date +%s.%N)
  /usr/bin/time -v -o "$dir/time.txt" "$bin/travel" submit --coordinator "$coordinator" --episodes "$file" \
    --out "$dir/out" --run-id "load-$name" --timeout-s 300 >"$dir/submit.log" 2>&1 &
  local time_pid=$!
  echo "t_s,finished,coordinator_rss_kib,coordinator_hwm_kib,evaluator_rss_kib,evaluator_hwm_kib,client_rss_kib,client_hwm_kib" \
    >"$dir/samples.csv"
  while kill -0 "$time_pid" 2>/dev/null; do
    local client finished=0
    client=$(pgrep -P "$time_pid" -x travel || true)
    local journal="${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}/journals/load-$name.coordinator.journal"
    [ -f "$journal" ] && finished=$(($(wc -l <"$journal") - 1))
    echo "$(python3 -c "import time,sys; print(f'{time.time()-float(sys.argv[1]):.1f}')" "$started"),$finished,$(kib "$coord_pid" VmRSS),$(kib "$coord_pid" VmHWM),$(kib "$eval_pid" VmRSS),$(kib "$eval_pid" VmHWM),${client:+$(kib "$client" VmRSS)},${client:+$(kib "$client" VmHWM)}" \
      >>"$dir/samples.csv"
    sleep 1
  done
  wait "$time_pid" || { echo "travel submit failed:" >&2; tail "$dir/submit.log" >&2; exit 1; }
  # The final high-water marks, after the report was written.
  echo "final,,$(kib "$coord_pid" VmRSS),$(kib "$coord_pid" VmHWM),$(kib "$eval_pid" VmRSS),$(kib "$eval_pid" VmHWM),," >>"$dir/samples.csv"
  [ -n "$throttle_pid" ] && { kill "$throttle_pid"; wait "$throttle_pid" 2>/dev/null || true; throttle_pid=; kill -CONT "$worker" 2>/dev/null || true; }
  kill -TERM "$launcher_pid"; wait "$launcher_pid" || true; launcher_pid=
  grep -h "load:" "$dir/logs/coordinator.log" | sed -E 's/^.*load: //' >"$dir/load.txt" || true
}

make_episodes "$episodes" "$out/episodes-$episodes.json"
make_episodes "$slow_episodes" "$out/episodes-$slow_episodes.json"
for p in $phases; do
  case $p in
    full) phase full "$out/episodes-$episodes.json" "" no "$config" ;;
    slow) phase slow "$out/episodes-$slow_episodes.json" "--workers grounding=1" yes "$slow_config" ;;
  esac
done

python3 - "$out" $phases <<'PY'
import csv, json, os, re, sys
out, phases = sys.argv[1], sys.argv[2:]
print("| phase | episodes | wall s | episodes/s | coordinator peak RSS MiB | evaluator peak RSS MiB | client peak RSS MiB | max in flight | max queued | lines in episodes.jsonl |")
print("|---|---|---|---|---|---|---|---|---|---|")
for phase in phases:
    d = os.path.join(out, phase)
    rows = list(csv.DictReader(open(os.path.join(d, "samples.csv"))))
    mib = lambda key: max(int(r[key]) for r in rows if r[key]) / 1024
    client = 0
    for line in open(os.path.join(d, "time.txt")):
        if "Maximum resident set size" in line:
            client = int(line.split(":")[1]) / 1024
    elapsed = [l for l in open(os.path.join(d, "time.txt")) if "Elapsed (wall clock)" in l][0].rsplit(" ", 1)[1]
    wall = sum(float(part) * 60 ** i for i, part in enumerate(reversed(elapsed.split(":"))))
    inflight = queued = 0
    for l in open(os.path.join(d, "load.txt")):
        m = re.search(r"(\d+) episodes in flight, (\d+) queued", l)
        if m:
            inflight, queued = max(inflight, int(m[1])), max(queued, int(m[2]))
    lines = sum(1 for _ in open(os.path.join(d, "out", "episodes.jsonl")))
    n = json.load(open(os.path.join(d, "out", "summary.json")))["episodes"]
    print(f"| {phase} | {n} | {wall:.1f} | {n / wall:.1f} | {mib('coordinator_hwm_kib'):.1f} | {mib('evaluator_hwm_kib'):.1f} | "
          f"{client:.1f} | {inflight} | {queued} | {lines} |")
for phase in phases:  # the run over time: episodes finished and the coordinator's memory
    rows = [r for r in csv.DictReader(open(os.path.join(out, phase, "samples.csv"))) if r["finished"]]
    step = max(1, len(rows) // 12)
    print(f"\n{phase}: t s / finished / coordinator RSS MiB: " +
          ", ".join(f"{r['t_s']} / {r['finished']} / {int(r['coordinator_rss_kib']) / 1024:.1f}" for r in rows[::step]))
PY
