#!/usr/bin/env python3
"""Probe for Quality III: which evidence chooses the right path among the hypotheses?
Offline, on a run of R2R TRAIN that writes every hypothesis with its whole grounding matrix:

    # configs/local.yaml with keep_hypotheses: 1000 and lazy_grounding: false
    build/bin/travel run --config keepall.yaml --split train --out out/train-keepall
    /usr/bin/python3 bench/ranking_probe.py out/train-keepall ../shared/data [--save features.npz]

Train is split by scan (sorted scan ids, alternating: A even, B odd). For each feature set, a
listwise linear model (softmax over an episode's hypotheses, target: the hypothesis of highest
nDTW) is fitted on A and the argmax is reported on B: mean nDTW, SR, accuracy (nDTW > 0.87),
against the method's own choice. Needs numpy (Debian's python3-numpy).
"""
import argparse
import json
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "verify_metrics"))
from verify_metrics import Distances, load_graph  # noqa: E402

TURN_VERBS = {"turn", "turning", "turns", "go", "make", "take", "veer", "bear", "head", "hang", "hook", "walk",
              "step", "exit", "continue", "move", "proceed", "slight", "slightly", "hard", "sharp", "quick"}
SIDE_WORDS = {"your", "the", "its"}
WORD = re.compile(r"[a-z]+")


def instruction_actions(text):
    """The instruction's turns and climbs in order: L, R, A (around), U, D."""
    words = WORD.findall(text.lower())
    out = []
    for i, w in enumerate(words):
        prev = words[max(0, i - 3):i]
        if w == "around" and prev and prev[-1] in ("turn", "turning", "turns", "spin", "come"):
            out.append("A")
        elif w in ("left", "right"):
            if any(p in TURN_VERBS for p in prev) or (i + 1 < len(words) and words[i + 1] in ("turn", "and")):
                out.append("L" if w == "left" else "R")
            elif prev and prev[-1] in SIDE_WORDS and len(prev) >= 2 and prev[-2] in ("on", "at", "to", "by"):
                continue  # "on your left": where a landmark is, not a turn
            elif w == "left" and i + 1 < len(words) and words[i + 1] in ("of", "side"):
                continue
        elif w in ("upstairs",) or (w in ("stairs", "staircase", "steps", "stair") and "up" in words[max(0, i - 5):i]):
            out.append("U")
        elif w in ("downstairs",) or (w in ("stairs", "staircase", "steps", "stair") and "down" in words[max(0, i - 5):i]):
            out.append("D")
    collapsed = []
    for a in out:
        if not collapsed or collapsed[-1] != a or a in "LRA":
            collapsed.append(a)
    return collapsed


def wrap_deg(a):
    a = math.degrees(a)
    while a > 180:
        a -= 360
    while a <= -180:
        a += 360
    return a


def path_actions(pos, path, heading, turn_min=35.0, rise_min=0.4):
    """The path's turns (each step's heading change, the first against the start heading) and
    climbs, as the same letters."""
    out = []
    direction = heading
    for k in range(1, len(path)):
        a, b = pos[path[k - 1]], pos[path[k]]
        dx, dy, dz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
        if abs(dz) > rise_min:
            letter = "U" if dz > 0 else "D"
            if not out or out[-1] != letter:
                out.append(letter)
            continue
        h = math.atan2(dx, dy)
        turn = wrap_deg(h - direction)
        direction = h
        if abs(turn) > 135:
            out.append("A")
        elif turn > turn_min:
            out.append("R")
        elif turn < -turn_min:
            out.append("L")
    return out


def lcs(a, b):
    if not a or not b:
        return 0
    prev = [0] * (len(b) + 1)
    for x in a:
        cur = [0]
        for j, y in enumerate(b):
            cur.append(prev[j] + 1 if x == y else max(prev[j + 1], cur[j]))
        prev = cur
    return prev[-1]


