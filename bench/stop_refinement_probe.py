#!/usr/bin/env python3
"""Probe for the Quality II issue's stop refinement: would moving a run's chosen goal to the
graph neighbour where the last landmark's object is seen largest (REVERIE's 2-D boxes) stop at
the reference's goal more often? Offline, on a run's episodes.jsonl (tune on train only):

    build/bin/travel run --split train --out out/train-local
    python3 bench/stop_refinement_probe.py out/train-local ../shared/data

An object matches the last landmark when they share a word of 3+ letters; a viewpoint's
nearness is sqrt(largest box area / 640x480) over its matching objects. For each margin, with
and without requiring the chosen goal to have no matching object: how many episodes the move
would put on the exact goal (gain) and take off it (loss).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "verify_metrics"))
from verify_metrics import load_graph  # noqa: E402  (the independent check's graph reader)


def load_scan(data, scan, cache):
    if scan not in cache:
        _, adjacent = load_graph(data, scan)
        cache[scan] = (adjacent, json.load(open(f"{data}/observations/objects/{scan}.json")))
    return cache[scan]


def words(text):
    return {w for w in text.lower().replace("#", " ").replace("_", " ").split() if len(w) > 2}


def nearness(objects, landmark):
    wanted, best = words(landmark), 0.0
    for o in objects:
        if wanted & words(o["name"]):
            for box in o.get("boxes", []):
                best = max(best, box[2] * box[3] / (640 * 480))
    return math.sqrt(best)


def main(run, data):
    cache, episodes, exact = {}, [], 0
    for line in open(f"{run}/episodes.jsonl"):
        e = json.loads(line)
        if e["error"] or not e["landmarks"]:
            continue
        adjacent, objects = load_scan(data, e["scan"], cache)
        goal, ref = e["chosen"][-1], e["reference"][-1]
        exact += goal == ref
        candidates = [goal] + sorted(adjacent[goal])
        episodes.append((goal, ref, {c: nearness(objects.get(c, []), e["landmarks"][-1]) for c in candidates}))
    print(f"{len(episodes)} episodes, {exact} at the exact goal")
    print("margin  goal-unmatched-only  gain  loss")
    for margin in (0.0, 0.1, 0.2, 0.3, 0.4):
        for only_unmatched in (False, True):
            gain = loss = 0
            for goal, ref, near in episodes:
                if only_unmatched and near[goal] > 0:
                    continue
                best = max(near, key=lambda c: (near[c], c == goal))
                if near[best] > near[goal] + margin:
                    gain += best == ref
                    loss += goal == ref
            print(f"{margin:6.1f}  {str(only_unmatched):19}  {gain:4}  {loss:4}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
