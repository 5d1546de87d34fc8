#!/usr/bin/env bash
# deploy.containers: the deployment files run, in containers (podman, as root).
#   1. the base image from Debian's archive (deploy/container/make_base_image.sh, tarball cached)
#      and the project image from this build (deploy/container/build_image.sh);
#   2. deploy/compose/compose.yaml up (podman-compose): broker, coordinator, evaluator, every stage,
#      three grounding workers, CURVE on, data read-only; `travel submit` from the host of the
#      paper's five val seen scans to the coordinator's address on the project network, once
#      untouched and once with a grounding container killed mid-run;
#   3. deploy/kubernetes under `podman play kube` (tests/deploy/kube_overlay.py), the same
#      submission with a grounding container killed mid-run;
#   4. everything taken down, and nothing of it left (containers, pods, networks, volumes).
# Each run must give every episode exactly one result and the episodes.jsonl of the in-process
# run this test makes with the same build. Only loopback and the containers' own podman network
# addresses are used. Where podman cannot run here the test skips (77) naming why, and fails
# under CI=true: it never passes without having run.
set -euo pipefail
travel="$1"; source_dir="$2"
bin=$(cd "$(dirname "$travel")" && pwd)
build_dir=$(dirname "$bin")
test_start=$EPOCHREALTIME

unavailable() {
  if [ "${CI:-}" = true ]; then echo "FAIL (CI=true, so this test must run): $*"; exit 1; fi
  echo "skipped: $*"; exit 77
}
[ "$(id -u)" = 0 ] || unavailable "rootful podman needs root (run as root; setup.sh installs podman)"
for tool in podman podman-compose debootstrap runc; do
  command -v "$tool" >/dev/null || unavailable "no $tool (setup.sh installs podman, runc, debootstrap, podman-compose)"
done
scans=8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF
data="${TRAVEL_DATA_ROOT:-$source_dir/../shared/data}"
if [ ! -f "$data/r2r/R2R_val_seen.json" ]; then
  data="$source_dir/data/demo"; scans=""
  [ -d "$data/r2r" ] || unavailable "no R2R data at ${TRAVEL_DATA_ROOT:-$source_dir/../shared/data} and no demo world at $data"
  echo "no R2R data: using the demo world $data"
fi
data=$(cd "$data" && pwd)
cache_dir="${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}"
[ -f "$cache_dir/glove-6B-100d.bin" ] || unavailable "no word vectors at $cache_dir/glove-6B-100d.bin (setup.sh fetches them)"

export CONTAINERS_CONF="$source_dir/deploy/container/containers.conf"
podman info > /dev/null 2> /tmp/travel-podman-info.$$ ||
  { reason=$(tail -n 3 /tmp/travel-podman-info.$$); rm -f /tmp/travel-podman-info.$$; unavailable "podman info fails: $reason"; }
rm -f /tmp/travel-podman-info.$$

# Everything this run makes carries its id: the compose project, the pods, the network, the image.
id="travel-test-$$"
project="traveltest$$"
kube_network="$id-net"
image="localhost/travel-cpp:$id"
base=localhost/travel-base:bookworm
work=$(mktemp -d)
chmod 755 "$work"
pids=()
left_behind() {  # what of this run is still there
  podman ps -a --format '{{.Names}}' | grep -E "^($project|$id)" || true
  podman pod ps --format '{{.Name}}' | grep -E "^$id" || true
  podman network ls --format '{{.Name}}' | grep -E "^($project|$id)" || true
  podman volume ls --format '{{.Name}}' | grep -E "^($project|$id)" || true
}
take_down() {
  [ -f "$work/env" ] && (set -a; . "$work/env"; podman-compose -p "$project" -f "$source_dir/deploy/compose/compose.yaml" down -t 5) \
    > "$work/compose-down.log" 2>&1 || true
  for file in "$work"/kube-*.yaml; do [ -f "$file" ] && podman play kube --down "$file" >> "$work/kube-down.log" 2>&1 || true; done
  podman ps -a --format '{{.Names}}' | grep -E "^($project|$id)" | xargs -r podman rm -f -t 0 > /dev/null 2>&1 || true
  podman pod ps --format '{{.Name}}' | grep -E "^$id" | xargs -r podman pod rm -f > /dev/null 2>&1 || true
  podman network ls --format '{{.Name}}' | grep -E "^($project|$id)" | xargs -r podman network rm -f > /dev/null 2>&1 || true
  podman volume ls --format '{{.Name}}' | grep -E "^($project|$id)" | xargs -r podman volume rm -f > /dev/null 2>&1 || true
}
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  take_down
  podman rmi -f "$image" > /dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
