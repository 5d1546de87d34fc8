#!/usr/bin/env python3
"""Probe for issue 21 ("exact stops"), after the goal-room term: do rooms named EARLIER in the
instruction ("walk through the kitchen", "go past the dining room", "walk down the hall") help
when matched along a hypothesis's PATH (its nodes before the goal)? Offline, on a run's
episodes.jsonl written with keep_hypotheses 1000 by the current default (goal-room term in the
written scores); use the R2R TRAIN split only (never val):

    build/bin/travel run --config local-keepall.yaml --split train --data ../shared/data --out out/train-keepall
    python3 bench/path_room_probe.py out/train-keepall ../shared/data

(local-keepall.yaml: configs/local.yaml with method.keep_hypotheses: 1000; keep only changes what
is written: the chosen paths equal a keep-3 run's on all of train.) Room words, caption evidence,
the goal-room parse (loose: the method's goal_room()), the start-room parse, nDTW and the halves-by-
scan protocol are bench/room_transition_probe.py's (imported).

Per episode: the instruction's room mentions in order (ROOM_RE over the whole instruction), with
the goal room's kind removed and consecutive repeats merged = the PATH ROOMS (set S, sequence Q).
"nostart" also removes the start room (the room after exit/leave/out of). A node names kind k when
>= thr of its 24 captions name k (evidence "names") or name k or an object typical of it
("objects", what the method's room_counts() counts). A hypothesis's path nodes: "mid" = the nodes
strictly between the start and the goal; "+start" = the start too (a room named at the start is
then matched by every hypothesis: no bonus for re-entering it).
  (a) set     term = |{k in S : some path node names k}| / |S|
  (b) order   term = (longest subsequence of Q matched by path nodes in path order) / |Q|
  (c) penalty term = - (number of kinds the instruction never names, goal room included, that
              some mid node names); "new": not counting kinds the start node names; "nohall":
              hallway never counted; "anykind" (a control): every kind a mid node names counts.
  length      term = - (number of mid nodes): a control, the length prior retuned.
Re-ranking: argmax of scores[h] + w * term(h) (ties keep the method's choice, then the higher
score); w chosen on half A by SR net + exact net, reported on half B. Control for (a)/(b): S and Q
with every kind replaced by the next kind in ROOMS order; for (c): the "never named" set is the
complement of the rotated named set.

Result (train, 14,039 episodes, keep 1000, the default with goal_room 1.0; A 7,059 / B 6,980
episodes; ~9 minutes): 7,223 episodes (51 %) name a room besides the goal room's kind (5,996
without the start room; hallway 2,980, bedroom 1,944, bathroom 1,695, kitchen 981), 2,477 two or
more in sequence. The reference path's mid nodes name 0.89 of them, the chosen path's already
0.87 (a random written hypothesis's 0.71), so there is little left to recover. Best on B of each
family (w chosen on A): set objects >=3 nostart/mid w 0.5: SR +29 (+0.42 %), exact +5; order names
>=2 nostart/+start w 1.0: SR +16 (+0.23 %), exact +14; penalty names >=5 w 0.1: SR +42 (+0.60 %),
exact +27 (+0.39 %). The set/order controls (rotated kinds) lose (-0.9 % / -0.16 % SR), so those
signals are room-specific but small; the penalty's control gains nearly as much (+0.36 % SR,
+0.57 % exact on B), and so does penalizing every kind (anykind), and a plain penalty of 0.1 per
mid node (the "length" control) gains far more (B: SR +166, +2.38 %; exact +94, +1.35 %): the
penalty is a proxy for shorter paths. Verdict: no path-room variant belongs in the method; the
length weighting (length_prior, fitted and tuned before the goal-room term) is worth retuning.
"""
import json
import os
import sys
from collections import Counter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from room_transition_probe import (CLASSES, LazyNdtw, Scan, goal_room, room_mentions, start_room,  # noqa: E402
                                   rankable, tally)

