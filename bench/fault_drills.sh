#!/usr/bin/env bash
# Fault drills on the paper's five scans of val seen (105 episodes) through travel-launch: for
# each process kind, one process is killed with SIGKILL in the middle of a `travel submit` run
# (once the coordinator has journaled KILL_AFTER finished episodes); the launcher restarts it.
# Each drill records submitted / completed (distinct episode ids in episodes.jsonl) / lost /
# errors, whether episodes.jsonl is byte-identical to the undisturbed in-process run, the
# run's wall time against an undisturbed services run, and how long the killed process took to
# be back ("ready" again in the launcher's log, from the kill).
#
#   bench/fault_drills.sh [BIN_DIR] [OUT_DIR] [DATA_ROOT]
#
# Defaults: build/bin, out/fault-drills, ../shared/data. DRILLS overrides the victims (default:
# grounding-0 landmarks-0 retrieval-0 paths-0 alignment-0 evaluator broker coordinator);
# CONFIG the config (default configs/local.yaml). Prints a Markdown table; exits 1 if any drill
# lost an episode or changed a result.
set -euo pipefail
bin=$(realpath "${1:-build/bin}")
out=$(realpath -m "${2:-out/fault-drills}")
data=$(realpath "${3:-../shared/data}")
config=$(realpath "${CONFIG:-configs/local.yaml}")
kill_after=${KILL_AFTER:-30}
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
drills=(${DRILLS:-grounding-0 landmarks-0 retrieval-0 paths-0 alignment-0 evaluator broker coordinator})
rm -rf "$out" && mkdir -p "$out"
# The services keep their run journals where the drills can watch them.
{ cat "$config"; printf '\nservices:\n  journal_dir: %s\n' "$out/journals"; } >"$out/config.yaml"
config=$out/config.yaml
now() { date +%s.%N; }
launcher_pid=
cleanup() { [ -n "$launcher_pid" ] && kill -TERM "$launcher_pid" 2>/dev/null && wait "$launcher_pid" 2>/dev/null; true; }
trap cleanup EXIT

"$bin/travel" run --config "$config" --data "$data" --split val_seen --scans "$scans" --out "$out/in-process" \
  >"$out/in-process.log" 2>&1
submitted=$(wc -l <"$out/in-process/episodes.jsonl")

# One drill: $1 = victim ("none": undisturbed). Writes $out/$1/ and one line to $out/rows.
drill() {
  local victim=$1 dir=$out/$1
  mkdir -p "$dir"
  "$bin/travel-launch" --config "$config" --data "$data" --ipc-dir "$dir/ipc" --log-dir "$dir/logs" \
    >"$dir/launch.stdout" 2>"$dir/launch.log" &
  launcher_pid=$!
  for _ in $(seq 1200); do grep -q '^ready coordinator=' "$dir/launch.stdout" && break; sleep 0.1; done
  local coordinator
  coordinator=$(sed -n 's/^ready coordinator=//p' "$dir/launch.stdout")
  [ -n "$coordinator" ] || { echo "travel-launch did not get ready:" >&2; tail "$dir/launch.log" >&2; exit 1; }
  local started killed_at= back=
  started=$(now)
  "$bin/travel" submit --coordinator "$coordinator" --data "$data" --split val_seen --scans "$scans" \
    --out "$dir/out" --run-id "drill-$victim" --timeout-s 120 >"$dir/submit.log" 2>&1 &
  local submit_pid=$!
  if [ "$victim" != none ]; then
    local journal=$out/journals/drill-$victim.coordinator.journal
    for _ in $(seq 3000); do
      [ -f "$journal" ] && [ "$(($(wc -l <"$journal") - 1))" -ge "$kill_after" ] && break
      sleep 0.02
    done
    local pid
    pid=$(grep -o "$victim: ready (pid [0-9]*)" "$dir/launch.log" | tail -1 | grep -o '[0-9]*)' | tr -d ')')
    killed_at=$(now)
    kill -KILL "$pid"
    # Back: the launcher's next "ready" line for the victim, its timestamp against the kill.
    for _ in $(seq 600); do
      [ "$(grep -c "$victim: ready (pid" "$dir/launch.log")" -ge 2 ] && break
      sleep 0.05
    done
    back=$(grep "$victim: ready (pid" "$dir/launch.log" | tail -1 | sed -E 's/^\[([^]]*)\].*/\1/')
    back=$(python3 -c "import datetime,sys; t=datetime.datetime.strptime(sys.argv[1], '%Y-%m-%d %H:%M:%S.%f').timestamp(); print(f'{t-float(sys.argv[2]):.2f}')" "$back" "$killed_at" 2>/dev/null || echo "?")
  fi
  local status=0
  wait "$submit_pid" || status=$?
  local wall
  wall=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$started" "$(now)")
  kill -TERM "$launcher_pid"; wait "$launcher_pid" || true; launcher_pid=
  python3 - "$victim" "$dir" "$out/in-process/episodes.jsonl" "$submitted" "$status" "$wall" "${back:-–}" \
    "$(grep -c 'restart #' "$dir/launch.log" || true)" >>"$out/rows" <<'PY'
import filecmp, json, os, sys
victim, d, baseline, submitted, status, wall, back, restarts = sys.argv[1:]
path = os.path.join(d, "out", "episodes.jsonl")
lines = open(path).read().splitlines() if os.path.exists(path) else []
ids = {json.loads(l)["id"] for l in lines}
errors = sum(1 for l in lines if json.loads(l)["error"])
identical = os.path.exists(path) and filecmp.cmp(path, baseline, shallow=False)
recovery = ""
log = open(os.path.join(d, "submit.log")).read()
for line in log.splitlines():
    if "longest recovery" in line:
        recovery = line.split("longest recovery ")[1].split(")")[0]
print(json.dumps(dict(victim=victim, submitted=int(submitted), completed=len(ids), lost=int(submitted) - len(ids),
                      errors=errors, lines=len(lines), identical=identical, status=int(status), wall=float(wall),
                      back=back, restarts=int(restarts), client_recovery=recovery)))
PY
}

for victim in none "${drills[@]}"; do
  echo "== drill: $victim" >&2
  drill "$victim"
done

python3 - "$out/rows" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
base = rows[0]["wall"]
print("| process killed | submitted | completed | lost | errors | identical to in-process | exit | wall s (undisturbed %.2f) | process back after s | client reconnect s |" % base)
print("|---|---|---|---|---|---|---|---|---|---|")
bad = False
for r in rows:
    bad |= r["lost"] != 0 or not r["identical"] or r["status"] != 0 or r["lines"] != r["submitted"]
    print(f"| {r['victim']} | {r['submitted']} | {r['completed']} | {r['lost']} | {r['errors']} | "
          f"{'yes' if r['identical'] else 'NO'} | {r['status']} | {r['wall']:.2f} | {r['back']} | {r['client_recovery'] or '–'} |")
sys.exit(1 if bad else 0)
PY
