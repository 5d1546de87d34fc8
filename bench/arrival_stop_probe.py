#!/usr/bin/env python3
"""Probe for issue 21 ("exact stops"): would moving a run's chosen goal g to one of its graph
neighbours, using REVERIE's 2-D object boxes *and the direction of arrival*, put it on the
reference's exact goal more often than it takes it off? Offline, on a run's episodes.jsonl; use
the R2R TRAIN split only (never tune on val):

    build/bin/travel run --split train --data ../shared/data --out out/train-local
    python3 bench/arrival_stop_probe.py out/train-local ../shared/data [--stem]

Fields used from each episodes.jsonl record: scan, chosen (the chosen path, a viewpoint list; it
equals hypotheses[chosen_per_repeat[0]], the first repeat's choice), reference, heading (the
start heading, radians), landmarks (the last one is matched), instruction, error.

Heading convention (checked against the connectivity poses by triangulating REVERIE objects seen
from several viewpoints): the simulator's heading h is clockwise from +y, direction
(sin h, cos h); an object view's heading_step k is heading 30*k degrees, its row 12*row (0 down,
1 level, 2 up). bearing(a->b) = atan2(bx - ax, by - ay).

An object matches the last landmark when they share a word of 3+ letters (as in
bench/stop_refinement_probe.py; --stem also drops a plural 's'). Arrival-aware nearness of a
candidate c arrived at with heading a: sqrt(largest box area / 640x480) over matching objects'
LEVEL views (row 1) whose view heading is within +-W degrees of a.

Candidates = g plus its graph neighbours. Arrival headings: at g, bearing(pred->g) (pred = the
chosen path's second-last node; the start heading for a one-node path); at a neighbour n either
"via g" bearing(g->n), or "via pred" bearing(pred->n) (for n == pred: the arrival at pred on the
chosen path). Decision: move to the best candidate when its nearness exceeds g's by more than the
margin. Per margin: moves, gain (moved onto the exact goal), loss (moved off it), net.

Variants:
  a   arrival-aware nearness, W = 45 or 60, via g or via pred (also: only when g has no match)
  b   a, only for instructions whose last sentence has a stop phrase naming the last landmark
  c   overshoot/undershoot: only when g has no matching object in any view; forward = the
      neighbours not on the chosen path within 45 deg of the arrival heading at g, scored via g;
      back = pred, scored by its largest matching box in any view; forward, back or both.
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "verify_metrics"))
from verify_metrics import load_graph  # noqa: E402  (the independent check's graph reader)

MARGINS = (0.0, 0.1, 0.2, 0.3)
AREA = 640 * 480
PREPOSITIONS = r"(next to|by|in front of|at|near|beside)"
STOP = re.compile(r"\b(stop|wait|stand)\w*\b(.*?)\b" + PREPOSITIONS + r"\b(.*)$")


def bearing(a, b):
    return math.degrees(math.atan2(b[0] - a[0], b[1] - a[1])) % 360.0


def angle_diff(x, y):
    return abs((x - y + 180.0) % 360.0 - 180.0)


def make_words(stem):
    def words(text):
        out = set()
        for w in re.split(r"[^a-z]+", text.lower()):
            if len(w) > 2:
                if stem and len(w) > 3 and w.endswith("s") and not w.endswith("ss"):
                    w = w[:-1]
                out.add(w)
        return out
    return words


class Scan:
    def __init__(self, data, scan):
        self.pos, adjacent = load_graph(data, scan)
        self.adj = {k: set(v) for k, v in adjacent.items()}
        self.objects = json.load(open(f"{data}/observations/objects/{scan}.json"))


def matching_views(objects, wanted, words):
    """[(view index, box area fraction)] of the objects matching the landmark's words."""
    out = []
    for o in objects:
        if wanted & words(o["name"]):
            out += [(v, b[2] * b[3] / AREA) for v, b in zip(o.get("views", []), o.get("boxes", []))]
    return out


def near_window(views, heading, window):
    best = 0.0
    for v, area in views:
        if v // 12 == 1 and angle_diff((v % 12) * 30.0, heading) <= window:
            best = max(best, area)
    return math.sqrt(best)


def near_any(views):
    return math.sqrt(max((a for _, a in views), default=0.0))


def has_stop_phrase(instruction, landmark, words):
    sentences = [s for s in re.split(r"[.!?;]", instruction.lower()) if s.strip()]
    if not sentences:
        return False
    last = sentences[-1]
    clauses = [c for c in last.split(",") if c.strip()]
    for text in (last, clauses[-1] if clauses else last):
        m = STOP.search(text)
        if m and words(landmark) & words(m.group(4)):
            return True
    return False


class Table:
    def __init__(self, title):
        self.title, self.rows = title, []

    def add(self, label, decisions):
        """decisions: [(goal, ref, {margin: target or None})] over the considered episodes."""
        exact = sum(g == r for g, r, _ in decisions)
        for m in MARGINS:
            moves = gain = loss = 0
            for g, r, by_margin in decisions:
                t = by_margin[m]
                if t is None or t == g:
                    continue
                moves += 1
                gain += t == r
                loss += g == r
            self.rows.append((label, len(decisions), exact, m, moves, gain, loss))

    def print(self):
        print(f"\n== {self.title}")
        print(f"{'setting':36} {'episodes':>8} {'exact':>6} {'margin':>6} {'moves':>6} {'gain':>5} {'loss':>5} {'net':>5}")
        for label, n, exact, m, moves, gain, loss in self.rows:
            print(f"{label:36} {n:8} {exact:6} {m:6.1f} {moves:6} {gain:5} {loss:5} {gain - loss:+5}")


