#!/usr/bin/env bash
# Model calls of one captioning pass (travel caption, once per map) against the grounding calls
# of one run (every run), on the five paper scans and on all of val seen. The captioning asks
# the stand-in model server (travel-bench-model-server, no delay) over small generated
# panoramas, once for each crops_per_request of 1, 8 (the default) and 24; each pass starts
# with an empty reply cache, then runs again and must send nothing. The grounding calls are
# those of configs/paper.yaml and configs/local.yaml (embedded grounder: one call per grounded
# node, what a VLM grounder is asked). Prints a Markdown table; BENCHMARKS.md "Model cost:
# caption once".
#
#   bench/caption_calls.sh [BIN_DIR] [OUT_DIR]      (DATA=../shared/data by default)
set -euo pipefail
bin=${1:-build/bin}
out=${2:-out/bench-caption}
data=${DATA:-../shared/data}
five=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
rm -rf "$out" && mkdir -p "$out"
"$bin/travel-bench-write-panoramas" "$data" "$out/images" > /dev/null
"$bin/travel-bench-model-server" --port 0 --delay-ms 0 --threads 32 > "$out/server.log" &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q listening "$out/server.log" && break; sleep 0.05; done
port=$(awk '/listening/ {print $2}' "$out/server.log")

for selection in five val_seen; do
  if [ "$selection" = five ]; then pick=(--scans "$five"); else pick=(--split val_seen); fi
  for crops in 1 8 24; do
    name="$selection-$crops"
    cat > "$out/$name.yaml" <<YAML
backends:
  captioning: {kind: vlm, base_url: "http://127.0.0.1:$port/v1", model: stand-in, cache: $out/$name.sqlite,
               image_root: $out/images, crops_per_request: $crops, crop_width: 32, max_concurrency: 16}
YAML
    for pass in first again; do
      start=$(date +%s%N)
      "$bin/travel" caption --config "$out/$name.yaml" --data "$data" "${pick[@]}" --out "$out/$name-$pass" \
        > "$out/$name-$pass.log" 2>&1 || { tail -5 "$out/$name-$pass.log" >&2; exit 1; }
      echo $(( ($(date +%s%N) - start) / 1000000 )) > "$out/$name-$pass.ms"
    done
  done
  for config in paper local; do
    "$bin/travel" run --config "configs/$config.yaml" --data "$data" "${pick[@]}" --out "$out/run-$selection-$config" \
      > "$out/run-$selection-$config.log" 2>&1 || { tail -5 "$out/run-$selection-$config.log" >&2; exit 1; }
  done
done

python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print("| scans | viewpoints | episodes | caption calls: 1 / 8 / 24 crops per request | again (cache) | grounding calls of one run: paper.yaml / local.yaml |")
print("|---|---|---|---|---|---|")
bad = False
for selection, label in (("five", "five paper scans"), ("val_seen", "all of val seen")):
    usage = {c: json.load(open(os.path.join(out, f"{selection}-{c}-first", "usage.json"))) for c in (1, 8, 24)}
    again = {c: json.load(open(os.path.join(out, f"{selection}-{c}-again", "usage.json")))["usage"]["calls"] for c in (1, 8, 24)}
    runs = {c: json.load(open(os.path.join(out, f"run-{selection}-{c}", "summary.json"))) for c in ("paper", "local")}
    viewpoints = usage[8]["viewpoints"]
    # Requests asked: calls, plus the few answered from the cache within the first pass (viewpoints
    # whose generated panoramas happen to be identical ask the same question).
    asked = {c: u["usage"]["calls"] + u["usage"]["cache_hits"] for c, u in usage.items()}
    bad |= any(u["captioned"] != viewpoints or asked[c] != viewpoints * 24 // c for c, u in usage.items())
    bad |= any(again.values())
    calls = " / ".join(f"{asked[c]:,}" for c in (1, 8, 24))
    grounding = " / ".join(f"{runs[c]['overall']['grounding_calls']:,}" for c in ("paper", "local"))
    print(f"| {label} | {viewpoints:,} | {runs['paper']['episodes']:,} | {calls} | {sum(again.values())} calls | {grounding} |")
sys.exit(1 if bad else 0)
PY
