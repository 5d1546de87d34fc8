#!/usr/bin/env bash
# The pipeline against a model that answers in seconds (not a timed test): the paper's procedure
# (configs/paper.yaml) with VLM grounding on the five paper scans, against
# travel-bench-model-server answering each call after DELAY_MS, with 429 / 503 / malformed
# replies on about 3 in 10 prompts' first ask (--faults). Every run gets a fresh reply cache, so
# it asks each distinct prompt once; a prompt the server answered twice is a call made twice.
#
#   bench/model_latency.sh [BIN_DIR] [OUT_DIR] [PHASES...]
#
# PHASES (default: defaults concurrency in-process):
#   defaults      `travel run --mode services` with every services setting at its default, one
#                 grounding worker, max_concurrency 8, at DELAYS (default "100 2000") ms; then the
#                 same in-process against the same faults (the server is restarted between runs),
#                 and the two episodes.jsonl compared without usage.
#   concurrency   calls/s of one grounding worker at 100 ms for MAX_CONCURRENCY_SWEEP ("1 4 8 32").
#   in-process    `travel run` in-process on one scan (IN_PROCESS_SCAN, 21 episodes) at 500 ms,
#                 max_concurrency 8: calls/s against max_concurrency / latency.
#   drills        two grounding workers at 100 ms (travel-launch over ipc://, `travel submit`),
#                 and once 200 calls are answered: grounding-0 SIGSTOPped for 30 s then continued;
#                 grounding-0 killed (-9); the model server stopped for 20 s and started again;
#                 the model server stopped for good (unreachable_timeout_s: 10). Each against the
#                 undisturbed in-process run (the same faults).
# DATA (default ../shared/data). Prints one Markdown table per phase.
set -euo pipefail
bin=${1:-build/bin}
out=${2:-out/bench-model-latency}
shift $(( $# > 2 ? 2 : $# )) || true
phases=("$@")
[ ${#phases[@]} -gt 0 ] || phases=(defaults concurrency in-process)
data=${DATA:-../shared/data}
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
mkdir -p "$out"
out=$(cd "$out" && pwd)
"$bin/travel-bench-write-panoramas" "$data" "$out/images" ${scans//,/ } >&2

server=
stop_server() { if [ -n "$server" ]; then kill "$server" 2>/dev/null; wait "$server" 2>/dev/null || true; server=; fi; }
trap stop_server EXIT
# start_server DELAY_MS [--faults]: a fresh stand-in (nothing asked yet); sets $port.
start_server() {
  stop_server
  "$bin/travel-bench-model-server" --delay-ms "$1" --threads 512 ${2:-} >"$out/server.out" 2>"$out/server.log" &
  server=$!
  for _ in $(seq 100); do grep -q listening "$out/server.out" && break; sleep 0.05; done
  port=$(awk '/listening/ {print $2}' "$out/server.out")
  [ -n "$port" ] || { echo "stand-in model server did not start" >&2; exit 1; }
}
# write_config NAME MAX_CONCURRENCY [GROUNDING_WORKERS [EXTRA_YAML]]: paper.yaml with VLM
# grounding at $port, default services.
write_config() {
  python3 - "$out/$1.yaml" "$2" "$port" "$out" "$1" "$data" "${3:-1}" "${4:-}" <<'PY'
import sys, yaml
target, concurrency, port, out, name, data, workers, extra = sys.argv[1:]
c = yaml.safe_load(open("configs/paper.yaml"))
c["data_root"] = data
c["backends"]["grounding"] = {
    "kind": "vlm", "base_url": f"http://127.0.0.1:{port}/v1", "model": "stand-in",
    "cache": f"{out}/{name}-replies.sqlite", "max_concurrency": int(concurrency),
    "image_root": f"{out}/images", "image_max_side": 32}
if extra:
    c["backends"]["grounding"].update(yaml.safe_load(extra))
c["services"] = {"workers": {"grounding": int(workers)}, "log_dir": f"{out}/logs-{name}"}
yaml.safe_dump(c, open(target, "w"))
PY
  rm -f "$out/$1-replies.sqlite"
}
# run NAME MODE [SCANS]: prints "<wall s> <calls> <answered twice> <faults> <max in flight>".
run() {
  local name=$1 mode=$2 only=${3:-$scans}
  local start end
  start=$(date +%s.%N)
  "$bin/travel" run --mode "$mode" --config "$out/$name.yaml" --split val_seen --scans "$only" --out "$out/$name" \
    >"$out/$name.log" 2>&1 || true
  end=$(date +%s.%N)
  python3 - "$start" "$end" "$(curl -s "http://127.0.0.1:$port/stats")" <<'PY'
import json, sys
start, end, stats = float(sys.argv[1]), float(sys.argv[2]), json.loads(sys.argv[3])
print(f"{end - start:.1f} {stats['answers']} {stats['answered_twice']} {stats['faults']} {stats['max_in_flight']}")
PY
}
summary() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(s['episodes'], s.get('errors', 0))" "$out/$1/summary.json"; }
same_results() {
  python3 - "$out/$1/episodes.jsonl" "$out/$2/episodes.jsonl" <<'PY'
import json, sys
def rows(f):
    out = []
    for line in open(f):
        r = json.loads(line); r.pop("usage", None); out.append(json.dumps(r, sort_keys=True))
    return out
print("yes" if rows(sys.argv[1]) == rows(sys.argv[2]) else "NO")
PY
}

for phase in "${phases[@]}"; do
  case $phase in
    defaults)
      echo "| model latency | mode | episodes | errors | wall s | calls | calls/s | prompts answered twice | faults met | most in flight | same as in-process |"
      echo "|---|---|---|---|---|---|---|---|---|---|---|"
      for delay in ${DELAYS:-100 2000}; do
        start_server "$delay" --faults
        write_config "defaults-$delay-services" 8
        read -r wall calls twice faults most <<<"$(run "defaults-$delay-services" services)"
        read -r episodes errors <<<"$(summary "defaults-$delay-services")"
        start_server "$delay" --faults
        write_config "defaults-$delay-in-process" 8
        read -r iwall icalls itwice ifaults imost <<<"$(run "defaults-$delay-in-process" in-process)"
        read -r iepisodes ierrors <<<"$(summary "defaults-$delay-in-process")"
        same=$(same_results "defaults-$delay-services" "defaults-$delay-in-process")
        echo "| $delay ms | services | $episodes | $errors | $wall | $calls | $(python3 -c "print(round($calls / $wall))") | $twice | $faults | $most | $same |"
        echo "| $delay ms | in-process | $iepisodes | $ierrors | $iwall | $icalls | $(python3 -c "print(round($icalls / $iwall))") | $itwice | $ifaults | $imost | |"
      done
      ;;
    concurrency)
      echo "| max_concurrency | episodes | errors | wall s | calls | calls/s | most in flight |"
      echo "|---|---|---|---|---|---|---|"
      for concurrency in ${MAX_CONCURRENCY_SWEEP:-1 4 8 32}; do
        start_server 100
        write_config "concurrency-$concurrency" "$concurrency"
        read -r wall calls twice faults most <<<"$(run "concurrency-$concurrency" services)"
        read -r episodes errors <<<"$(summary "concurrency-$concurrency")"
        echo "| $concurrency | $episodes | $errors | $wall | $calls | $(python3 -c "print(round($calls / $wall))") | $most |"
      done
      ;;
    in-process)
      echo "| mode | scan | model latency | max_concurrency | episodes | errors | wall s | calls | calls/s | target (80 % of 8 / 0.5 s) |"
      echo "|---|---|---|---|---|---|---|---|---|---|"
      scan=${IN_PROCESS_SCAN:-8WUmhLawc2A}
      start_server 500
      write_config in-process-500 8
      read -r wall calls twice faults most <<<"$(run in-process-500 in-process "$scan")"
      read -r episodes errors <<<"$(summary in-process-500)"
      echo "| in-process | $scan | 500 ms | 8 | $episodes | $errors | $wall | $calls | $(python3 -c "print(round($calls / $wall, 1))") | 12.8 |"
      ;;
    drills)
      echo "| drill | episodes | errors | lost | wall s | calls | prompts answered twice | same as in-process | exit |"
      echo "|---|---|---|---|---|---|---|---|---|"
      start_server 100 --faults
      write_config drills-in-process 8 2
      read -r wall calls twice faults most <<<"$(run drills-in-process in-process)"
      for drill in none freeze kill server-20s server-gone; do
        start_server 100 --faults
        extra=""
        [ "$drill" = server-gone ] && extra="{unreachable_timeout_s: 10}"
        write_config "drill-$drill" 8 2 "$extra"
        rm -rf "$out/drill-$drill" "$out/ipc-$drill"
        "$bin/travel-launch" --config "$out/drill-$drill.yaml" --data "$data" --ipc-dir "$out/ipc-$drill" \
          --log-dir "$out/logs-drill-$drill" >"$out/launch-$drill.out" 2>"$out/launch-$drill.err" &
        launcher=$!
        for _ in $(seq 600); do grep -q "^ready" "$out/launch-$drill.out" && break; sleep 0.1; done
        start=$(date +%s.%N)
        "$bin/travel" submit --coordinator "ipc://$out/ipc-$drill/coordinator.ipc" --data "$data" --split val_seen \
          --scans "$scans" --out "$out/drill-$drill" --timeout-s 120 >"$out/submit-$drill.log" 2>&1 &
        submit=$!
        for _ in $(seq 600); do
          [ "$(curl -s "http://127.0.0.1:$port/requests")" -ge 200 ] 2>/dev/null && break; sleep 0.1
        done
        worker=$(grep -o "grounding-0: ready (pid [0-9]*" "$out/launch-$drill.err" | tail -1 | grep -o "[0-9]*$")
        case $drill in
          freeze) kill -STOP "$worker"; sleep 30; kill -CONT "$worker" ;;
          kill) kill -9 "$worker" ;;
          server-20s) stop_port=$port; kill "$server"; wait "$server" 2>/dev/null || true; server=
                      sleep 20; "$bin/travel-bench-model-server" --port "$stop_port" --delay-ms 100 --threads 512 --faults \
                        >"$out/server.out" 2>"$out/server.log" & server=$!; sleep 0.5 ;;
          server-gone) kill "$server"; wait "$server" 2>/dev/null || true; server= ;;
        esac
        code=0; wait "$submit" || code=$?
        end=$(date +%s.%N)
        stats=$(curl -s "http://127.0.0.1:$port/stats" 2>/dev/null || echo '{"answers": "-", "answered_twice": "-"}')
        kill -TERM "$launcher"; wait "$launcher" 2>/dev/null || true
        python3 - "$out/drill-$drill" "$out/drills-in-process" "$drill" "$start" "$end" "$stats" "$code" <<'PY'
import json, sys, os
run, base, drill, start, end, stats, code = sys.argv[1:]
stats = json.loads(stats)
def rows(d):
    out = {}
    for line in open(os.path.join(d, "episodes.jsonl")):
        r = json.loads(line); r.pop("usage", None); out[r["id"]] = json.dumps(r, sort_keys=True)
    return out
a, b = rows(run), rows(base)
errors = sum(1 for v in a.values() if json.loads(v)["error"])
same = "yes" if a == b else f"no ({sum(1 for k in b if a.get(k) != b[k])} differ)"
print(f"| {drill} | {len(a)} | {errors} | {len(b) - len(a)} | {float(end) - float(start):.1f} | {stats['answers']} | "
      f"{stats['answered_twice']} | {same} | {code} |")
PY
      done
      ;;
    *) echo "unknown phase $phase" >&2; exit 2 ;;
  esac
done