logs_of() {  # container-name prefix: the last lines of each one's log
  for name in $(podman ps -a --format '{{.Names}}' | grep -E "^$1" | grep -v -- '-infra$'); do
    echo "--- podman logs $name"; podman logs --tail 15 "$name" 2>&1 || true
  done
}
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }; done
  logs_of "$project"; logs_of "$id"
  exit 1
}
elapsed() { awk "BEGIN {printf \"%.1f\", $EPOCHREALTIME - $1}"; }
wait_for() {  # SECONDS COMMAND...: until COMMAND succeeds
  local seconds=$1; shift
  for ((i = 0; i < seconds * 5; i++)); do "$@" && return 0; sleep 0.2; done
  return 1
}

selection=(--data "$data" --split val_seen)
[ -n "$scans" ] && selection+=(--scans "$scans")

# The references, on the host with this build: in process, and as services (travel-launch).
start=$EPOCHREALTIME
"$travel" run --config "$source_dir/configs/local.yaml" "${selection[@]}" --out "$work/in-process" \
  > "$work/in-process.log" 2>&1 || fail "the in-process run"
in_process_s=$(elapsed "$start")
episodes=$(wc -l < "$work/in-process/episodes.jsonl")
[ "$episodes" -gt 0 ] || fail "the in-process run wrote no episodes"
start=$EPOCHREALTIME
"$travel" run --mode services --config "$source_dir/configs/local.yaml" "${selection[@]}" --out "$work/services" \
  > "$work/services.log" 2>&1 || fail "the run with --mode services"
services_s=$(elapsed "$start")
cmp -s "$work/in-process/episodes.jsonl" "$work/services/episodes.jsonl" || fail "--mode services differs from in-process"

# The images.
start=$EPOCHREALTIME
bash "$source_dir/deploy/container/make_base_image.sh" "$base" > "$work/base-image.log" 2>&1 ||
  fail "the base image (deploy/container/make_base_image.sh)"
base_s=$(elapsed "$start")
podman run --rm "$base" true > "$work/podman-run.log" 2>&1 ||
  unavailable "podman cannot run a container here: $(tail -n 3 "$work/podman-run.log")"
start=$EPOCHREALTIME
bash "$source_dir/deploy/container/build_image.sh" "$build_dir" "$image" "$base" > "$work/image.log" 2>&1 ||
  fail "the project image (deploy/container/build_image.sh)"
image_s=$(elapsed "$start")
image_bytes=$(podman image inspect -f '{{.Size}}' "$image")
podman run --rm "$image" travel --help > /dev/null 2>&1 || fail "travel --help does not run in $image"
# Every executable and the image codec module find their libraries in the image.
podman run --rm "$image" bash -c 'for f in /usr/local/bin/travel*; do ldd "$f" | sed "s|^|$f: |"; done' \
  > "$work/ldd.log" 2>&1 || fail "ldd in $image"
! grep "not found" "$work/ldd.log" || fail "libraries missing in $image (deploy/container/Dockerfile's packages)"

# CURVE keys, laid out as deploy/compose/compose.yaml says, readable by the image's user.
keys="$work/keys"
mkdir -p "$keys/server" "$keys/worker"
for name in server worker client; do "$travel" keygen --out "$keys/$name" > /dev/null; done
cp "$keys/server.key" "$keys/server.pub" "$keys/server/"
cp "$keys/worker.key" "$keys/worker/"; cp "$keys/server.pub" "$keys/worker/"
{ echo "# accepted by the broker and the coordinator"
  for name in server worker client; do grep -v '^#' "$keys/$name.pub"; done; } > "$keys/server/allowed"
chown -R 10001:10001 "$keys/server" "$keys/worker"
reports="$work/reports"
mkdir -p "$reports"; chown 10001:10001 "$reports"