def argmax_move(near, goal, margin):
    best = max(near, key=lambda c: (near[c], c == goal, c))
    return best if near[best] > near[goal] + margin else goal


def main(run, data, stem):
    words = make_words(stem)
    scans, eps = {}, []
    total = skipped = 0
    for line in open(f"{run}/episodes.jsonl"):
        e = json.loads(line)
        total += 1
        if e["error"] or not e["landmarks"] or not e["chosen"]:
            skipped += 1
            continue
        if e["scan"] not in scans:
            scans[e["scan"]] = Scan(data, e["scan"])
        eps.append(e)
    print(f"{total} episodes in {run}; {skipped} skipped (error or no landmarks); {len(eps)} considered;"
          f" word matching {'with' if stem else 'without'} plural stemming")

    prepared = []
    upper = {"g": 0, "neighbour": 0, "forward": 0, "pred": 0}
    for e in eps:
        s = scans[e["scan"]]
        path, ref = e["chosen"], e["reference"][-1]
        g = path[-1]
        pred = path[-2] if len(path) > 1 else None
        h_start = math.degrees(e["heading"]) % 360.0
        h_g = bearing(s.pos[pred], s.pos[g]) if pred else h_start
        if len(path) > 2:
            h_pred = bearing(s.pos[path[-3]], s.pos[pred])
        else:
            h_pred = h_start
        wanted = words(e["landmarks"][-1])
        nbrs = sorted(s.adj[g])
        views = {c: matching_views(s.objects.get(c, []), wanted, words) for c in [g] + nbrs}
        on_path = set(path)
        forward = [n for n in nbrs if n not in on_path and angle_diff(bearing(s.pos[g], s.pos[n]), h_g) <= 45.0]
        upper["g"] += g == ref
        upper["neighbour"] += ref in s.adj[g]
        upper["forward"] += ref in forward
        upper["pred"] += pred is not None and ref == pred
        prepared.append(dict(e=e, s=s, g=g, ref=ref, pred=pred, h_g=h_g, h_pred=h_pred, nbrs=nbrs,
                             views=views, forward=forward,
                             stop=has_stop_phrase(e["instruction"], e["landmarks"][-1], words)))
    n = len(prepared)
    print("\n== upper bound: where the reference goal is")
    print(f"  at g (exact now)                     {upper['g']:6} ({upper['g'] / n:.1%})")
    print(f"  a graph neighbour of g               {upper['neighbour']:6} ({upper['neighbour'] / n:.1%})")
    cand = upper["g"] + upper["neighbour"]
    print(f"  among the candidates (g + neighbours) {cand:5} ({cand / n:.1%})")
    print(f"  a forward continuation neighbour     {upper['forward']:6} ({upper['forward'] / n:.1%})")
    print(f"  the chosen path's predecessor of g   {upper['pred']:6} ({upper['pred'] / n:.1%})")
    nm = sum(1 for p in prepared if p["views"][p["g"]])
    print(f"  g has a matching object (any view)   {nm:6} ({nm / n:.1%})")
    rn = sum(1 for p in prepared if p["ref"] in p["s"].adj[p["g"]] and p["views"][p["ref"]])
    print(f"  ref is a neighbour with a match      {rn:6} ({rn / n:.1%})")
    print(f"  stop phrase naming the last landmark {sum(p['stop'] for p in prepared):6}")

    def arrival(p, c, mode):
        s = p["s"]
        if c == p["g"]:
            return p["h_g"]
        if mode == "via g" or p["pred"] is None:
            return bearing(s.pos[p["g"]], s.pos[c])
        if c == p["pred"]:
            return p["h_pred"]
        return bearing(s.pos[p["pred"]], s.pos[c])

    def variant_a(subset, window, mode, unmatched_only):
        out = []
        for p in subset:
            if unmatched_only and p["views"][p["g"]]:
                continue
            near = {c: near_window(p["views"][c], arrival(p, c, mode), window) for c in [p["g"]] + p["nbrs"]}
            out.append((p["g"], p["ref"], {m: argmax_move(near, p["g"], m) for m in MARGINS}))
        return out

    for title, subset in (("a: arrival-aware nearness, all episodes", prepared),
                          ("b: a, only instructions with a stop phrase naming the last landmark",
                           [p for p in prepared if p["stop"]])):
        t = Table(title)
        for window in (45, 60):
            for mode in ("via g", "via pred"):
                for unmatched in (False, True):
                    label = f"W={window} {mode}{' g-unmatched' if unmatched else ''}"
                    t.add(label, variant_a(subset, window, mode, unmatched))
        t.print()

    t = Table("c: overshoot/undershoot (only when g has no matching object in any view)")
    for window, which in ((45, "forward"), (60, "forward"), (None, "back"), (45, "both"), (60, "both")):
        decisions = []
        for p in prepared:
            if p["views"][p["g"]]:
                continue
            near = {p["g"]: 0.0}
            if which in ("forward", "both"):
                for f in p["forward"]:
                    near[f] = near_window(p["views"][f], arrival(p, f, "via g"), window)
            if which in ("back", "both") and p["pred"] is not None:
                near[p["pred"]] = near_any(p["views"][p["pred"]])
            decisions.append((p["g"], p["ref"], {m: argmax_move(near, p["g"], m) for m in MARGINS}))
        t.add(f"W={window} {which}" if window else "back (pred, any view)", decisions)
    t.print()


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], "--stem" in sys.argv[1:])
