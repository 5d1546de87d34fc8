#!/usr/bin/env bash
# Grounding calls per episode: what the paper's procedure would ground (hypotheses x path
# nodes x landmarks, one call per cell) against the calls actually sent, with lazy grounding
# off and on (the Performance issue's call economy; counts are deterministic).
#
#   bench/grounding_calls.sh [BIN_DIR] [OUT_DIR] [CONFIG...]
#
# BIN_DIR defaults to build/bin, OUT_DIR to out/bench-calls, CONFIGs to configs/paper.yaml
# configs/local.yaml. Each config runs in-process on the five paper scans of val seen
# (105 episodes) with method.lazy_grounding false and true; the grounder is the config's
# (embedded: one call per grounded node, what a VLM grounder would be asked). Prints a
# Markdown table from summary.json's overall counts and checks that the chosen paths and the
# metrics are the same either way.
set -euo pipefail
bin=${1:-build/bin}
out=${2:-out/bench-calls}
shift $(( $# > 2 ? 2 : $# )) || true
configs=("$@")
[ ${#configs[@]} -gt 0 ] || configs=(configs/paper.yaml configs/local.yaml)
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
mkdir -p "$out"
for config in "${configs[@]}"; do
  name=$(basename "$config" .yaml)
  for lazy in false true; do
    python3 - "$config" "$out/$name-lazy-$lazy.yaml" "$lazy" <<'PY'
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
c.setdefault("method", {})["lazy_grounding"] = sys.argv[3] == "true"
yaml.safe_dump(c, open(sys.argv[2], "w"))
PY
    "$bin/travel" run --config "$out/$name-lazy-$lazy.yaml" --split val_seen --scans "$scans" \
      --out "$out/$name-lazy-$lazy" ${TRAVEL_RUN_ARGS:-} >"$out/$name-lazy-$lazy.log" 2>&1 \
      || { tail -5 "$out/$name-lazy-$lazy.log" >&2; exit 1; }
  done
done
python3 - "$out" "${configs[@]}" <<'PY'
import json, os, sys
out, configs = sys.argv[1], sys.argv[2:]
print("| config | lazy | episodes | naive cells / episode | calls / episode | naive / calls | calls vs not lazy | same chosen paths and metrics |")
print("|---|---|---|---|---|---|---|---|")
bad = False
for config in configs:
    name = os.path.splitext(os.path.basename(config))[0]
    rows = {}
    for lazy in ("false", "true"):
        d = os.path.join(out, f"{name}-lazy-{lazy}")
        s = json.load(open(os.path.join(d, "summary.json")))
        eps = [json.loads(l) for l in open(os.path.join(d, "episodes.jsonl"))]
        rows[lazy] = (s, eps)
    key = lambda e: (e["id"], e["chosen"], e["chosen_per_repeat"], e.get("metrics_per_repeat"), e.get("hypothesis_close"))
    strip = lambda o: {k: v for k, v in o.items() if not k.startswith("grounding_")}
    same = [key(e) for e in rows["false"][1]] == [key(e) for e in rows["true"][1]] and \
        strip(rows["false"][0]["overall"]) == strip(rows["true"][0]["overall"])
    bad |= not same
    full_calls = rows["false"][0]["overall"]["grounding_calls"]
    for lazy, (s, _) in rows.items():
        o, n = s["overall"], s["episodes"]
        print(f"| {name} | {'on' if lazy == 'true' else 'off'} | {n} | {o['grounding_cells_naive'] / n:.1f} | "
              f"{o['grounding_calls'] / n:.1f} | {o['grounding_cells_naive'] / o['grounding_calls']:.2f}x | "
              f"{full_calls / o['grounding_calls']:.2f}x fewer | {'yes' if same else 'NO'} |")
sys.exit(1 if bad else 0)
PY
