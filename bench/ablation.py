#!/usr/bin/env python3
"""The Quality issue's ablation table: each row adds one change to the one above, evaluated on
R2R val seen (all 1,021 episodes and the paper's five scans). Nothing here is tuned on val
seen: the hand weights are configs/hand-weighted.yaml's, chosen on train by
bench/tune_combined.py; the fitted ones configs/local.yaml's, fitted on train by
`travel fit-ranking` (the row without the action terms by `travel fit-ranking --config
configs/hand-weighted.yaml --fixed turns,turns_extra,last_turn,climbs,climbs_extra,last_seen`).

    python3 bench/ablation.py --travel build/bin/travel --data ../shared/data [--perception]

--perception: instead, what each source of perception brings to configs/local.yaml: captions
and object labels, each alone, and without the goal-room term (which reads captions). The 2-D
object boxes are not read by the method (the stop probes that tried them found no gain), so
"with boxes" is the same as without.
"""
import argparse
import copy
import json
import os
import subprocess
import tempfile

from tune_combined import to_yaml

FIVE = "8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF"
# configs/paper.yaml's method (the built-in defaults are configs/local.yaml's, so it says all).
PAPER = {"method": {"hypotheses": "top_k", "routes": "steps", "ranking": "alignment", "top_k": 3},
         "backends": {"landmarks": {"kind": "embedded"}, "retrieval": {"kind": "embedded", "support_weight": 0.5},
                      "grounding": {"kind": "embedded", "threshold": 0.6, "graded": False}}}
ACTIONS = {"turns": 0.0, "turns_extra": 0.0, "last_turn": 0.0, "climbs": 0.0, "climbs_extra": 0.0, "last_seen": 0.0}
ZERO = dict({"goal": 0.0, "alignment": 0.0, "length_prior": 0.0, "direction": 0.0, "floor": 0.0, "penultimate": 0.0,
             "goal_room": 0.0, "per_hop": 0.0}, **ACTIONS)
TUNED = dict({"goal": 1.0, "alignment": 2.0, "length_prior": 0.15, "direction": 0.3, "floor": 0.5, "penultimate": 0.25,
              "goal_room": 1.0, "per_hop": 0.1}, **ACTIONS)
FITTED_NO_ACTIONS = dict({"goal": 2.228, "alignment": 5.255, "length_prior": 0.257, "direction": 0.921, "floor": 2.104,
                          "penultimate": 0.875, "per_hop": 0.063, "goal_room": 1.0}, **ACTIONS)
FITTED = {"goal": 2.080, "alignment": 4.609, "length_prior": 0.254, "direction": 0.576, "floor": 0.985,
          "penultimate": 0.841, "per_hop": 0.043, "turns": 0.802, "turns_extra": 0.304, "last_turn": 0.344,
          "climbs": 1.930, "climbs_extra": 0.670, "last_seen": 0.380, "goal_room": 1.0}


def combined(weights, routes="metres"):
    return {"method": {"hypotheses": "all_nodes", "routes": routes, "ranking": "combined", "max_hops": 7,
                       "weights": weights},
            "backends": {"landmarks": {"kind": "embedded"},
                         "retrieval": {"kind": "embedded", "support_weight": 1.0},
                         "grounding": {"kind": "embedded", "graded": True, "graded_floor": 0.6}}}


def rows():
    yield "paper procedure (top-3 goals, binary grounding, Pano2Land)", PAPER
    paper_graded = copy.deepcopy(PAPER)
    paper_graded["backends"]["grounding"] = {"kind": "embedded", "graded": True, "graded_floor": 0.6}
    yield "+ graded grounding", paper_graded
    weights = dict(ZERO, goal=1.0)
    yield "all-node hypotheses (BFS paths), ranked by goal retrieval alone", combined(dict(weights), "steps")
    for key, label in [("length_prior", "+ length prior P(hops given words), fitted on train"),
                       ("alignment", "+ landmark coverage along the path"),
                       ("floor", "+ floor change agrees with up/down stairs"),
                       ("direction", "+ first turn agrees with left/right/around"),
                       ("penultimate", "+ second-to-last landmark at the goal"),
                       ("goal_room", "+ the goal in the room the instruction ends in"),
                       ("per_hop", "+ a cost per step of the path")]:
        weights[key] = TUNED[key]
        yield label, combined(dict(weights), "steps")
    yield "+ paths shortest in metres, as R2R's (= configs/hand-weighted.yaml)", combined(dict(weights))
    yield "the same weights fitted on train (travel fit-ranking, no action terms)", combined(dict(FITTED_NO_ACTIONS))
    yield "+ the instruction's turns and climbs along the path, all fitted (= configs/local.yaml)", combined(dict(FITTED))


def perception_rows():
    def local(goal_room=1.0, captions=True, objects=True):
        config = combined(dict(FITTED, goal_room=goal_room))
        config["backends"]["retrieval"].update({"use_captions": captions, "use_objects": objects})
        return config
    yield "captions and object labels (= configs/local.yaml)", local()
    yield "captions and object labels, no goal-room term", local(goal_room=0.0)
    yield "captions only", local(objects=False)
    yield "object labels only (no goal-room term: it reads captions)", local(goal_room=0.0, captions=False)


def run(travel, data, config, scans, workdir):
    path = os.path.join(workdir, "c.yaml")
    with open(path, "w") as f:
        f.write("\n".join(to_yaml(config)) + "\n")
    out = os.path.join(workdir, "out")
    cmd = [travel, "run", "--config", path, "--data", data, "--split", "val_seen", "--out", out]
    if scans:
        cmd += ["--scans", scans]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["overall"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--travel", default="build/bin/travel")
    parser.add_argument("--data", default="../shared/data")
    parser.add_argument("--perception", action="store_true", help="the perception sources' table instead")
    args = parser.parse_args()
    print("| change | five scans: hyp. acc. | five scans: accuracy | five scans: nDTW | val seen SR | val seen SPL "
          "| val seen nDTW | val seen accuracy |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as workdir:
        for label, config in (perception_rows() if args.perception else rows()):
            five = run(args.travel, args.data, config, FIVE, workdir)
            full = run(args.travel, args.data, config, None, workdir)
            print(f"| {label} | {100*five['hypothesis_accuracy']:.1f} | {100*five['accuracy']:.1f} ± {100*five['accuracy_std']:.1f} "
                  f"| {100*five['ndtw']:.1f} | {100*full['sr']:.1f} | {100*full['spl']:.1f} | {100*full['ndtw']:.1f} "
                  f"| {100*full['accuracy']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
