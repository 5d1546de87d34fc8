# The paper's procedure (TRAVEL Approach I) on the embedded backends: top-k = 3 goals for the
# last landmark, one shortest-path hypothesis each (fewest steps), binary grounding, Pano2Land alignment.
# configs/local.yaml (the built-in defaults) goes beyond it; this file states what differs.
# BENCHMARKS.md compares the two.
data_root: ../shared/data
split: val_seen
map: connectivity

method:
  hypotheses: top_k
  routes: steps            # the paper's BFS paths (edges weight 1)
  ranking: alignment
  top_k: 3
  repeats: 3
  seed: 0
  lazy_round_nodes: 1      # ground one node a lazy round (the same choices; the fewest calls)

backends:
  landmarks: {kind: embedded}
  retrieval: {kind: embedded, support_weight: 0.5}
  grounding: {kind: embedded, threshold: 0.6, graded: false}   # binary grounding
