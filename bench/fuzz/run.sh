#!/usr/bin/env bash
# Runs one libFuzzer harness for SECONDS under nice, from seeds built out of real inputs.
#   bash bench/fuzz/run.sh NAME SECONDS [extra libFuzzer flags]
# NAME is a harness without the fuzz_ prefix (episode_json, connectivity_json, observations_json,
# model_replies, config_yaml, proto_messages, service_requests, broker_frames). Needs
# bench/fuzz/build.sh first and the demo world in data/demo. Seeds, the growing corpus, the
# log and any crashing inputs stay under build-fuzz/ (ignored by git): seeds from
# $TRAVEL_FUZZ_SHARED (default ../shared/data, if present) are generated here, never committed.
set -euo pipefail
cd "$(dirname "$0")/../.."
name=${1:?usage: run.sh NAME SECONDS}
seconds=${2:?usage: run.sh NAME SECONDS}
shift 2
build=${TRAVEL_FUZZ_BUILD:-build-fuzz}
bin=$build/bin/fuzz_$name
[ -x "$bin" ] || { echo "run.sh: $bin is not built (bash bench/fuzz/build.sh fuzz_$name)" >&2; exit 2; }
[ -d data/demo ] || python3 tools/demo_world/make_demo_world.py data/demo >/dev/null
shared=${TRAVEL_FUZZ_SHARED:-../shared/data}
seeds=$build/fuzz/seeds/$name
corpus=$build/fuzz/corpus/$name
findings=$build/fuzz/findings/$name
mkdir -p "$seeds" "$corpus" "$findings" "$build/fuzz/logs"

# Seeds: the real file formats, minified so that libFuzzer's length limit keeps most of them.
python3 - "$name" "$seeds" "$shared" <<'PY'
import glob, json, os, sys
name, out, shared = sys.argv[1], sys.argv[2], sys.argv[3]
have_shared = os.path.isdir(shared)
def put(file, data):
    with open(os.path.join(out, file), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
def mini(value):
    return json.dumps(value, separators=(",", ":"))
def load(path):
    with open(path) as f:
        return json.load(f)
def first(mapping, n):
    return dict(list(mapping.items())[:n])
if name == "episode_json":
    for path in glob.glob("data/demo/r2r/*.json"):
        put("demo-" + os.path.basename(path), mini(load(path)))
    if have_shared:
        for split in ("val_seen", "train"):
            path = os.path.join(shared, "r2r", "R2R_%s.json" % split)
            if os.path.exists(path):
                put("shared-%s-3.json" % split, mini(load(path)[:3]))
if name == "connectivity_json":
    for path in glob.glob("data/demo/mp3d/connectivity/*_connectivity.json"):
        put("demo-" + os.path.basename(path), mini(load(path)))
    if have_shared:
        files = sorted(glob.glob(os.path.join(shared, "mp3d", "connectivity", "*_connectivity.json")), key=os.path.getsize)
        for path in files[:2]:
            put("shared-" + os.path.basename(path), mini(load(path)))
if name == "observations_json":
    def pair(captions, objects, tag):
        put(tag + "-both", mini(captions).encode() + b"\0" + mini(objects).encode())
        put(tag + "-captions", mini(captions))
        put(tag + "-objects", b"\0" + mini(objects).encode())
    pair(load("data/demo/observations/captions/demo_house.json"), load("data/demo/observations/objects/demo_house.json"), "demo")
    if have_shared:
        captions = sorted(glob.glob(os.path.join(shared, "observations", "captions", "*.json")))[:1]
        for path in captions:
            scan = os.path.basename(path)
            objects = os.path.join(shared, "observations", "objects", scan)
            pair(first(load(path), 3), first(load(objects), 3) if os.path.exists(objects) else {}, "shared-" + scan[:-5])
if name == "config_yaml":
    for path in glob.glob("configs/*.yaml"):
        with open(path, "rb") as f:
            put(os.path.basename(path), f.read())
if name == "model_replies":
    for path in glob.glob("bench/fuzz/seeds/model_replies/*"):
        with open(path, "rb") as f:
            put(os.path.basename(path), f.read())
PY
case $name in
  proto_messages|service_requests|broker_frames)
    [ -d "$seeds/../proto_messages" ] && [ -n "$(ls -A "$build/fuzz/seeds/proto_messages" 2>/dev/null)" ] ||
      nice -n 10 "$build/bin/travel_fuzz_seeds" "$build/fuzz/seeds" data/demo val_seen 20 >/dev/null ;;
esac

dict=()
case $name in
  episode_json|connectivity_json|observations_json|model_replies) dict=(-dict=bench/fuzz/json.dict) ;;
esac
log=$build/fuzz/logs/$name.log
echo "fuzz_$name for $seconds s: $(ls "$seeds" | wc -l) seeds, corpus $corpus, log $log"
scratch=$(mktemp -d "$( [ -d /dev/shm ] && echo /dev/shm || echo /tmp )/travel-fuzz-run.XXXXXX")
set +e
TRAVEL_FUZZ_SCRATCH=$scratch nice -n 10 "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$findings/" "${dict[@]}" "$@" "$corpus" "$seeds" >"$log" 2>&1 &
pid=$!
wait $pid
status=$?
set -e
rm -rf "$scratch"
grep -E '^#[0-9]+ +(INITED|DONE)' "$log" | tail -2 || true
grep -E '^#[0-9]+: cov:' "$log" | tail -1 || true  # -fork=N: the last totals line
grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" || true
ls "$findings" | sed 's/^/finding: /'
exit $status
