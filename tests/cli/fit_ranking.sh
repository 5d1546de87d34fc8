#!/usr/bin/env bash
# `travel fit-ranking` on the demo world's train split: it writes a config that is the input
# with every ranking weight fitted (the grounded ones >= 0, --fixed ones as given), that config
# runs, and bad input is refused naming what is wrong.
set -euo pipefail
travel="$1"; source_dir="$2"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
world="$dir/demo"
python3 "$source_dir/tools/demo_world/make_demo_world.py" "$world" >/dev/null
"$travel" fit-ranking --config "$source_dir/configs/hand-weighted.yaml" --data "$world" --split train \
  --fixed goal,turns --out "$dir/fitted.yaml" 2>&1 | tee "$dir/log.txt"
grep -qE "all [0-9]+ episodes: chosen nDTW [0-9.]+ -> [0-9.]+" "$dir/log.txt"
grep -qE "reranking its 3 best, all [0-9]+ episodes: chosen nDTW [0-9.]+ -> [0-9.]+" "$dir/log.txt"
python3 - "$source_dir/configs/hand-weighted.yaml" "$dir/fitted.yaml" <<'PY'
import sys, yaml
before, after = (yaml.safe_load(open(f)) for f in sys.argv[1:])
w0, w1 = before["method"]["weights"], after["method"]["weights"]
terms = ["goal", "alignment", "length_prior", "direction", "floor", "penultimate", "per_hop", "turns",
         "turns_extra", "last_turn", "climbs", "climbs_extra", "last_seen"]
assert set(w1) == set(terms) | {"goal_room"}, sorted(w1)
assert w1["goal"] == w0["goal"] and w1["turns"] == w0.get("turns", 0.0), (w0, w1)  # --fixed
assert w1["goal_room"] == w0["goal_room"]
assert any(w1[t] != w0.get(t) for t in terms if t not in ("goal", "turns")), "nothing was fitted"
assert all(w1[t] >= 0 for t in ("alignment", "penultimate", "last_seen")), w1
r = after["method"]["rerank"]  # fitted over the fitted ranking's 3 best (common/method/rerank.hpp)
assert r["top"] == 3 and len(r["hidden"]) == 8 and all(len(row) == 4 for row in r["hidden"]), r
assert len(r["bias"]) == len(r["output"]) == 8 and len(r["mean"]) == len(r["scale"]) == len(r["linear"]) == 4, r
assert before["method"]["rerank"] == {"top": 0}, before["method"]
del before["method"]["weights"], after["method"]["weights"], before["method"]["rerank"], after["method"]["rerank"]
assert before == after, "the rest of the config is not the input's"
PY
"$travel" run --config "$dir/fitted.yaml" --data "$world" --split val_seen --out "$dir/run" >/dev/null 2>&1
test -s "$dir/run/summary.json"
grep -q '"method.rerank.top": "3"' "$dir/run/summary.json"
# --rerank-top 0 writes no reranker, and says so: the built-in one does not take its place.
"$travel" fit-ranking --data "$world" --split train --rerank-top 0 --out "$dir/plain.yaml" >"$dir/plain-log.txt" 2>&1
if grep -q "reranking" "$dir/plain-log.txt"; then exit 1; fi
python3 -c 'import sys, yaml; assert yaml.safe_load(open(sys.argv[1]))["method"]["rerank"] == {"top": 0}' "$dir/plain.yaml"
# REVERIE (the demo world has its val seen only; it stands in for a training split here): each
# hypothesis scored by REVERIE's SPL, and the fitted config runs as a REVERIE run.
"$travel" fit-ranking --task reverie --config "$source_dir/configs/hand-weighted.yaml" --data "$world" \
  --split val_seen --out "$dir/reverie.yaml" >"$dir/reverie-log.txt" 2>&1
grep -qE "all [0-9]+ episodes: chosen SPL [0-9.]+ -> [0-9.]+, success [0-9.]+ -> [0-9.]+" "$dir/reverie-log.txt"
head -1 "$dir/reverie.yaml" | grep -q "fitted by travel fit-ranking on val_seen of REVERIE"
"$travel" run --task reverie --config "$dir/reverie.yaml" --data "$world" --split val_seen --out "$dir/reverie-run" \
  >/dev/null 2>&1
grep -q '"task": "reverie"' "$dir/reverie-run/summary.json"
if "$travel" fit-ranking --task reverie --data "$world" --split train --out "$dir/x.yaml" >"$dir/err.txt" 2>&1; then
  exit 1
fi
grep -q "REVERIE_train.json" "$dir/err.txt"
# Bad input: an unknown term, a ranking that has no weights, a split that does not exist.
if "$travel" fit-ranking --data "$world" --fixed nonsense --out "$dir/x.yaml" >"$dir/err.txt" 2>&1; then exit 1; fi
grep -q "'nonsense' is not a term" "$dir/err.txt"
if "$travel" fit-ranking --config "$source_dir/configs/paper.yaml" --data "$world" --out "$dir/x.yaml" >"$dir/err.txt" 2>&1; then exit 1; fi
grep -q "'method.ranking' must be combined" "$dir/err.txt"
if "$travel" fit-ranking --data "$world" --split nowhere --out "$dir/x.yaml" >"$dir/err.txt" 2>&1; then exit 1; fi
grep -q "R2R_nowhere.json" "$dir/err.txt"
test ! -e "$dir/x.yaml"
echo "fit-ranking: ok"
