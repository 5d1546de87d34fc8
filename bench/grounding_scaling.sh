#!/usr/bin/env bash
# Episodes/s against grounding workers, with a VLM grounder whose model answers each call
# after a fixed delay (the Performance issue's scaling benchmark; not a timed test).
#
#   bench/grounding_scaling.sh [BIN_DIR] [OUT_DIR] [DELAY_MS] [WORKERS...]
#
# BIN_DIR (default build/bin) holds travel, the services and the bench helpers; OUT_DIR
# (default out/bench-scaling) gets the panoramas, the configs and one report per run;
# DELAY_MS defaults to 100; WORKERS to 1 2 4 8 16. It writes one small JPEG per viewpoint
# of the five paper scans (travel-bench-write-panoramas), starts travel-bench-model-server
# (every chat completion answered after DELAY_MS, 512 server threads), and for each worker
# count runs `travel run --mode services` on the five scans' 105 val-seen episodes with the
# paper's procedure (configs/paper.yaml) and `grounding: vlm` (landmarks and retrieval stay
# embedded), then prints a Markdown table from each summary.json. The chosen paths must not
# depend on the worker count: every run's episodes.jsonl is compared with the first one's.
# Environment: MAX_CONCURRENCY (default 8, the VLM requests one grounding worker keeps in
# flight), BATCH_NODES (default 8, services.grounding_batch_nodes), WINDOW (default: the
# config's services.window),
# LAZY (default true, method.lazy_grounding), CONFIG (default configs/paper.yaml),
# DATA (default ../shared/data).
set -euo pipefail
bin=${1:-build/bin}
out=${2:-out/bench-scaling}
delay=${3:-100}
shift $(( $# > 3 ? 3 : $# )) || true
workers=("$@")
[ ${#workers[@]} -gt 0 ] || workers=(1 2 4 8 16)
data=${DATA:-../shared/data}
base_config=${CONFIG:-configs/paper.yaml}
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
mkdir -p "$out"
out=$(cd "$out" && pwd)

"$bin/travel-bench-write-panoramas" "$data" "$out/images" ${scans//,/ } >&2
"$bin/travel-bench-model-server" --delay-ms "$delay" --threads 512 >"$out/server.out" 2>"$out/server.log" &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q listening "$out/server.out" && break; sleep 0.05; done
port=$(awk '/listening/ {print $2}' "$out/server.out")
[ -n "$port" ] || { echo "stand-in model server did not start" >&2; exit 1; }

for w in "${workers[@]}"; do
  config="$out/workers-$w.yaml"
  python3 - "$base_config" "$config" "$w" "$port" "$out" <<'PY'
import sys, yaml
base, target, workers, port, out = sys.argv[1:]
import os
c = yaml.safe_load(open(base))
c["data_root"] = os.environ.get("DATA", "../shared/data")
c.setdefault("method", {})["lazy_grounding"] = os.environ.get("LAZY", "true") == "true"
c["backends"]["grounding"] = {
    "kind": "vlm", "base_url": f"http://127.0.0.1:{port}/v1", "model": "stand-in", "cache": "none",
    "timeout_s": 30, "retries": 1, "max_concurrency": int(os.environ.get("MAX_CONCURRENCY", "8")),
    "image_root": f"{out}/images", "image_max_side": 32}
c["services"] = {"broker": f"ipc://{out}/broker-{workers}", "coordinator": f"ipc://{out}/coordinator-{workers}",
                 "evaluator": f"ipc://{out}/evaluator-{workers}",
                 "workers": {"landmarks": 1, "retrieval": 1, "paths": 1, "grounding": int(workers), "alignment": 1},
                 "grounding_batch_nodes": int(os.environ.get("BATCH_NODES", "8")),
                 "log_dir": f"{out}/logs-{workers}"}
if os.environ.get("WINDOW"):
    c["services"]["window"] = int(os.environ["WINDOW"])
yaml.safe_dump(c, open(target, "w"))
PY
  before=$(curl -s "http://127.0.0.1:$port/requests")
  echo "== $w grounding workers" >&2
  "$bin/travel" run --mode services --config "$config" --split val_seen --scans "$scans" --out "$out/run-$w" \
    >"$out/run-$w.log" 2>&1 || { tail -5 "$out/run-$w.log" >&2; exit 1; }
  after=$(curl -s "http://127.0.0.1:$port/requests")
  echo $((after - before)) >"$out/run-$w/server_requests"
done

python3 - "$out" "$delay" "${workers[@]}" <<'PY'
import json, os, sys, filecmp
out, delay, workers = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print(f"| grounding workers | episodes | errors | wall s | run s | episodes/s (run) | speed-up | VLM calls | calls/s | p50 ms | same paths |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
first = None
base = None
for w in workers:
    d = os.path.join(out, f"run-{w}")
    s = json.load(open(os.path.join(d, "summary.json")))
    t = s["timing"]
    calls = int(open(os.path.join(d, "server_requests")).read())
    eps = s["episodes"] / t["run_seconds"]
    base = base or eps
    same = True
    if first is None:
        first = d
    else:
        a = [json.loads(l) for l in open(os.path.join(first, "episodes.jsonl"))]
        b = [json.loads(l) for l in open(os.path.join(d, "episodes.jsonl"))]
        key = lambda r: (r["id"], r["chosen_per_repeat"], r["hypotheses"])
        same = [key(r) for r in a] == [key(r) for r in b]
    print(f"| {w} | {s['episodes']} | {s.get('errors', 0)} | {t['wall_seconds']:.2f} | {t['run_seconds']:.2f} | {eps:.2f} | "
          f"{eps / base:.2f}x | {calls} | {calls / t['run_seconds']:.0f} | {t['latency_ms_p50']:.0f} | {'yes' if same else 'NO'} |")
PY
