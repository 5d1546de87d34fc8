#!/usr/bin/env python3
"""Coordinate-descent tuning of the combined ranking's weights on R2R *train* (never val seen).

Each step changes one setting, runs `travel run --split train` on a fixed subset of the train
scans, and keeps the change if SR + nDTW improved. Prints every trial and the best config.

    python3 bench/tune_combined.py --travel build/bin/travel --data ../shared/data [--scans 20] [--rounds 2] [--from-default]
"""
import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile

import itertools

BASE = {
    "method": {"hypotheses": "all_nodes", "ranking": "combined", "max_hops": 7,
               "weights": {"goal": 1.0, "alignment": 2.0, "length_prior": 0.25, "direction": 0.3, "floor": 0.5,
                           "penultimate": 0.0, "goal_room": 0.0, "per_hop": 0.0,
                           # the action terms are fitted by travel fit-ranking, not searched here
                           "turns": 0.0, "turns_extra": 0.0, "last_turn": 0.0, "climbs": 0.0,
                           "climbs_extra": 0.0, "last_seen": 0.0}},
    "backends": {"landmarks": {"kind": "embedded"},
                 "retrieval": {"kind": "embedded", "support_weight": 1.0},
                 "grounding": {"kind": "embedded", "graded": True, "graded_floor": 0.6}},
}
# The starting point is the best of an earlier search from alignment 2, length_prior 0.5,
# direction 0.3, floor 1, graded_floor 0.5, max_hops 9 (BENCHMARKS.md has its log).
# configs/hand-weighted.yaml's values: a later search starts from them (--from-default).
DEFAULT = copy.deepcopy(BASE)
DEFAULT["method"]["weights"].update({"length_prior": 0.15, "penultimate": 0.25, "goal_room": 1.0, "per_hop": 0.1})
# (path in the config, candidate values)
KNOBS = [
    (("method", "weights", "alignment"), [1.0, 2.0, 3.0, 4.0]),
    (("method", "weights", "length_prior"), [0.1, 0.15, 0.25, 0.5, 0.75, 1.0]),
    (("method", "weights", "direction"), [0.0, 0.3, 0.6, 1.0]),
    (("method", "weights", "floor"), [0.5, 1.0, 2.0]),
    (("backends", "grounding", "graded_floor"), [0.4, 0.5, 0.6]),
    (("backends", "retrieval", "support_weight"), [0.5, 1.0, 2.0]),
    (("method", "max_hops"), [7, 9, 11]),
    (("method", "weights", "penultimate"), [0.0, 0.25, 0.5, 1.0]),
    (("method", "weights", "goal_room"), [0.0, 0.5, 1.0, 1.5]),
    (("method", "weights", "per_hop"), [0.0, 0.05, 0.1, 0.15, 0.2]),
]


def to_yaml(node, indent=0):
    """A config's nested dict as YAML lines; each value written as JSON, which YAML reads."""
    lines = []
    for key, value in node.items():
        if isinstance(value, dict):
            lines.append(" " * indent + f"{key}:")
            lines.extend(to_yaml(value, indent + 2))
        else:
            lines.append(" " * indent + f"{key}: {json.dumps(value)}")
    return lines


def evaluate(args, config, scans, workdir):
    path = os.path.join(workdir, "config.yaml")
    with open(path, "w") as f:
        f.write("\n".join(to_yaml(config)) + "\n")
    out = os.path.join(workdir, "out")
    subprocess.run([args.travel, "run", "--config", path, "--data", args.data, "--split", "train",
                    "--scans", ",".join(scans), "--out", out], check=False, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        overall = json.load(f)["overall"]
    return overall


def set_path(config, path, value):
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def get_path(config, path):
    node = config
    for key in path:
        node = node[key]
    return node


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--travel", default="build/bin/travel")
    parser.add_argument("--data", default="../shared/data")
    parser.add_argument("--scans", type=int, default=20, help="how many train scans (every third, sorted)")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--from-default", action="store_true", help="start from configs/local.yaml's values")
    args = parser.parse_args()
    with open(os.path.join(args.data, "r2r", "R2R_train.json")) as f:
        all_scans = sorted({p["scan"] for p in json.load(f)})
    scans = all_scans[::3][: args.scans]
    best = copy.deepcopy(DEFAULT if args.from_default else BASE)
    with tempfile.TemporaryDirectory() as workdir:
        result = evaluate(args, best, scans, workdir)
        objective = lambda r: r["sr"] + r["ndtw"]
        best_score = objective(result)
        print(f"base: SR {100*result['sr']:.1f} nDTW {100*result['ndtw']:.1f} SPL {100*result['spl']:.1f} "
              f"({result['episodes']} train episodes, {len(scans)} scans)", flush=True)
        for round_index in range(args.rounds):
            changed = False
            for path, values in KNOBS:
                for value in values:
                    if get_path(best, path) == value:
                        continue
                    trial = copy.deepcopy(best)
                    set_path(trial, path, value)
                    r = evaluate(args, trial, scans, workdir)
                    mark = ""
                    if objective(r) > best_score + 1e-9:
                        best, best_score, changed, mark = trial, objective(r), True, "  <- kept"
                    print(f"round {round_index + 1} {'.'.join(path)}={value}: SR {100*r['sr']:.1f} "
                          f"nDTW {100*r['ndtw']:.1f} SPL {100*r['spl']:.1f}{mark}", flush=True)
            if not changed:
                break
    print("best config:\n" + "\n".join(to_yaml(best)))


if __name__ == "__main__":
    sys.exit(main())
