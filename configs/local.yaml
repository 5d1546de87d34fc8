# The default configuration: the best embedded setup (no network, no model server), its ranking
# weights fitted on R2R train only (travel fit-ranking; BENCHMARKS.md has the log). It goes beyond the
# paper: every node within max_hops is a goal and the combined ranking scores its path
# (common/method/combined_ranking.hpp). configs/paper.yaml is the paper's procedure.
# Relative paths resolve against the current directory; ~ is the home directory.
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
  weights:                 # of the combined ranking: fitted on R2R train by
                           # `travel fit-ranking --split train` (configs/hand-weighted.yaml: the
                           # hand-tuned weights before it)
    goal: 2.080            # the goal's retrieval score
    alignment: 4.609       # landmark coverage along the path
    length_prior: 0.254    # log P(steps | instruction words), counted on train
    direction: 0.576       # the first step turns as the instruction says
    floor: 0.985           # the height change agrees with the stairs said
    penultimate: 0.841     # the second-to-last landmark seen at the goal
    per_hop: 0.043         # subtracted per step of the path
    turns: 0.802           # the instruction's turns the path makes, in order
    turns_extra: 0.304     # subtracted per turn of the path not said
    last_turn: 0.344       # the last turns agree
    climbs: 1.930          # the instruction's climbs the path makes, in order
    climbs_extra: 0.670    # subtracted per climb of the path not said
    last_seen: 0.380       # the last landmark's best grounding on the path
    goal_room: 1.0         # all_nodes: goal score + this x the goal's room evidence (not fitted)
  rerank:                  # the choice among the ranking's 3 best: a small network over the
                           # score, the steps and log metres against the words
                           # (common/method/rerank.hpp), fitted on train by `travel fit-ranking
                           # --split train --fixed <every term>`; {top: 0} turns it off
    top: 3
    mean: [9.716, 5.0661, 2.2705, 7.2615]
    scale: [2.1101, 0.87332, 0.32923, 1.6319]
    linear: [0.85235, 0.15522, 0.17095, 0.4448]
    bias: [0.1699, -0.01093, -0.40638, -0.031804, -0.6217, -0.18783, -0.032386, 0.22622]
    output: [-0.49541, -0.14345, -0.44308, -0.269, -0.95551, -0.65228, -0.26996, -0.8218]
    hidden:
      - [-0.21318, 0.13108, 0.089394, -0.35939]
      - [-0.1181, -0.032249, -0.0046433, -0.055197]
      - [0.079919, -0.29419, 0.065532, -0.11654]
      - [-0.20599, -0.038802, -0.0042659, -0.069115]
      - [-0.060664, 0.21941, 0.62796, -0.29891]
      - [0.17093, 0.4994, 0.2779, 0.050405]
      - [-0.20643, -0.037818, -0.0059159, -0.068621]
      - [-0.027461, -0.24895, 0.72302, 0.30477]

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
