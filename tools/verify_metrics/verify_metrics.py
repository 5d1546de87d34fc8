#!/usr/bin/env python3
"""Recomputes every episode's metrics from `chosen` and `reference` in episodes.jsonl, with an
implementation of its own (Dijkstra over the connectivity JSON, the R2R / r4r definitions),
and the overall means of summary.json; exits 1 on any disagreement.

    python3 tools/verify_metrics/verify_metrics.py OUT_DIR DATA_ROOT
"""
import heapq
import json
import math
import os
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
    return {"ndtw": ndtw, "sdtw": ndtw if sr else 0.0, "ne": ne, "sr": sr, "spl": spl, "tl": tl, "cls": cls, "osr": osr}


def main(out_dir, data_root):
    graphs, problems, sums, count = {}, [], {}, 0
    with open(os.path.join(out_dir, "episodes.jsonl")) as f:
        episodes = [json.loads(line) for line in f]
    for e in episodes:
        # A failed episode is scored as the agent that never moved (its path: the start alone),
        # unless its scan or path could not be read (then it has no metrics and is not scored).
        if e["error"] is not None and e["metrics"] is None:
            continue
        if e["scan"] not in graphs:
            graphs[e["scan"]] = Distances(*load_graph(data_root, e["scan"]))
        path = e["chosen"] if e["error"] is None else e["reference"][:1]
        mine = metrics(graphs[e["scan"]], path, e["reference"])
        for key, value in mine.items():
            theirs = e["metrics"][key]
            if abs(float(theirs) - float(value)) > 1e-9:
                problems.append(f"{e['id']}: {key} is {theirs} in episodes.jsonl, recomputed {value}")
        for k, per_repeat in enumerate(e["metrics_per_repeat"]):
            for key in ("ndtw", "sr", "spl", "ne"):
                sums.setdefault(key, 0.0)
                sums[key] += float(per_repeat[key])
        count += len(e["metrics_per_repeat"])
    with open(os.path.join(out_dir, "summary.json")) as f:
        overall = json.load(f)["overall"]
    for key, total in sums.items():
        if count and abs(total / count - overall[key]) > 1e-9:
            problems.append(f"summary.json overall.{key} is {overall[key]}, recomputed {total / count}")
    for p in problems[:20]:
        print(p)
    print(f"verified {len(episodes)} episodes: {len(problems)} disagreements")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