# SUBMIT NAME COORDINATOR [KILL]: the submission from the host; with KILL, that grounding
# container is killed mid-run: it is stopped (SIGSTOP) before the submission, so that it holds
# the requests the broker gives it, and killed (SIGKILL) once a tenth of the episodes are done
# (or after 2 s), the run still going. Checks every result.
submit() {
  local name=$1 coordinator=$2 kill_target=${3:-}
  [ -z "$kill_target" ] || podman kill -s STOP "$kill_target" > /dev/null || fail "podman kill -s STOP $kill_target"
  local start=$EPOCHREALTIME
  "$travel" submit --coordinator "$coordinator" "${selection[@]}" --out "$work/client-$name" \
    --evaluator-out "/reports/$name" --run-id "$id-$name" \
    --secret-key "$keys/client.key" --server-public-key "$keys/server.pub" --timeout-s 120 \
    > "$work/submit-$name.log" 2>&1 &
  local pid=$!
  pids+=("$pid")
  if [ -n "$kill_target" ]; then
    # Episodes whose grounding went to the others finish meanwhile (or, where each episode's
    # batches went to every worker, none does until the kill).
    wait_for 2 grep -q "episodes, [0-9]* failed" "$work/submit-$name.log" || true
    podman kill -s KILL "$kill_target" > /dev/null || fail "podman kill $kill_target"
    kill -0 "$pid" 2>/dev/null || fail "$name: the run ended before $kill_target was killed: not mid-run"
    local killed_at=$EPOCHREALTIME progress
    progress=$(grep -o '[0-9]*/[0-9]* episodes' "$work/submit-$name.log" | tail -n 1 || true)
  fi
  wait "$pid" || fail "$name: travel submit failed"
  submit_s=$(elapsed "$start")
  [ -z "$kill_target" ] ||
    echo "$name: killed $kill_target mid-run (${progress:-no episodes} done); the run finished $(elapsed "$killed_at") s later"
  # The client's files, written from the records the services sent back, and the evaluator's
  # own copy in its container's volume.
  local out="$work/client-$name"
  cmp -s "$work/in-process/episodes.jsonl" "$out/episodes.jsonl" ||
    fail "$name: episodes.jsonl differs from the in-process run's ($(diff "$work/in-process/episodes.jsonl" "$out/episodes.jsonl" | head -c 300))"
  cmp -s "$out/episodes.jsonl" "$reports/$name/episodes.jsonl" ||
    fail "$name: the evaluator's episodes.jsonl in its volume differs from the client's"
  python3 - "$work/in-process/episodes.jsonl" "$out/episodes.jsonl" "$out/summary.json" "$name" <<'PY' || fail "$name: results"
import json, sys
expected = [json.loads(line)["id"] for line in open(sys.argv[1])]
got = [json.loads(line)["id"] for line in open(sys.argv[2])]
twice = sorted({e for e in got if got.count(e) > 1})
missing = sorted(set(expected) - set(got))
errors = json.load(open(sys.argv[3]))["errors"]
if twice or missing or len(got) != len(expected) or errors:
    sys.exit(f"{sys.argv[4]}: {len(got)} results of {len(expected)} episodes, twice: {twice[:5]}, missing: {missing[:5]}, errors: {errors}")
print(f"{sys.argv[4]}: {len(got)} episodes, each with exactly one result, 0 errors; identical to the in-process run")
PY
}

