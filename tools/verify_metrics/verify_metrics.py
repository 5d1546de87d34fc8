#!/usr/bin/env python3
"""Recomputes everything a run reports, with an implementation of its own (Dijkstra over the
connectivity JSON, the R2R / r4r definitions), sharing no code with the binary: every repeat's
metrics of every episode from its hypotheses and `chosen_per_repeat`, `hypothesis_close`,
whether the reference is on the planning map, and summary.json's `overall`,
`overall_completed` and every `per_scan` entry (nDTW and accuracy as the mean and population
std over repeats, hypothesis accuracy, SR, SPL, NE, OSR, SDTW, CLS, TL, unreachable on map),
and `retrieval_precision_at_10` from each episode's `retrieved_last` and DATA_ROOT's objects;
a REVERIE episode (`task` "reverie") as REVERIE's eval_release.py scores it: success when its
`target_object` is among the final viewpoint's objects with views, OSR at any viewpoint, SPL by
that success, SDTW = success x nDTW, RGS when `pointed_object` is the target and RGSPL; exits 1
on any disagreement.

    python3 tools/verify_metrics/verify_metrics.py OUT_DIR DATA_ROOT
"""
import heapq
import json
import math
import os
import re
import sys

THRESHOLD = 3.0


def load_graph(data_root, scan):
    with open(os.path.join(data_root, "mp3d", "connectivity", f"{scan}_connectivity.json")) as f:
        entries = json.load(f)
    pos = {e["image_id"]: (e["pose"][3], e["pose"][7], e["pose"][11]) for e in entries if e["included"]}
    adj = {vp: [] for vp in pos}
    for i, e in enumerate(entries):
        if not e["included"]:
            continue
        for j, ok in enumerate(e["unobstructed"]):
            o = entries[j]
            if ok and o["included"] and j != i:
                adj[e["image_id"]].append(o["image_id"])
    return pos, adj


class Distances:
    def __init__(self, pos, adj):
        self.pos, self.adj, self.rows = pos, adj, {}

    def __call__(self, a, b):
        if a not in self.rows:
            dist, queue = {a: 0.0}, [(0.0, a)]
            while queue:
                d, u = heapq.heappop(queue)
                if d > dist[u]:
                    continue
                for v in self.adj[u]:
                    nd = d + math.dist(self.pos[u], self.pos[v])
                    if nd < dist.get(v, math.inf):
                        dist[v] = nd
                        heapq.heappush(queue, (nd, v))
            self.rows[a] = dist
        return self.rows[a].get(b, math.inf)


