#!/usr/bin/env bash
# REVERIE: what the pointer's geometric prior (backends.retrieval.pointer_prior_from) buys on scans
# it was not counted on (BENCHMARKS.md "REVERIE"). Val seen's scans are all train scans, so a prior
# counted on all of train has seen them; this is the estimate for a building it has not seen.
#
#   FOLDS=K bash bench/reverie_prior_folds.sh [TRAVEL] [DATA] [OUT]
#
# REVERIE train's scans are cut into K folds (default 5) by the md5 of the scan id. For each fold,
# OUT/fold-N is a data root whose REVERIE train is the other folds (so the prior and the length
# prior are counted on them) and whose REVERIE_heldout.json is the fold; it runs the fold, and val
# seen's episodes of the fold's scans, with configs/reverie.yaml with and without the prior.
# Prints one line per run, then the folds summed by episodes.
set -euo pipefail
travel="${1:-build/bin/travel}"; data="$(realpath "${2:-../shared/data}")"; out="${3:-out/reverie-prior-folds}"
folds="${FOLDS:-5}"
mkdir -p "$out"
grep -v "pointer_prior_" configs/reverie.yaml > "$out/no-prior.yaml"
python3 - "$data" "$out" "$folds" <<'PY'
import hashlib, json, os, sys
data, out, folds = sys.argv[1], sys.argv[2], int(sys.argv[3])
fold = lambda scan: int(hashlib.md5(scan.encode()).hexdigest(), 16) % folds
train = json.load(open(f"{data}/reverie/REVERIE_train.json"))
val = json.load(open(f"{data}/reverie/REVERIE_val_seen.json"))
for k in range(folds):
    root = f"{out}/fold-{k}"
    os.makedirs(f"{root}/reverie", exist_ok=True)
    for part in ("mp3d", "observations", "r2r"):
        if not os.path.lexists(f"{root}/{part}"):
            os.symlink(f"{data}/{part}", f"{root}/{part}")
    json.dump([e for e in train if fold(e["scan"]) != k], open(f"{root}/reverie/REVERIE_train.json", "w"))
    json.dump([e for e in train if fold(e["scan"]) == k], open(f"{root}/reverie/REVERIE_heldout.json", "w"))
    json.dump([e for e in val if fold(e["scan"]) == k], open(f"{root}/reverie/REVERIE_val_seen.json", "w"))
PY
for ((k = 0; k < folds; ++k)); do
  for split in heldout val_seen; do
    for run in no-prior:"$out/no-prior.yaml" prior:configs/reverie.yaml; do
      name="${run%%:*}"; config="${run#*:}"
      "$travel" run --task reverie --config "$config" --data "$out/fold-$k" --split "$split" --out "$out/$name-$split-$k" \
        > "$out/$name-$split-$k.log" 2>&1
      python3 bench/reverie_summary_line.py "$split, fold $k not counted: $name" "$out/$name-$split-$k"
    done
  done
done
python3 - "$out" "$folds" <<'PY'
import json, sys
out, folds = sys.argv[1], int(sys.argv[2])
for split, label in (("heldout", "train"), ("val_seen", "val seen")):
    for name in ("no-prior", "prior"):
        runs = [json.load(open(f"{out}/{name}-{split}-{k}/summary.json"))["overall"] for k in range(folds)]
        n = sum(o["episodes"] for o in runs)
        mean = lambda key: 100 * sum(o[key] * o["episodes"] for o in runs) / n
        print(f"{label}, {folds} folds summed, {name}: SR / OSR / SPL / RGS / RGSPL "
              + " / ".join(f"{mean(k):.1f}" for k in ("sr", "osr", "spl", "rgs", "rgspl")) + f" ({n} episodes)")
PY
