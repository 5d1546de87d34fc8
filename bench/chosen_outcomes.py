#!/usr/bin/env python3
"""Where the chosen path goes wrong: each episode of a run (episodes.jsonl) in the first of
these that holds for its chosen path (first repeat) against the reference:
exact reference path, reference goal by another route, wrong first step, stops short on the
reference path (a proper prefix of it), overshoots along it (the reference is a proper prefix
of it), diverges later. A failed episode counts as its start alone.

    python3 bench/chosen_outcomes.py out/train-local [out/train-other ...]
"""
import json
import sys

KINDS = ["exact reference path", "reference goal by another route", "wrong first step",
         "stops short on the reference path", "overshoots along it", "diverges later"]


def outcome(chosen, ref):
    if chosen == ref:
        return 0
    if chosen[-1] == ref[-1]:
        return 1
    if len(chosen) < 2 or len(ref) < 2 or chosen[1] != ref[1]:
        return 2 if len(chosen) >= 2 else 3
    if ref[:len(chosen)] == chosen:
        return 3
    if chosen[:len(ref)] == ref:
        return 4
    return 5


def tally(run):
    counts, n = [0] * len(KINDS), 0
    with open(f"{run}/episodes.jsonl") as f:
        for line in f:
            r = json.loads(line)
            if not r.get("reference"):
                continue
            counts[outcome(r.get("chosen") or [r["start"]], r["reference"])] += 1
            n += 1
    return counts, n


def main(runs):
    tallies = [tally(run) for run in runs]
    print("| outcome | " + " | ".join(runs) + " |")
    print("|---|" + "---|" * len(runs))
    for k, kind in enumerate(KINDS):
        print(f"| {kind} | " + " | ".join(f"{100 * c[k] / n:.1f} %" for c, n in tallies) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