# READY PREFIX WORKERS SECONDS: the broker container has registered that many workers.
ready() { [ "$(podman logs "$1" 2>&1 | grep -c "ready for '")" -ge "$2" ]; }
# The broker dropped a grounding worker and gave its requests to another.
lost_grounding_worker() {
  podman logs "$1" > "$work/broker-now.log" 2>&1
  grep -q "of 'grounding' .*\(dropped\|disconnected\)" "$work/broker-now.log" &&
    grep -q "requests of worker .* of 'grounding' go to another worker" "$work/broker-now.log"
}
address_of() { podman inspect -f '{{range .NetworkSettings.Networks}}{{.IPAddress}}{{end}}' "$1"; }
pod_address() { address_of "$(podman pod inspect -f '{{.InfraContainerID}}' "$1")"; }

# The compose deployment.
compose=(podman-compose -p "$project" -f "$source_dir/deploy/compose/compose.yaml")
printf 'TRAVEL_IMAGE=%s\nTRAVEL_DATA=%s\nTRAVEL_KEYS=%s\nTRAVEL_REPORTS=%s\n' "$image" "$data" "$keys" "$reports" > "$work/env"
start=$EPOCHREALTIME
(set -a; . "$work/env"; "${compose[@]}" up -d) > "$work/compose-up.log" 2>&1 || fail "podman-compose up"
wait_for 120 ready "${project}_broker_1" 8 || fail "compose: the broker did not register the 8 workers"
wait_for 60 bash -c "podman logs ${project}_coordinator_1 2>&1 | grep -q '^listening '" || fail "compose: the coordinator is not listening"
compose_start_s=$(elapsed "$start")
containers=$(podman ps --format '{{.Names}}' | grep -c "^${project}_")
[ "$containers" = 10 ] || fail "compose: $containers containers running, not 10"
coordinator="tcp://$(address_of "${project}_coordinator_1"):5556"
echo "compose: $containers containers up in $compose_start_s s; coordinator $coordinator"
submit compose "$coordinator"
compose_s=$submit_s
submit compose-kill "$coordinator" "${project}_grounding-2_1"
compose_kill_s=$submit_s
wait_for 30 lost_grounding_worker "${project}_broker_1" ||
  fail "compose: the broker logged no grounding worker lost, or no requests of it redelivered, after the kill"
(set -a; . "$work/env"; "${compose[@]}" down -t 10) > "$work/compose-down.log" 2>&1 || fail "podman-compose down"
rm -f "$work/env"
# podman-compose 1.0.3 leaves the project's network: removed as `docker-compose down` would.
podman network rm "${project}_default" > /dev/null || fail "podman network rm ${project}_default"
[ -z "$(left_behind)" ] || fail "compose down left: $(left_behind | tr '\n' ' ')"

# The Kubernetes manifests under play kube: the broker first, then the rest with its address.
overlay=(python3 "$source_dir/tests/deploy/kube_overlay.py" --manifests "$source_dir/deploy/kubernetes"
  --prefix "$id" --image "$image" --host-config "$work/kube-config.yaml" --server-keys "$keys/server"
  --worker-keys "$keys/worker" --data "$data" --reports "$reports")
"${overlay[@]}" --local-config "$source_dir/configs/local.yaml" --config-out "$work/kube-config.yaml" || fail "kube overlay: config"
chmod 644 "$work/kube-config.yaml"
"${overlay[@]}" --only broker --out "$work/kube-broker.yaml" || fail "kube overlay: broker"
podman network create "$kube_network" > /dev/null || fail "podman network create $kube_network"
start=$EPOCHREALTIME
podman play kube --network "$kube_network" "$work/kube-broker.yaml" > "$work/kube-play.log" 2>&1 || fail "play kube: broker"
broker_pod="$id-broker-pod-0"
broker_ip=$(pod_address "$broker_pod")
[ -n "$broker_ip" ] || fail "play kube: no address for $broker_pod"
"${overlay[@]}" --except broker --broker-ip "$broker_ip" --out "$work/kube-rest.yaml" || fail "kube overlay: the rest"
podman play kube --network "$kube_network" "$work/kube-rest.yaml" >> "$work/kube-play.log" 2>&1 || fail "play kube: the rest"
grounding_replicas=$(python3 -c "import yaml,sys; print(yaml.safe_load(open(sys.argv[1]))['spec']['replicas'])" "$source_dir/deploy/kubernetes/grounding.yaml")
kube_workers=$((5 + grounding_replicas))  # evaluator, landmarks, retrieval, paths, alignment, grounding
wait_for 120 ready "$broker_pod-broker" "$kube_workers" || fail "play kube: the broker did not register the $kube_workers workers"
wait_for 60 bash -c "podman logs $id-coordinator-pod-0-coordinator 2>&1 | grep -q '^listening '" || fail "play kube: the coordinator is not listening"
kube_start_s=$(elapsed "$start")
pods=$(podman pod ps --format '{{.Name}}' | grep -c "^$id-")
coordinator="tcp://$(pod_address "$id-coordinator-pod-0"):5556"
echo "play kube: $pods pods up in $kube_start_s s; broker $broker_ip, coordinator $coordinator"
submit kube "$coordinator" "$id-grounding-pod-1-grounding"
kube_kill_s=$submit_s
wait_for 30 lost_grounding_worker "$broker_pod-broker" ||
  fail "play kube: the broker logged no grounding worker lost, or no requests of it redelivered, after the kill"
for file in "$work/kube-rest.yaml" "$work/kube-broker.yaml"; do
  podman play kube --down "$file" >> "$work/kube-down.log" 2>&1 || fail "play kube --down $(basename "$file")"
done
podman network rm "$kube_network" > /dev/null || fail "podman network rm $kube_network"
rm -f "$work"/kube-*.yaml
[ -z "$(left_behind)" ] || fail "play kube --down left: $(left_behind | tr '\n' ' ')"

rate() { awk "BEGIN {printf \"%.1f\", $episodes / $1}"; }
echo "image $image: $(awk "BEGIN {printf \"%.0f\", $image_bytes / 1e6}") MB; base image $base_s s, project image $image_s s"
echo "start-up: compose $compose_start_s s (10 containers), play kube $kube_start_s s ($pods pods)"
echo "episodes/s ($episodes episodes): in-process $(rate "$in_process_s") ($in_process_s s), travel run --mode services $(rate "$services_s") ($services_s s)," \
  "compose $(rate "$compose_s") ($compose_s s), compose with a grounding container killed $(rate "$compose_kill_s") ($compose_kill_s s)," \
  "play kube with a grounding container killed $(rate "$kube_kill_s") ($kube_kill_s s)"
echo "nothing left running; the whole test took $(elapsed "$test_start") s"
