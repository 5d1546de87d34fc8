# TRAVEL as containers on one host: the broker, the coordinator, the evaluator, every stage of the
# combined ranking and three grounding workers, each its own container on the project's network,
# reaching the broker by name over CURVE (rating, Approach II's stage, needs a model server and
# is not started: a travel-rating service like grounding's, with a config naming the server, adds it). `travel submit` runs on the host against the
# coordinator's address on that network.
#
#   export TRAVEL_DATA=/path/to/data TRAVEL_KEYS=$PWD/keys TRAVEL_REPORTS=$PWD/reports
#   podman-compose -p travel -f deploy/compose/compose.yaml up -d     # or docker-compose
#   travel submit --coordinator tcp://$(podman inspect -f '{{range .NetworkSettings.Networks}}{{.IPAddress}}{{end}}' travel_coordinator_1):5556 \
#     --data "$TRAVEL_DATA" --split val_seen --out out/run1 \
#     --secret-key keys/client.key --server-public-key keys/server/server.pub
#   podman-compose -p travel -f deploy/compose/compose.yaml down; podman network rm travel_default
#   (podman-compose 1.0.3 leaves the network behind; docker-compose down removes it)
#
# TRAVEL_KEYS holds what `travel keygen` made, readable by the image's user (uid 10001):
#   server/server.key server/server.pub server/allowed   (the broker's and the coordinator's)
#   worker/worker.key worker/server.pub                  (every other container's)
# `allowed` lists server.pub (the coordinator is the broker's client too), worker.pub and the
# client's public key. TRAVEL_DATA is mounted read-only at
# /data. The client writes the run's files (--out) on its own host from the records the
# services send back; `--evaluator-out /reports/run1` has the evaluator write a copy under
# TRAVEL_REPORTS too (mounted at /reports, writable by uid 10001). Every process reads the
# image's /etc/travel/local.yaml (configs/local.yaml).
# tests/deploy/containers.sh runs exactly this file.
version: "3"

x-worker: &worker
  image: ${TRAVEL_IMAGE:-localhost/travel-cpp:latest}
  depends_on: [broker]
  volumes:
    - ${TRAVEL_DATA:-./data}:/data:ro
    - ${TRAVEL_KEYS:-./keys}/worker:/etc/travel/keys:ro

services:
  broker:
    image: ${TRAVEL_IMAGE:-localhost/travel-cpp:latest}
    command: [travel-broker, --bind, "tcp://0.0.0.0:5555",
              --secret-key, /etc/travel/keys/server.key, --allow-list, /etc/travel/keys/allowed]
    volumes:
      - ${TRAVEL_KEYS:-./keys}/server:/etc/travel/keys:ro

  coordinator:
    image: ${TRAVEL_IMAGE:-localhost/travel-cpp:latest}
    depends_on: [broker]
    command: [travel-coordinator, --config, /etc/travel/local.yaml, --data, /data,
              --bind, "tcp://0.0.0.0:5556", --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/server.key, --server-public-key, /etc/travel/keys/server.pub,
              --allow-list, /etc/travel/keys/allowed]
    volumes:
      - ${TRAVEL_DATA:-./data}:/data:ro
      - ${TRAVEL_KEYS:-./keys}/server:/etc/travel/keys:ro

  evaluator:
    <<: *worker
    command: [travel-evaluator, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]
    volumes:
      - ${TRAVEL_DATA:-./data}:/data:ro
      - ${TRAVEL_KEYS:-./keys}/worker:/etc/travel/keys:ro
      - ${TRAVEL_REPORTS:-./reports}:/reports

  landmarks:
    <<: *worker
    command: [travel-landmarks, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]

  retrieval:
    <<: *worker
    command: [travel-retrieval, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]

  paths:
    <<: *worker
    command: [travel-paths, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]

  grounding-1:
    <<: *worker
    command: &grounding [travel-grounding, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
                         --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]
  grounding-2:
    <<: *worker
    command: *grounding
  grounding-3:
    <<: *worker
    command: *grounding

  alignment:
    <<: *worker
    command: [travel-alignment, --config, /etc/travel/local.yaml, --data, /data, --broker, "tcp://broker:5555",
              --secret-key, /etc/travel/keys/worker.key, --server-public-key, /etc/travel/keys/server.pub]