def metrics(d, pred, ref):
    n, m = len(pred), len(ref)
    table = [[math.inf] * (m + 1) for _ in range(n + 1)]
    table[0][0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            table[i][j] = d(pred[i - 1], ref[j - 1]) + min(table[i - 1][j], table[i][j - 1], table[i - 1][j - 1])
    ndtw = math.exp(-table[n][m] / (m * THRESHOLD))
    ne = d(pred[-1], ref[-1])
    sr = ne < THRESHOLD
    length = lambda p: sum(d(p[k - 1], p[k]) for k in range(1, len(p)))
    tl = length(pred)
    shortest = d(ref[0], ref[-1])
    spl = (shortest / max(shortest, tl) if max(shortest, tl) > 0 else 1.0) if sr else 0.0
    coverage = sum(math.exp(-min(d(r, p) for p in pred) / THRESHOLD) for r in ref) / m
    expected = coverage * length(ref)
    denominator = expected + abs(expected - tl)
    cls = coverage * expected / denominator if denominator > 0 else 0.0
    osr = any(d(p, ref[-1]) < THRESHOLD for p in pred)
    return {"ndtw": ndtw, "sdtw": ndtw if sr else 0.0, "ne": ne, "sr": sr, "spl": spl, "tl": tl, "cls": cls, "osr": osr,
            "exact_goal": pred[-1] == ref[-1]}


def reverie_metrics(d, pred, ref, visible, target, pointed):
    """REVERIE's scoring (eval_release.py): success by the target's visibility, not distance."""
    out = metrics(d, pred, ref)
    seen = lambda vp: target in visible.get(vp, set())
    shortest, tl = d(ref[0], ref[-1]), out["tl"]
    ratio = shortest / max(shortest, tl) if max(shortest, tl) > 0 else 1.0
    out["sr"] = seen(pred[-1])
    out["osr"] = any(seen(p) for p in pred)
    out["spl"] = ratio if out["sr"] else 0.0
    out["sdtw"] = out["ndtw"] if out["sr"] else 0.0
    out["rgs"] = pointed is not None and pointed == target
    out["rgspl"] = ratio if out["rgs"] else 0.0
    return out


def visible_objects(data_root, scan):
    """Per viewpoint, the ids of the objects seen from it (a non-empty views list)."""
    with open(os.path.join(data_root, "observations", "objects", f"{scan}.json")) as f:
        return {vp: {o["id"] for o in objects if o.get("views")} for vp, objects in json.load(f).items()}


def train_map(data_root):
    """The paper's map: per scan, the viewpoints of its R2R train paths."""
    with open(os.path.join(data_root, "r2r", "R2R_train.json")) as f:
        paths = json.load(f)
    viewpoints = {}
    for p in paths:
        viewpoints.setdefault(p["scan"], set()).update(p["path"])
    return viewpoints


def mean(values):
    return sum(values) / len(values) if values else 0.0


def population_std(values):
    if len(values) < 2:
        return 0.0
    m = mean(values)
    return math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def group_summary(group, repeats, success_ndtw):
    """What summary.json says of a group of scored episodes, from the recomputed metrics."""
    if not group:
        return {"episodes": 0}
    n = len(group)
    ndtw_k = [mean([e["mine"][k]["ndtw"] for e in group]) for k in range(repeats)]
    accuracy_k = [mean([float(e["mine"][k]["ndtw"] > success_ndtw) for e in group]) for k in range(repeats)]
    out = {
        "episodes": n,
        "unreachable_on_map": sum(not e["on_map"] for e in group),
        "hypothesis_accuracy": mean([float(e["close"]) for e in group]),
        "ndtw": mean(ndtw_k), "ndtw_std": population_std(ndtw_k),
        "accuracy": mean(accuracy_k), "accuracy_std": population_std(accuracy_k),
    }
    keys = ["sr", "spl", "ne", "osr", "sdtw", "cls", "tl", "exact_goal"]
    if any("rgs" in e["mine"][0] for e in group):
        keys += ["rgs", "rgspl"]
    for key in keys:
        out[key] = mean([float(e["mine"][k].get(key, 0.0)) for e in group for k in range(repeats)])
    return out


def retrieval_precision(episodes, data_root, graphs, k=10):
    """The paper's Table 1: mean precision at k over distinct (scan, last landmark) pairs, a node
    relevant within 3 m of a goal of the pair's episodes, and separately where an annotated
    object's name has the landmark's last word among its words."""
    pairs = {}
    for e in episodes:
        if not e.get("landmarks") or not e.get("reference") or not e.get("retrieved_last"):
            continue
        goals, _ = pairs.setdefault((e["scan"], e["landmarks"][-1]), (set(), e["retrieved_last"]))
        goals.add(e["reference"][-1])
    near = named = 0.0
    objects = {}
    for (scan, landmark), (goals, top) in pairs.items():
        if scan not in graphs:
            graphs[scan] = Distances(*load_graph(data_root, scan))
        if scan not in objects:
            path = os.path.join(data_root, "observations", "objects", f"{scan}.json")
            objects[scan] = json.load(open(path)) if os.path.exists(path) else {}
        head = landmark.split()[-1].lower()
        words = lambda name: set(re.sub(r"[#_-]", " ", name.lower()).split())
        near += sum(any(graphs[scan](n, g) < THRESHOLD for g in goals) for n in top) / k
        named += sum(any(head in words(o["name"]) for o in objects[scan].get(n, [])) for n in top) / k
    n = len(pairs)
    return {"pairs": n, "near_goal": near / n if n else 0.0, "by_name": named / n if n else 0.0}


def compare_group(name, theirs, mine, problems):
    for key, value in mine.items():
        if key not in theirs:
            problems.append(f"summary.json {name} has no {key}")
        elif abs(float(theirs[key]) - float(value)) > 1e-9:
            problems.append(f"summary.json {name}.{key} is {theirs[key]}, recomputed {value}")


def main(out_dir, data_root):
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    options = summary.get("options", {})
    repeats = int(summary.get("repeats", 1))
    success_ndtw = float(options.get("method.success_ndtw", 0.87))
    on_map = train_map(data_root) if summary.get("map") == "train_trajectories" else None
    graphs, problems, scored, visible = {}, [], [], {}
    with open(os.path.join(out_dir, "episodes.jsonl")) as f:
        episodes = [json.loads(line) for line in f]
    for e in episodes:
        # A failed episode is scored as the agent that never moved (its path: the start alone),
        # unless its scan or path could not be read (then it has no metrics and is not scored).
        if e["error"] is not None and e["metrics"] is None:
            continue
        if e.get("reference") is None:  # no reference: navigated, never scored
            if e.get("metrics") is not None:
                problems.append(f"{e['id']}: has metrics but no reference")
            continue
        if e["scan"] not in graphs:
            graphs[e["scan"]] = Distances(*load_graph(data_root, e["scan"]))
        d, ref = graphs[e["scan"]], e["reference"]
        hypotheses = e.get("hypotheses") or []
        chosen = e.get("chosen_per_repeat") or []
        if len(e["metrics_per_repeat"]) != repeats:
            problems.append(f"{e['id']}: {len(e['metrics_per_repeat'])} repeats' metrics, the run has {repeats}")
            continue
        mine = []
        reverie = e.get("task") == "reverie"
        if reverie and e["scan"] not in visible:
            visible[e["scan"]] = visible_objects(data_root, e["scan"])
        for k in range(repeats):
            if e["error"] is None and k < len(chosen) and chosen[k] >= 0:
                path = hypotheses[chosen[k]]
            else:
                path = ref[:1]
            if reverie:
                pointed = e.get("pointed_object") if e["error"] is None else None
                mine.append(reverie_metrics(d, path, ref, visible[e["scan"]], e["target_object"], pointed))
            else:
                mine.append(metrics(d, path, ref))
            for key, value in mine[k].items():
                theirs = e["metrics_per_repeat"][k][key]
                if abs(float(theirs) - float(value)) > 1e-9:
                    problems.append(f"{e['id']}: repeat {k} {key} is {theirs} in episodes.jsonl, recomputed {value}")
        for key, value in mine[0].items():
            if abs(float(e["metrics"][key]) - float(value)) > 1e-9:
                problems.append(f"{e['id']}: {key} is {e['metrics'][key]} in episodes.jsonl, recomputed {value}")
        if e["error"] is None and e["chosen"] != (hypotheses[chosen[0]] if chosen and chosen[0] >= 0 else ref[:1]):
            problems.append(f"{e['id']}: chosen is not hypotheses[chosen_per_repeat[0]]")
        close = e["error"] is None and any(metrics(d, h, ref)["ndtw"] > success_ndtw for h in hypotheses)
        if bool(e.get("hypothesis_close")) != close:
            problems.append(f"{e['id']}: hypothesis_close is {e.get('hypothesis_close')}, recomputed {close}")
        reachable = all(v in on_map.get(e["scan"], set()) for v in ref) if on_map is not None else all(v in d.pos for v in ref)
        scored.append({"scan": e["scan"], "ok": e["error"] is None, "mine": mine, "close": close, "on_map": reachable})

    compare_group("overall", summary["overall"], group_summary(scored, repeats, success_ndtw), problems)
    if "overall_completed" in summary:
        completed = [e for e in scored if e["ok"]]
        compare_group("overall_completed", summary["overall_completed"], group_summary(completed, repeats, success_ndtw),
                      problems)
    scans = sorted({e["scan"] for e in scored})
    if sorted(summary.get("per_scan", {})) != scans:
        problems.append(f"summary.json per_scan has scans {sorted(summary.get('per_scan', {}))}, the episodes {scans}")
    for scan in scans:
        if scan in summary.get("per_scan", {}):
            compare_group(f"per_scan.{scan}", summary["per_scan"][scan],
                          group_summary([e for e in scored if e["scan"] == scan], repeats, success_ndtw), problems)
    if "retrieval_precision_at_10" in summary:
        compare_group("retrieval_precision_at_10", summary["retrieval_precision_at_10"],
                      retrieval_precision(episodes, data_root, graphs), problems)
    else:
        problems.append("summary.json has no retrieval_precision_at_10")
    if summary.get("episodes") != len(episodes) or summary.get("errors") != sum(e["error"] is not None for e in episodes):
        problems.append(f"summary.json counts {summary.get('episodes')} episodes and {summary.get('errors')} errors, "
                        f"episodes.jsonl {len(episodes)} and {sum(e['error'] is not None for e in episodes)}")
    for p in problems[:20]:
        print(p)
    print(f"verified {len(episodes)} episodes, {repeats} repeats each, {len(scans)} scans: {len(problems)} disagreements")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