WS = (0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0)
WS_PENALTY = (0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5)  # its term counts kinds (0, -1, -2, ...)
BIT = {c: 1 << i for i, c in enumerate(CLASSES)}
ROT = {c: CLASSES[(i + 1) % len(CLASSES)] for i, c in enumerate(CLASSES)}
HALL = BIT["hallway"]


def popcount(x):
    return bin(x).count("1")


def seq_of(kinds):
    out = []
    for k in kinds:
        if not out or out[-1] != k:
            out.append(k)
    return out


class Masks:
    """(evidence, thr, viewpoint) -> bitmask of the kinds the viewpoint's captions name."""

    def __init__(self, scan):
        self.scan, self.cache = scan, {}

    def __call__(self, kind, thr, vp):
        key = (kind, thr, vp)
        if key not in self.cache:
            ev = self.scan.evidence.get((kind, vp), {})
            self.cache[key] = sum(BIT[c] for c, n in ev.items() if n >= thr)
        return self.cache[key]


def lcs_matched(seq_bits, node_masks):
    """Longest subsequence of seq_bits matched, in order, by distinct nodes in order."""
    m = len(seq_bits)
    prev = [0] * (m + 1)
    for nm in node_masks:
        cur = [0] * (m + 1)
        for i in range(1, m + 1):
            cur[i] = max(prev[i], cur[i - 1], prev[i - 1] + (1 if nm & seq_bits[i - 1] else 0))
        prev = cur
    return prev[m]


def frontier(scores, term, chosen):
    """The hypotheses that can win score + w * term for some w > 0: [(term, score, is_chosen, h)]."""
    best = {}
    for h, (s, t) in enumerate(zip(scores, term)):
        k = (s, h == chosen, -h)
        if t not in best or k > best[t][0]:
            best[t] = (k, h)
    out, top = [], -float("inf")
    for t in sorted(best, reverse=True):
        (s, is_c, _), h = best[t]
        if s > top:
            out.append((t, s, is_c, h))
            top = max(top, s)
    return out


def evaluate(eps, variant, w):
    return tally((p, max(p["front"][variant], key=lambda x: (x[1] + w * x[0], x[2], x[1], -x[3]))[3])
                 for p in eps if p["front"].get(variant))


def terms(p, pre, variant):
    """term per hypothesis for variant, or None when it is the same for all. pre[(ev, thr)] =
    (start node's mask, [mid node masks per hypothesis], [their OR per hypothesis])."""
    fam, ev, thr, opt, control = variant
    start, mids, ors = pre[(ev, thr)]
    if fam in ("set", "order"):
        rooms = p["seq_nostart" if "nostart" in opt else "seq_all"]
        if control:
            rooms = seq_of([ROT[k] for k in rooms])
        if not rooms:
            return None
        if fam == "order" and len(rooms) < 2:
            return None  # the same as "set"
        with_start = "+start" in opt
        bits = [BIT[k] for k in rooms]
        smask = sum(set(bits))
        if fam == "set":
            size = popcount(smask)
            return [popcount((m | start if with_start else m) & smask) / size for m in ors]
        out = []
        for nm in mids:
            nodes = ([start] if with_start else []) + nm
            comp = []
            for x in nodes:
                x &= smask
                if x and (not comp or comp[-1] != x):
                    comp.append(x)
            out.append(lcs_matched(bits, comp) / len(bits) if comp else 0.0)
        return out
    if fam == "length":
        return [-float(len(nm)) for nm in mids]
    named = 0 if opt == "anykind" else p["named_rot" if control else "named"]
    drop = named | (start if "new" in opt else 0) | (HALL if "nohall" in opt else 0)
    return [-float(popcount(m & ~drop)) for m in ors]


VARIANTS = ([(fam, ev, thr, opt, False) for fam in ("set", "order") for ev in ("names", "objects")
             for thr in (1, 2, 3) for opt in ("all/mid", "all/+start", "nostart/mid", "nostart/+start")]
            + [("penalty", ev, thr, opt, False) for ev in ("names", "objects") for thr in (2, 3, 5)
               for opt in ("all", "new", "nohall", "new+nohall", "anykind")]
            + [("length", "objects", 2, "mid", False)])