def coverage(m):
    if not m:
        return 0.0
    cols = len(m[0])
    prev = [0.0] * (cols + 1)
    for row in m:
        cur = [0.0] * (cols + 1)
        for j in range(1, cols + 1):
            cur[j] = max(prev[j], cur[j - 1], prev[j - 1] + row[j - 1])
        prev = cur
    return prev[cols] / len(m)


def coverage_ending(m):
    """Coverage with the last landmark matched at the path's last node."""
    if not m:
        return 0.0
    if len(m) == 1:
        return m[0][-1]
    return (coverage([row[:-1] for row in m[:-1]]) * (len(m) - 1) + m[-1][-1]) / len(m)


def ndtw(d, pred, ref):
    n, m = len(pred), len(ref)
    prev = [0.0] + [math.inf] * m
    for i in range(1, n + 1):
        cur = [math.inf] * (m + 1)
        for j in range(1, m + 1):
            cur[j] = d(pred[i - 1], ref[j - 1]) + min(prev[j], cur[j - 1], prev[j - 1])
        prev = cur
    return math.exp(-prev[m] / (m * 3.0))


NAMES = ["score", "goal", "coverage", "hops", "log_metres", "turn_match", "turn_missing", "turn_extra",
         "first_match", "last_match", "climb_match", "climb_extra", "last_at_goal", "cover_end",
         "last_row_max", "penult_at_goal", "words_x_metres", "landmarks_x_hops"]


def features(scan, rec, hyp, m, actions_i, words):
    path = hyp
    pos = scan["pos"]
    metres = sum(math.dist(pos[path[k - 1]], pos[path[k]]) for k in range(1, len(path)))
    pa = path_actions(pos, path, rec["heading"])
    it = [a for a in actions_i if a in "LRA"]
    pt = [a for a in pa if a in "LRA"]
    ic = [a for a in actions_i if a in "UD"]
    pc = [a for a in pa if a in "UD"]
    t = lcs(it, pt)
    c = lcs(ic, pc)
    m = [[0.0 if (x is None or (isinstance(x, float) and math.isnan(x))) else x for x in row] for row in m]
    r = len(m)
    return [
        0.0,  # filled with the method's score
        0.0,  # the goal's retrieval score is not written
        coverage(m),
        len(path) - 1,
        math.log(max(metres, 0.5)),
        t / len(it) if it else 0.0,
        len(it) - t,
        len(pt) - t,
        1.0 if it and pt and it[0] == pt[0] else 0.0,
        1.0 if it and pt and it[-1] == pt[-1] else 0.0,
        c / len(ic) if ic else 0.0,
        len(pc) - c,
        m[-1][-1] if r else 0.0,
        coverage_ending(m),
        max(m[-1]) if r else 0.0,
        m[-2][-1] if r >= 2 else 0.0,
        math.log(max(metres, 0.5)) * math.log(max(words, 1)),
        r * (len(path) - 1),
    ]


def load(run, data, limit=None):
    scans = {}
    rows = []  # per episode: (scan, X, ndtw, sr, chosen)
    with open(os.path.join(run, "episodes.jsonl")) as f:
        for n, line in enumerate(f):
            if limit and n >= limit:
                break
            rec = json.loads(line)
            if rec.get("error") or not rec.get("hypotheses") or not rec.get("reference"):
                continue
            s = rec["scan"]
            if s not in scans:
                pos, adj = load_graph(data, s)
                scans[s] = {"pos": pos, "d": Distances(pos, adj)}
            scan = scans[s]
            words = len(WORD.findall(rec["instruction"].lower()))
            acts = instruction_actions(rec["instruction"])
            ref = rec["reference"]
            X, nd, sr = [], [], []
            for h, hyp in enumerate(rec["hypotheses"]):
                x = features(scan, rec, hyp, rec["grounding"][h], acts, words)
                x[0] = rec["scores"][h]
                X.append(x)
                nd.append(ndtw(scan["d"], hyp, ref))
                sr.append(1.0 if scan["d"](hyp[-1], ref[-1]) < 3.0 else 0.0)
            rows.append((s, np.array(X), np.array(nd), np.array(sr), rec["chosen_per_repeat"][0]))
    return rows


