# R4R (Jain et al. 2019; `travel data make-r4r`): configs/local.yaml with hypotheses through
# waypoints (method.waypoints: every route start -> a node of a middle landmark -> a goal), so a
# hypothesis can follow a path that is not one shortest route, and a heavier alignment. Tuned on
# a subset of R4R train (bench/r4r_runs.py grid; BENCHMARKS.md "R4R"), never on val seen. Its data
# root has R4R's files as r2r/R2R_<split>.json, and R4R train as r2r/R2R_train.json, whose
# counts the length prior reads (bench/r4r_runs.py root). On R2R it loses to configs/local.yaml
# (BENCHMARKS.md "R4R"), so it is not the default.
data_root: ../shared/data
split: val_seen
map: connectivity          # or train_trajectories (the paper's map from R2R train paths)
# cache_dir: ~/.cache/travel-cpp   # default: $TRAVEL_CACHE_DIR, else ~/.cache/travel-cpp
# glove: ~/.cache/travel-cpp/glove-6B-100d.bin   # default: <cache_dir>/glove-6B-100d.bin
threads: 0                 # in-process threads, 0 = one per core

method:
  hypotheses: all_nodes    # top_k: the paper's one hypothesis per retrieved goal
  routes: metres           # a path is the shortest route in metres, as R2R's; steps: the paper's BFS
  ranking: combined        # alignment: the paper's Pano2Land; rating: Approach II (needs a VLM)
  max_hops: 7              # goals at most this many steps from the start
  keep_hypotheses: 3       # hypotheses written per episode (the best ones and the chosen)
  waypoints: 4             # the best 4 nodes of each landmark but the last are waypoints
  top_k: 3                 # goals written per episode (and the paper's k under top_k)
  repeats: 3               # tie-break repeats, mean ± std reported
  seed: 0
  success_ndtw: 0.87       # the paper's "accuracy": nDTW above this
  lazy_round_nodes: 8      # lazy grounding rounds of ~8 nodes: fewer rounds, a few more calls
  rerank: {top: 0}        # no reranker (method.rerank is not fitted on R4R)
  weights:                 # of the combined ranking, tuned on train
    goal: 1.0
    alignment: 4.0         # R4R train: 2.0 -> 4.0
    length_prior: 0.15
    direction: 0.3
    floor: 0.5
    penultimate: 0.25
    goal_room: 1.0         # all_nodes: goal score + this x the goal's room evidence
    per_hop: 0.1           # subtracted per step of the path
    turns: 0               # the action terms (Quality III) were not tuned on R4R
    turns_extra: 0
    last_turn: 0
    climbs: 0
    climbs_extra: 0
    last_seen: 0

backends:
  landmarks:
    kind: embedded
  retrieval:
    kind: embedded
    support_weight: 1.0    # retrieval score = similarity + support_weight * support
  grounding:
    kind: embedded
    threshold: 0.6         # a source "supports" a landmark at this cosine similarity
    graded: true           # graded cells max(0, (similarity - graded_floor) / (1 - graded_floor))
    graded_floor: 0.6