def main(run, data):
    scans, eps = {}, []
    counts = Counter()
    mismatched = 0
    for e in rankable(run, counts):
        if e["scan"] not in scans:
            scans[e["scan"]] = (Scan(data, e["scan"]),)
            scans[e["scan"]] += (Masks(scans[e["scan"]][0]),)
        s, masks = scans[e["scan"]]
        ref, hyps = e["reference"], e["hypotheses"]
        goals = [h[-1] for h in hyps]
        ne = [s.dist(g, ref[-1]) for g in goals]
        p = dict(scan=e["scan"], scores=e["scores"], chosen=e["chosen_per_repeat"][0], goal=goals,
                 sr=[x < 3.0 for x in ne], exact=[g == ref[-1] for g in goals], ndtw=LazyNdtw(s, hyps, ref))
        c, m = p["chosen"], e["metrics_per_repeat"][0]
        if abs(ne[c] - m["ne"]) > 1e-6 or p["exact"][c] != m["exact_goal"] or p["sr"][c] != m["sr"]:
            mismatched += 1
        text = e["instruction"].lower()
        kinds = [k for k, _, _ in room_mentions(text)]
        g, st = goal_room(e["instruction"], "loose"), start_room(e["instruction"])
        p["groom"], p["sroom"] = g, st
        p["seq_all"] = seq_of([k for k in kinds if k != g])
        p["seq_nostart"] = seq_of([k for k in kinds if k != g and k != st])
        p["named"] = sum({BIT[k] for k in kinds} | ({BIT[g]} if g else set()))
        p["named_rot"] = sum({BIT[ROT[k]] for k in kinds} | ({BIT[ROT[g]]} if g else set()))
        # signal: path rooms (all, objects, thr 2) matched by the reference / chosen path's mid nodes
        if p["seq_all"]:
            smask = sum({BIT[k] for k in p["seq_all"]})

            def hit(path):
                mm = 0
                for v in path[1:-1]:
                    mm |= masks("objects", 2, v)
                return popcount(mm & smask) / popcount(smask)
            p["sig"] = (hit(ref), hit(hyps[c]), sum(hit(h) for h in hyps) / len(hyps))
        pre = {}
        for ev, thr in {(v[1], v[2]) for v in VARIANTS}:
            mids = [[masks(ev, thr, v) for v in h[1:-1]] for h in hyps]
            ors = []
            for nm in mids:
                x = 0
                for y in nm:
                    x |= y
                ors.append(x)
            pre[(ev, thr)] = (masks(ev, thr, hyps[0][0]), mids, ors)
        p["front"] = {}
        for variant in VARIANTS + [v[:4] + (True,) for v in VARIANTS]:
            t = terms(p, pre, variant)
            if t is not None and len(set(t)) > 1:
                p["front"][variant] = frontier(p["scores"], t, c)
        eps.append(p)
    n = len(eps)
    print(f"{counts['total']} episodes in {run}; {counts['skipped']} skipped; {n} considered; chosen NE/SR/exact differ from"
          f" metrics_per_repeat[0] in {mismatched}")
    sr0 = sum(p["sr"][p["chosen"]] for p in eps)
    ex0 = sum(p["exact"][p["chosen"]] for p in eps)
    print(f"baseline: SR {sr0} ({sr0 / n:.2%}), exact goal {ex0} ({ex0 / n:.2%}),"
          f" nDTW {sum(p['ndtw'][p['chosen']] for p in eps) / n:.4f}")

    print("\n== path rooms named in the instruction (besides the goal room's kind)")
    for key in ("seq_all", "seq_nostart"):
        sub = [p for p in eps if p[key]]
        two = sum(len(p[key]) >= 2 for p in sub)
        cls = Counter(k for p in sub for k in set(p[key]))
        print(f"{key:11}: {len(sub)} episodes ({len(sub) / n:.1%}), {two} with >= 2 in sequence; kinds: "
              + ", ".join(f"{k} {v}" for k, v in cls.most_common(8)))
    sub = [p for p in eps if p["seq_all"]]
    print(f"goal room parsed: {sum(bool(p['groom']) for p in eps)}; both a goal room and a path room:"
          f" {sum(bool(p['groom']) for p in sub)}")
    r, ch, mean = (sum(p["sig"][i] for p in sub) / len(sub) for i in range(3))
    print(f"fraction of path rooms named (objects, >= 2 captions) by mid nodes: reference path {r:.3f},"
          f" chosen path {ch:.3f}, mean written hypothesis {mean:.3f}")
    fail = [p for p in sub if not p["sr"][p["chosen"]]]
    print(f"  ... where the chosen fails SR ({len(fail)}): reference {sum(p['sig'][0] for p in fail) / len(fail):.3f},"
          f" chosen {sum(p['sig'][1] for p in fail) / len(fail):.3f}")

    order = sorted(scans)
    half = {sc: "AB"[i % 2] for i, sc in enumerate(order)}
    parts = {h: [p for p in eps if half[p["scan"]] == h] for h in "AB"}
    na, nb = len(parts["A"]), len(parts["B"])
    print(f"\nhalves by scan: A {na} episodes, B {nb}")

    def fmt(r, size):
        moves, sg, sl, eg, el, dn = r
        return (f"{moves:5} {sg:4} {sl:4} {sg - sl:+5} ({(sg - sl) / size:+.2%}) {eg:4} {el:4} {eg - el:+5}"
                f" ({(eg - el) / size:+.2%}) {dn / size:+.4f}")

    head = f"{'moves':>5} {'SR+':>4} {'SR-':>4} {'SRnet':>5} {'':10} {'ex+':>4} {'ex-':>4} {'exnet':>5} {'':10} {'dnDTW':>7}"
    print("\n== per variant: w chosen on A by SR net + exact net (w = 0: no move, when nothing helps A)")
    print(f"{'variant':34} {'eps':>5} {'w':>5} | A: {head} | B: {head}")
    best_of = {}
    for variant in VARIANTS:
        cand = [(0.0, (0, 0, 0, 0, 0, 0.0), (0, 0, 0, 0, 0, 0.0))]
        for w in (WS_PENALTY if variant[0] in ("penalty", "length") else WS):
            cand.append((w, evaluate(parts["A"], variant, w), evaluate(parts["B"], variant, w)))
        w, ra, rb = max(cand, key=lambda x: (x[1][1] - x[1][2] + x[1][3] - x[1][4], -x[1][0]))
        best_of[variant] = (w, ra, rb)
        ne = sum(variant in p["front"] for p in eps)
        name = f"{variant[0]} {variant[1]} >={variant[2]} {variant[3]}"
        print(f"{name:34} {ne:5} {w:5} | A: {fmt(ra, na)} | B: {fmt(rb, nb)}")
    for fam in ("set", "order", "penalty"):
        v = max((x for x in VARIANTS if x[0] == fam and x[3] != "anykind"),
                key=lambda x: (best_of[x][1][1] - best_of[x][1][2] + best_of[x][1][3] - best_of[x][1][4]))
        print(f"\n== {fam}: the best on A, {v[:4]}, every w, A and B; then its control (rotated room kinds)")
        print(f"{'w':>5} | A: {head} | B: {head}")
        for w in (WS_PENALTY if fam == "penalty" else WS):
            print(f"{w:5} | A: {fmt(evaluate(parts['A'], v, w), na)} | B: {fmt(evaluate(parts['B'], v, w), nb)}")
        w = best_of[v][0] or 0.3
        cv = v[:4] + (True,)
        print(f"ctl {w:3} | A: {fmt(evaluate(parts['A'], cv, w), na)} | B: {fmt(evaluate(parts['B'], cv, w), nb)}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