def listwise(rows, cols):
    """Every episode's hypotheses stacked: their features, where each episode starts, each row's
    episode, and the target: the soft best, exp(20 nDTW) normalised over the episode."""
    X = np.concatenate([r[1][:, cols] for r in rows])
    sizes = np.array([len(r[2]) for r in rows])
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    ep = np.repeat(np.arange(len(rows)), sizes)
    nd = np.concatenate([r[2] for r in rows])
    t = np.exp(20 * (nd - np.maximum.reduceat(nd, starts)[ep]))
    t /= np.add.reduceat(t, starts)[ep]
    return X, starts, ep, t


def fit(rows, cols, l2=1e-3, steps=400, lr=0.05):
    """Softmax over each episode's hypotheses against the soft best (listwise)."""
    X, starts, ep, t = listwise(rows, cols)
    mu, sd = X.mean(0), X.std(0) + 1e-9
    Xn = (X - mu) / sd
    w = np.zeros(len(cols))
    m, v = np.zeros_like(w), np.zeros_like(w)
    for step in range(1, steps + 1):
        s = Xn @ w
        p = np.exp(s - np.maximum.reduceat(s, starts)[ep])
        p /= np.add.reduceat(p, starts)[ep]
        g = l2 * w + Xn.T @ (p - t) / len(rows)
        m = 0.9 * m + 0.1 * g
        v = 0.999 * v + 0.001 * g * g
        w -= lr * (m / (1 - 0.9 ** step)) / (np.sqrt(v / (1 - 0.999 ** step)) + 1e-8)
    return w / sd, mu


def evaluate(rows, choose):
    nd, sr, acc = [], [], []
    for r in rows:
        c = choose(r)
        nd.append(r[2][c])
        sr.append(r[3][c])
        acc.append(1.0 if r[2][c] > 0.87 else 0.0)
    return 100 * np.mean(nd), 100 * np.mean(sr), 100 * np.mean(acc)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("data")
    ap.add_argument("--limit", type=int)
    args = ap.parse_args()
    rows = load(args.run, args.data, args.limit)
    scans = sorted({r[0] for r in rows})
    a_scans = set(scans[0::2])
    A = [r for r in rows if r[0] in a_scans]
    B = [r for r in rows if r[0] not in a_scans]
    print(f"{len(rows)} episodes; A {len(A)}, B {len(B)}")
    found = np.mean([r[2].max() > 0.87 for r in B]) * 100
    print(f"B: hypothesis accuracy {found:.1f}")
    print("B method's choice: nDTW %.2f SR %.2f acc %.2f" % evaluate(B, lambda r: r[4]))
    print("B oracle:          nDTW %.2f SR %.2f acc %.2f" % evaluate(B, lambda r: int(np.argmax(r[2]))))
    sets = {
        "score": [0],
        "score+turns": [0, 5, 6, 7, 8, 9],
        "score+climb": [0, 10, 11],
        "score+metres": [0, 4, 16],
        "score+goal-grounding": [0, 12, 13, 14, 15],
                "all": list(range(len(NAMES))),
    }
    for name, cols in sets.items():
        w, mu = fit(A, cols)
        res_b = evaluate(B, lambda r: int(np.argmax(r[1][:, cols] @ w)))
        res_a = evaluate(A, lambda r: int(np.argmax(r[1][:, cols] @ w)))
        print(f"{name:24s} A nDTW %.2f SR %.2f acc %.2f | B nDTW %.2f SR %.2f acc %.2f" % (res_a + res_b))
        print("   " + ", ".join(f"{NAMES[c]}={x:.3f}" for c, x in zip(cols, w)))


if __name__ == "__main__":
    main()
