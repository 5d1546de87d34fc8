#!/usr/bin/env bash
# REVERIE: what each part of configs/reverie.yaml buys (BENCHMARKS.md "REVERIE"), on REVERIE train
# and val seen, captions only. Every choice is made on train; val seen is only reported.
#
#   bash bench/reverie_ablation.sh [TRAVEL] [DATA] [OUT]
#
# 1. configs/hand-weighted.yaml (the length prior counted on R2R train)
# 2. + method.length_prior_from: reverie
# 3. + every ranking weight fitted on REVERIE train (travel fit-ranking --task reverie)
# 4. + the same fit with direction and the turn terms fixed (= configs/reverie.yaml's weights)
# 5. 4 + method.weights.goal_object 2 (each node's object evidence)
# 6. 5 + the pointer's geometric prior (backends.retrieval.pointer_prior_from)
# 7. configs/reverie.yaml: 6 + the pointer's anchor (backends.retrieval.pointer_anchor_weight)
# then the oracle (--oracle-object-names) of 7. Prints one line per run and split; the fits'
# logs (held-out scans first) are OUT/fit-*.log.
set -euo pipefail
travel="${1:-build/bin/travel}"; data="${2:-../shared/data}"; out="${3:-out/reverie-ablation}"
mkdir -p "$out"
sed 's/^  lazy_round_nodes: 8 .*/&\n  length_prior_from: reverie/' configs/hand-weighted.yaml > "$out/prior.yaml"
grep -q "length_prior_from: reverie" "$out/prior.yaml"
grep -v "pointer_prior_\|pointer_anchor_" configs/reverie.yaml > "$out/goal-object.yaml"
grep -v "pointer_anchor_" configs/reverie.yaml > "$out/pointer-prior.yaml"
"$travel" fit-ranking --task reverie --config "$out/prior.yaml" --data "$data" --split train \
  --out "$out/fit-all.yaml" > "$out/fit-all.log" 2>&1
"$travel" fit-ranking --task reverie --config "$out/prior.yaml" --data "$data" --split train \
  --fixed direction,turns,turns_extra,last_turn --out "$out/fit-fixed.yaml" > "$out/fit-fixed.log" 2>&1
report() { python3 bench/reverie_summary_line.py "$1" "$2"; }
for split in train val_seen; do
  for run in hand:configs/hand-weighted.yaml prior:"$out/prior.yaml" fit-all:"$out/fit-all.yaml" \
             fit-fixed:"$out/fit-fixed.yaml" goal-object:"$out/goal-object.yaml" pointer-prior:"$out/pointer-prior.yaml" \
             reverie:configs/reverie.yaml; do
    name="${run%%:*}"; config="${run#*:}"
    "$travel" run --task reverie --config "$config" --data "$data" --split "$split" --out "$out/$name-$split" \
      > "$out/$name-$split.log" 2>&1
    report "$name $split" "$out/$name-$split"
  done
  "$travel" run --task reverie --config configs/reverie.yaml --data "$data" --split "$split" --oracle-object-names \
    --out "$out/oracle-$split" > "$out/oracle-$split.log" 2>&1
  report "oracle $split" "$out/oracle-$split"
done
