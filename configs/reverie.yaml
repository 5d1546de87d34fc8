# REVERIE's configuration (`travel run --task reverie --config configs/reverie.yaml`): the embedded
# setup of configs/hand-weighted.yaml with three changes, each measured on REVERIE train
# (BENCHMARKS.md "REVERIE"): the length prior counted on REVERIE train, whose short instructions
# say nothing of the route's length as R2R's do, and the combined ranking's weights fitted on
# REVERIE train by
#   travel fit-ranking --task reverie --split train --config <configs/hand-weighted.yaml with
#     length_prior_from: reverie> --fixed direction,turns,turns_extra,last_turn --out <file>
# where the right hypotheses are those from whose end the target is seen (each scored by its SPL).
# REVERIE's instructions name a goal, not turns: fitted too, the turn terms gained nothing on
# held-out train scans; kept at the hand weights' values, the fit gains there.
# Then method.weights.goal_object (not fitted; chosen on REVERIE train over 1-4): each node's
# object evidence, the target's similarity to the captions the boxes of its best candidate lie
# in, from every viewpoint that sees that object (common/backends/object_pointer.hpp), is added
# to its score: train SR 40.4 -> 52.5, RGS 13.4 -> 19.1 with the pointer's change.
# Then the pointer's geometric prior (backends.retrieval.pointer_prior_from): on REVERIE train,
# each half of its scans counted on the other half, RGS 19.0 -> 23.0 and SR 52.2 -> 54.0.
# Then the anchor (backends.retrieval.pointer_anchor_weight): the captions' evidence of the
# landmark named right after the target ("the trinket on the shelf"); on REVERIE train, each fifth
# of its scans with the priors counted on the other four, SR 54.9 -> 57.4, RGS 24.3 -> 25.4
# (weight 1; 0.3, 0.6, 1.5, 2, 3 gave RGS 24.8, 25.1, 25.0, 24.5, 23.1).
# Nothing here was chosen on val seen. A REVERIE run reads captions only (the objects' names are
# the benchmark's answer key) unless --oracle-object-names says otherwise.
# Relative paths resolve against the current directory; ~ is the home directory.
data_root: ../shared/data
split: val_seen
map: connectivity
threads: 0                 # in-process threads, 0 = one per core

method:
  hypotheses: all_nodes
  routes: metres
  ranking: combined
  max_hops: 7
  keep_hypotheses: 3
  top_k: 3
  repeats: 3
  seed: 0
  success_ndtw: 0.87
  lazy_round_nodes: 8
  rerank: {top: 0}        # no reranker (method.rerank is not fitted on REVERIE)
  length_prior_from: reverie # P(hops | words) counted on REVERIE train, not R2R train
  weights:                 # fitted on REVERIE train (travel fit-ranking --task reverie), from
                           # configs/hand-weighted.yaml's; direction and the turns fixed at its
    goal: 2.819            # the goal's retrieval score (the target's, for REVERIE)
    alignment: 2.976       # landmark coverage along the path
    length_prior: 0.556    # log P(steps | instruction words), counted on REVERIE train
    direction: 0.300       # the first step turns as the instruction says
    floor: 0.176           # the height change agrees with the stairs said
    penultimate: 1.087     # the second-to-last landmark seen at the goal
    per_hop: 0.218         # subtracted per step of the path
    turns: 0.000           # the instruction's turns the path makes, in order
    turns_extra: 0.000     # subtracted per turn of the path not said
    last_turn: 0.000       # the last turns agree
    climbs: 2.173          # the instruction's climbs the path makes, in order
    climbs_extra: 0.072    # subtracted per climb of the path not said
    last_seen: 1.453       # the last landmark's best grounding on the path
    goal_room: 1.0         # all_nodes: goal score + this x the goal's room evidence (not fitted)
    goal_object: 2.0       # all_nodes: goal score + this x the goal's object evidence, its best
                           # candidate's (chosen on REVERIE train over 1, 2, 3, 4; not fitted)

backends:
  landmarks:
    kind: embedded
  retrieval:
    kind: embedded
    support_weight: 1.0    # retrieval score = similarity + support_weight * support
    pointer_prior_from: reverie # how the object the target word names looks in its boxes,
    pointer_prior_weight: 0.05  # counted on REVERIE train (common/backends/pointer_prior.hpp)
    pointer_anchor_weight: 1.0  # the captions' evidence of the landmark after the target
  grounding:
    kind: embedded
    threshold: 0.6         # a source "supports" a landmark at this cosine similarity
    graded: true           # graded cells max(0, (similarity - graded_floor) / (1 - graded_floor))
    graded_floor: 0.6
