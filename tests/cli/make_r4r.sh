#!/usr/bin/env bash
# `travel data make-r4r` on the shared R2R val seen: R4R's counts (115 paths, 1,035
# instructions), every path a walk along the connectivity's edges that joins its two R2R paths
# as the rule says (checked here in Python, independently of the C++), unique episode ids; and
# `travel run` takes the file as an R2R split. Skipped (exit 77) where ../shared/data is absent.
set -euo pipefail
travel="$1"; source_dir="$2"
data="${TRAVEL_DATA_ROOT:-$source_dir/../shared/data}"
if [ ! -f "$data/r2r/R2R_val_seen.json" ]; then echo "skipped: no R2R data at $data"; exit 77; fi
data=$(cd "$data" && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
# A data root whose val_seen is R4R's: the shared connectivity, observations and R2R train.
mkdir -p "$dir/root/r2r"
ln -s "$data/mp3d" "$dir/root/mp3d"; ln -s "$data/observations" "$dir/root/observations"
ln -s "$data/r2r/R2R_train.json" "$dir/root/r2r/R2R_train.json"
"$travel" data make-r4r --data "$data" --split val_seen --out "$dir/root/r2r/R2R_val_seen.json" | tee "$dir/made.txt"
grep -qF "115 paths, 1035 instructions" "$dir/made.txt"
python3 - "$data" "$dir/root/r2r/R2R_val_seen.json" <<'PY'
import json, math, sys
data, r4r_file = sys.argv[1], sys.argv[2]
r2r = {e["path_id"]: e for e in json.load(open(f"{data}/r2r/R2R_val_seen.json"))}
r4r = json.load(open(r4r_file))
assert len(r4r) == 115 and sum(len(e["instructions"]) for e in r4r) == 1035
assert [e["path_id"] for e in r4r] == list(range(len(r4r)))
graphs = {}
def edges(scan):
    if scan not in graphs:
        nodes = json.load(open(f"{data}/mp3d/connectivity/{scan}_connectivity.json"))
        pos = {n["image_id"]: (n["pose"][3], n["pose"][7], n["pose"][11]) for n in nodes if n["included"]}
        graphs[scan] = (pos, {(n["image_id"], nodes[j]["image_id"]) for n in nodes if n["included"]
                              for j, u in enumerate(n["unobstructed"]) if u and nodes[j]["included"]})
    return graphs[scan]
for e in r4r:
    a, b = r2r[e["first_path_id"]], r2r[e["second_path_id"]]
    assert a["scan"] == b["scan"] == e["scan"] and a is not b
    pos, es = edges(e["scan"])
    p = e["path"]
    assert all((u, v) in es for u, v in zip(p, p[1:])), e["path_id"]
    # A less its end, the joint, B less its start: A's and B's viewpoints at both ends.
    assert p[:len(a["path"]) - 1] == a["path"][:-1] and p[len(p) - len(b["path"]) + 1:] == b["path"][1:]
    joint = p[len(a["path"]) - 1:len(p) - len(b["path"]) + 1]
    assert joint[0] == a["path"][-1] and joint[-1] == b["path"][0]
    metres = sum(math.dist(pos[u], pos[v]) for u, v in zip(joint, joint[1:]))
    assert metres <= 3.0 + 1e-9, (e["path_id"], metres)
    assert abs(e["distance"] - (a["distance"] + metres + b["distance"])) < 1e-6
    assert e["heading"] == a["heading"]
    assert e["instructions"] == [x + y for x in a["instructions"] for y in b["instructions"]]
print("r4r val seen: checked", len(r4r), "paths")
PY
# One scan of it through a run: every episode a result, ids <path_id>_<k>, metrics checked independently.
scan=$(python3 -c "import json; print(json.load(open('$dir/root/r2r/R2R_val_seen.json'))[0]['scan'])")
"$travel" run --data "$dir/root" --split val_seen --scans "$scan" --out "$dir/out" --config "$source_dir/configs/local.yaml"
python3 - "$dir/out" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(f"{sys.argv[1]}/episodes.jsonl")]
ids = [e["id"] for e in lines]
assert lines and len(ids) == len(set(ids)) and all(e["error"] is None for e in lines), ids
PY
python3 "$source_dir/tools/verify_metrics/verify_metrics.py" "$dir/out" "$dir/root"
# Bad input: a split that is not there, a negative distance.
if "$travel" data make-r4r --data "$data" --split nowhere --out "$dir/x.json" > "$dir/err.txt" 2>&1; then exit 1; fi
grep -qF "R2R_nowhere.json" "$dir/err.txt"
if "$travel" data make-r4r --data "$data" --distance -1 --out "$dir/x.json" > "$dir/err.txt" 2>&1; then exit 1; fi
