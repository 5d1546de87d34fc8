#!/usr/bin/env python3
"""Checks a REVERIE predictions file as REVERIE's own evaluation (tasks/REVERIE/eval_release.py of
github.com/YuankaiQi/REVERIE) reads it, and scores it the same way.

What that script needs of a file, each checked here with the entry named:
- a JSON list of objects {"instr_id": str, "trajectory": [[viewpoint, heading, elevation], ...],
  "predObjId": int};
- every instruction id of the split, `<id>_<k>` (`<path_id>_<objId>_<k>`), present (it asserts
  none is missing); this check also refuses an id given twice or one not of the split, which
  that script would silently skip;
- each trajectory starting at its episode's start (it asserts so), every viewpoint one of the
  scan's navigation graph and reachable from the start (else its distance table has no entry).

Then it scores as that script does: success when the target is among the final viewpoint's
objects with a non-empty views list, OSR at any viewpoint of the trajectory, SPL = success x
shortest / max(shortest, length) (length: the sum of shortest distances between consecutive
viewpoints, shortest: start to the reference's last viewpoint), RGS when predObjId is the
target, RGSPL = RGS x the same ratio. With --run OUT_DIR (a `travel run --task reverie` output)
each episode's scores must equal its first repeat's metrics in OUT_DIR/episodes.jsonl.

    python3 tools/verify_metrics/check_reverie_submission.py PREDICTIONS DATA_ROOT --split val_seen [--run OUT_DIR]

Prints the scores; exits 1 on any problem, naming it.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from verify_metrics import Distances, load_graph, visible_objects  # noqa: E402


def problems_and_scores(predictions, episodes, data_root):
    problems, scores = [], {}
    if not isinstance(predictions, list):
        return ["the file is not a JSON list"], scores
    expected = {}
    for entry in episodes:
        for k in range(len(entry["instructions"])):
            expected[f"{entry['id']}_{k}"] = entry
    graphs, visible, seen_ids = {}, {}, set()
    for i, item in enumerate(predictions):
        where = f"entry {i}"
        if not isinstance(item, dict):
            problems.append(f"{where}: not an object")
            continue
        instr_id = item.get("instr_id")
        if not isinstance(instr_id, str):
            problems.append(f"{where}: no string 'instr_id'")
            continue
        where += f" ({instr_id})"
        if instr_id in seen_ids:
            problems.append(f"{where}: given twice")
            continue
        seen_ids.add(instr_id)
        if instr_id not in expected:
            problems.append(f"{where}: not an instruction id of the split")
            continue
        pred = item.get("predObjId")
        if isinstance(pred, bool) or not isinstance(pred, int):
            problems.append(f"{where}: 'predObjId' is not an integer")
            continue
        trajectory = item.get("trajectory")
        if not isinstance(trajectory, list) or not trajectory or not all(
                isinstance(s, list) and len(s) == 3 and isinstance(s[0], str) and
                all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in s[1:]) for s in trajectory):
            problems.append(f"{where}: 'trajectory' is not a non-empty list of [viewpoint, heading, elevation]")
            continue
        gt = expected[instr_id]
        scan = gt["scan"]
        if scan not in graphs:
            graphs[scan] = Distances(*load_graph(data_root, scan))
            visible[scan] = visible_objects(data_root, scan)
        d = graphs[scan]
        path = [s[0] for s in trajectory]
        if path[0] != gt["path"][0]:
            problems.append(f"{where}: starts at {path[0]}, not at the episode's start {gt['path'][0]}")
            continue
        unreachable = [vp for vp in path if d(path[0], vp) == float("inf")]
        if unreachable:
            problems.append(f"{where}: viewpoint {unreachable[0]} is not reachable from the start in scan {scan}")
            continue
        target = gt["objId"]
        seen = lambda vp: target in visible[scan].get(vp, set())
        length = sum(d(path[k - 1], path[k]) for k in range(1, len(path)))
        shortest = d(gt["path"][0], gt["path"][-1])
        ratio = shortest / max(shortest, length) if max(shortest, length) > 0 else 1.0
        success = seen(path[-1])
        scores[instr_id] = {"sr": success, "osr": any(seen(vp) for vp in path), "spl": ratio if success else 0.0,
                            "rgs": pred == target, "rgspl": ratio if pred == target else 0.0, "tl": length}
    missing = sorted(set(expected) - seen_ids)
    if missing:
        problems.append(f"{len(missing)} of {len(expected)} instruction ids missing, e.g. {missing[0]}")
    return problems, scores


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("predictions")
    parser.add_argument("data_root")
    parser.add_argument("--split", default="val_seen")
    parser.add_argument("--run", help="a travel run's output folder whose first-repeat metrics must match")
    args = parser.parse_args()
    with open(os.path.join(args.data_root, "reverie", f"REVERIE_{args.split}.json")) as f:
        episodes = json.load(f)
    try:
        with open(args.predictions) as f:
            predictions = json.load(f)
    except json.JSONDecodeError as e:
        print(f"{args.predictions}: not JSON: {e}")
        return 1
    problems, scores = problems_and_scores(predictions, episodes, args.data_root)
    if args.run:
        with open(os.path.join(args.run, "episodes.jsonl")) as f:
            records = {r["id"]: r for r in map(json.loads, f)}
        for instr_id, mine in sorted(scores.items()):
            record = records.get(instr_id)
            if record is None or record.get("metrics") is None:
                problems.append(f"{instr_id}: no metrics in {args.run}/episodes.jsonl")
                continue
            for key, value in mine.items():
                if abs(float(record["metrics"][key]) - float(value)) > 1e-9:
                    problems.append(f"{instr_id}: {key} {float(value)} here, {record['metrics'][key]} in the run")
    n = max(1, len(scores))
    print(f"{args.predictions}: {len(scores)} episodes scored: " +
          ", ".join(f"{k.upper()} {100 * sum(float(s[k]) for s in scores.values()) / n:.2f}"
                    for k in ("sr", "osr", "spl", "rgs", "rgspl")))
    for p in problems[:20]:
        print(p)
    if len(problems) > 20:
        print(f"... {len(problems) - 20} more")
    print("as REVERIE's eval_release.py would read it" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
