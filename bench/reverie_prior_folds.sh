#!/usr/bin/env bash
# REVERIE: what the pointer's geometric prior (backends.retrieval.pointer_prior_from) buys on scans
# it was not counted on (BENCHMARKS.md "REVERIE"). Val seen's scans are all train scans, so a prior
# counted on all of train has seen them; this is the estimate for a building it has not seen.
#
#   bash bench/reverie_prior_folds.sh [TRAVEL] [DATA] [OUT]
#
# REVERIE train's scans are cut in two halves (by the md5 of the scan id, even or odd). For each
# half, OUT/half-N is a data root whose REVERIE train is that half alone (so the prior and the
# length prior are counted on it) and whose REVERIE_heldout.json is the other half; it runs
# that held-out half, and val seen's episodes of the other half's scans, with configs/reverie.yaml
# with and without the prior. Prints one line per run; sum the halves by episodes.
set -euo pipefail
travel="${1:-build/bin/travel}"; data="$(realpath "${2:-../shared/data}")"; out="${3:-out/reverie-prior-folds}"
mkdir -p "$out"
grep -v "pointer_prior_" configs/reverie.yaml > "$out/no-prior.yaml"
python3 - "$data" "$out" <<'PY'
import hashlib, json, os, sys
data, out = sys.argv[1:3]
half = lambda scan: int(hashlib.md5(scan.encode()).hexdigest(), 16) % 2
train = json.load(open(f"{data}/reverie/REVERIE_train.json"))
val = json.load(open(f"{data}/reverie/REVERIE_val_seen.json"))
for h in (0, 1):
    root = f"{out}/half-{h}"
    os.makedirs(f"{root}/reverie", exist_ok=True)
    for part in ("mp3d", "observations", "r2r"):
        if not os.path.lexists(f"{root}/{part}"):
            os.symlink(f"{data}/{part}", f"{root}/{part}")
    json.dump([e for e in train if half(e["scan"]) == h], open(f"{root}/reverie/REVERIE_train.json", "w"))
    json.dump([e for e in train if half(e["scan"]) != h], open(f"{root}/reverie/REVERIE_heldout.json", "w"))
    json.dump([e for e in val if half(e["scan"]) != h], open(f"{root}/reverie/REVERIE_val_seen.json", "w"))
PY
for h in 0 1; do
  root="$out/half-$h"
  for split in heldout val_seen; do
    for run in no-prior:"$out/no-prior.yaml" prior:configs/reverie.yaml; do
      name="${run%%:*}"; config="${run#*:}"
      "$travel" run --task reverie --config "$config" --data "$root" --split "$split" --out "$out/$name-$split-$h" \
        > "$out/$name-$split-$h.log" 2>&1
      python3 bench/reverie_summary_line.py "$split, scans not counted ($h): $name" "$out/$name-$split-$h"
    done
  done
done
