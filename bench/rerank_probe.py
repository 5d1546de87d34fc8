#!/usr/bin/env python3
"""Probe for the reranker (common/method/rerank.hpp): among the ranking's 3 best hypotheses, how
much does a small network over the score, the steps and the length in metres against the
instruction's words choose better? Offline, on a run of R2R TRAIN that writes every hypothesis:

    # configs/local.yaml with keep_hypotheses: 1000, lazy_grounding: false, rerank: {top: 0}
    build/bin/travel run --config keepall.yaml --split train --out out/train-keepall
    /usr/bin/python3 bench/rerank_probe.py out/train-keepall ../shared/data

Train is split into halves by scan four ways (alternating sorted scans, both ways; two random
halves, seeded); a network of 8 tanh units beside a linear part (bench/ranking_probe.py's
listwise loss, 600 Adam steps) is fitted on one half and scored on the other, against the
ranking's own best. Needs numpy.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ranking_probe as rp  # noqa: E402

INPUTS = [0, 3, 4, 16]  # ranking_probe.features: score, steps, log metres, log metres x log words


def narrowed(rows, top=3):
    out = []
    for scan, x, nd, sr, _ in rows:
        best = np.argsort(-x[:, 0], kind="stable")[:top]
        out.append((scan, x[best][:, INPUTS], nd[best], sr[best], 0))
    return out


def fit_network(rows, units=8, steps=600, lr=0.01, l2=1e-3, seed=0):
    x, starts, ep, t = rp.listwise(rows, slice(None))
    mu, sd = x.mean(0), x.std(0) + 1e-9
    z = (x - mu) / sd
    rng = np.random.default_rng(seed)
    p = {"hidden": rng.normal(0, 0.3, (z.shape[1], units)), "bias": np.zeros(units),
         "output": rng.normal(0, 0.3, units), "linear": np.zeros(z.shape[1])}
    m = {k: np.zeros_like(v) for k, v in p.items()}
    v = {k: np.zeros_like(w) for k, w in p.items()}
    for step in range(1, steps + 1):
        h = np.tanh(z @ p["hidden"] + p["bias"])
        s = h @ p["output"] + z @ p["linear"]
        q = np.exp(s - np.maximum.reduceat(s, starts)[ep])
        q /= np.add.reduceat(q, starts)[ep]
        gs = (q - t) / len(rows)
        gh = np.outer(gs, p["output"]) * (1 - h * h)
        g = {"output": h.T @ gs, "linear": z.T @ gs, "hidden": z.T @ gh, "bias": gh.sum(0)}
        for k in p:
            gk = g[k] + l2 * p[k]
            m[k] = 0.9 * m[k] + 0.1 * gk
            v[k] = 0.999 * v[k] + 0.001 * gk * gk
            p[k] -= lr * (m[k] / (1 - 0.9 ** step)) / (np.sqrt(v[k] / (1 - 0.999 ** step)) + 1e-8)
    return lambda xr: np.tanh(((xr - mu) / sd) @ p["hidden"] + p["bias"]) @ p["output"] + ((xr - mu) / sd) @ p["linear"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("data")
    args = ap.parse_args()
    rows = narrowed(rp.load(args.run, args.data))
    scans = sorted({r[0] for r in rows})
    rng = np.random.default_rng(1)
    halves = [set(scans[0::2]), set(scans[1::2])]
    halves += [{scans[i] for i in rng.permutation(len(scans))[: len(scans) // 2]} for _ in range(2)]
    print("| fitted on | scored on | ranking's best: nDTW / SR / accuracy | reranked: nDTW / SR / accuracy | changed |")
    print("|---|---|---|---|---|")
    for n, a in enumerate(halves):
        fit_rows = [r for r in rows if r[0] in a]
        scored = [r for r in rows if r[0] not in a]
        score = fit_network(fit_rows)
        before = rp.evaluate(scored, lambda r: 0)
        after = rp.evaluate(scored, lambda r: int(np.argmax(score(r[1]))))
        changed = 100 * np.mean([int(np.argmax(score(r[1]))) != 0 for r in scored])
        print(f"| half {n + 1} ({len(fit_rows)}) | the rest ({len(scored)}) | "
              f"{before[0]:.2f} / {before[1]:.2f} / {before[2]:.2f} | {after[0]:.2f} / {after[1]:.2f} / {after[2]:.2f} | "
              f"{changed:.0f} % |", flush=True)


if __name__ == "__main__":
    main()
