# The default before Quality III, reported beside it: configs/local.yaml with the combined
# ranking's weights tuned by hand on R2R train (coordinate descent, bench/tune_combined.py) and
# no weight on the action terms (turns, climbs, last_seen). configs/local.yaml's weights are
# fitted instead (travel fit-ranking). Relative paths resolve against the current directory.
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
  top_k: 3                 # goals written per episode (and the paper's k under top_k)
  repeats: 3               # tie-break repeats, mean ± std reported
  seed: 0
  success_ndtw: 0.87       # the paper's "accuracy": nDTW above this
  lazy_round_nodes: 8      # lazy grounding rounds of ~8 nodes: fewer rounds, a few more calls
  rerank: {top: 0}        # no reranker (method.rerank is fitted for the fitted weights, not these)
  weights:                 # of the combined ranking, tuned on train
    goal: 1.0
    alignment: 2.0
    length_prior: 0.15
    direction: 0.3
    floor: 0.5
    penultimate: 0.25
    goal_room: 1.0         # all_nodes: goal score + this x the goal's room evidence
    per_hop: 0.1           # subtracted per step of the path
    turns: 0               # the action terms: none here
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
