#!/usr/bin/env python3
"""REVERIE: what the pointer buys over simpler choices at the same stops. Reads a run's
episodes.jsonl (travel run --task reverie) and the data root's objects, and scores, at each
episode's first-repeat stop, among the objects seen from it (non-empty views):

  run      the run's own pointed_object (RGS as summary.json's first repeat),
  random   the expected RGS of a uniform choice (1 / candidates where the target is one),
  largest  the candidate whose boxes cover the most of its views (ties: lower id),
  ceiling  the target is among the candidates (= REVERIE's SR of the stop).

Reads no object names.

    python3 bench/reverie_pointer_baselines.py OUT_DIR DATA_ROOT
"""
import json
import os
import sys


def main(out_dir, data_root):
    objects, n = {}, 0
    score = {"run": 0.0, "random": 0.0, "largest": 0.0, "ceiling": 0.0}
    with open(os.path.join(out_dir, "episodes.jsonl")) as f:
        for line in f:
            e = json.loads(line)
            if e.get("task") != "reverie":
                sys.exit(f"{e['id']} is no REVERIE episode")
            n += 1
            scan = e["scan"]
            if scan not in objects:
                with open(os.path.join(data_root, "observations", "objects", f"{scan}.json")) as g:
                    objects[scan] = json.load(g)
            stop = (e["chosen"] or [e["start"]])[-1]
            seen = [o for o in objects[scan].get(stop, []) if o.get("views")]
            ids = [o["id"] for o in seen]
            target = e["target_object"]
            score["run"] += e.get("pointed_object") == target
            if target in ids:
                score["ceiling"] += 1
                score["random"] += 1 / len(ids)
            if seen:
                area = lambda o: sum(w * h for _, _, w, h in o.get("boxes", [])) / (640 * 480)
                largest = max(seen, key=lambda o: (area(o), -o["id"]))
                score["largest"] += largest["id"] == target
    print(f"{n} episodes: " + ", ".join(f"{k} RGS {100 * v / n:.1f}" for k, v in score.items()))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
