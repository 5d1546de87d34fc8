#!/usr/bin/env bash
# Bad input ends in a clear message naming what is at fault and a non-zero exit, never a crash.
set -uo pipefail
travel="$1"; source_dir="$2"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
expect() {  # expect EXIT_CODE TEXT -- command...
  local code="$1" text="$2"; shift 3
  local output; output=$("$@" 2>&1); local got=$?
  if [ "$got" != "$code" ] || ! grep -qF -- "$text" <<<"$output"; then
    echo "FAILED: $* -> exit $got (wanted $code), output:"; echo "$output"; exit 1
  fi
}
printf 'method: {topk: 3}\n' > "$dir/typo.yaml"
expect 2 "'method.topk' is not a known setting" -- "$travel" run --config "$dir/typo.yaml" --data "$dir"
expect 2 "could not open config $dir/none.yaml" -- "$travel" run --config "$dir/none.yaml"
expect 2 "data root $dir/nowhere does not exist" -- "$travel" run --data "$dir/nowhere" --config "$source_dir/configs/local.yaml"
# An episode whose path names a viewpoint the scan does not have becomes an error record.
python3 "$source_dir/tools/demo_world/make_demo_world.py" "$dir/world"
python3 - "$dir/world/r2r/R2R_val_seen.json" <<'PY'
import json, sys
episodes = json.load(open(sys.argv[1]))
episodes[0]["path"][1] = "ghost_viewpoint"
episodes[1]["instructions"][0] = "Walk to the <script>alert('x')</script> kitchen & stop."
json.dump(episodes, open(sys.argv[1], "w"))
PY
expect 1 "viewpoint ghost_viewpoint of its path is not in the navigation graph" -- \
  "$travel" run --data "$dir/world" --out "$dir/out" --config "$source_dir/configs/local.yaml"
python3 -c "
import json; lines=[json.loads(l) for l in open('$dir/out/episodes.jsonl')]
assert len(lines)==15, len(lines)
errors=[l for l in lines if l['error']]
assert len(errors)==3 and all('ghost_viewpoint' in l['error'] for l in errors), errors
s=json.load(open('$dir/out/summary.json')); assert s['errors']==3 and s['episodes']==15
" || { echo "FAILED: error records"; exit 1; }
# The report of that run: the error episodes plotted without the unknown viewpoint, and the
# instruction's markup escaped; a run directory or an episode id that is not there is named.
expect 0 "report of 15 episodes (15 plots)" -- "$travel" report --run "$dir/out" --out "$dir/report"
grep -qF "Walk to the &lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; kitchen &amp; stop." "$dir/report/index.html" &&
  ! grep -qF "<script>alert" "$dir/report/index.html" || { echo "FAILED: instruction not escaped in the report"; exit 1; }
expect 2 "$dir/nowhere/summary.json" -- "$travel" report --run "$dir/nowhere"
expect 2 "--ids names episode 'no_such_episode'" -- "$travel" report --run "$dir/out" --plots ids --ids no_such_episode
expect 2 "no scan 'no_such_scan' under $dir/world" -- "$travel" retrieve --data "$dir/world" --scan no_such_scan --landmark kitchen
# An episode file cut mid-entry, and one that holds an episode id twice: refused before anything
# runs, naming the file (and the id and both entries).
python3 "$source_dir/tools/demo_world/make_demo_world.py" "$dir/cut"
episodes="$dir/cut/r2r/R2R_val_seen.json"
cp "$episodes" "$dir/whole.json"
head -c $(( $(wc -c < "$dir/whole.json") / 2 )) "$dir/whole.json" > "$episodes"
expect 2 "the text ends before the JSON does (cut short?)" -- "$travel" run --data "$dir/cut" --out "$dir/cut-out" --config "$source_dir/configs/local.yaml"
[ ! -e "$dir/cut-out/episodes.jsonl" ] || { echo "FAILED: a cut episode file was run"; exit 1; }
python3 - "$dir/whole.json" "$episodes" <<'PY'
import json, sys
episodes = json.load(open(sys.argv[1]))
episodes.append(dict(episodes[1]))
json.dump(episodes, open(sys.argv[2], "w"))
PY
dup=$(python3 -c "import json; print(json.load(open('$dir/whole.json'))[1]['path_id'])")
last=$(python3 -c "import json; print(len(json.load(open('$dir/whole.json'))))")
expect 2 "$episodes: entry $last (path_id $dup): duplicate episode id '${dup}_0' (already that of entry 1)" -- \
  "$travel" run --data "$dir/cut" --out "$dir/cut-out" --config "$source_dir/configs/local.yaml"
echo "bad input: all clear errors"
