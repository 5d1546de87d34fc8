#!/usr/bin/python3
"""REVERIE: does aggregating an object's caption evidence over every viewpoint that sees it
point better than the stop's own captions, and does it tell where to stop? (BENCHMARKS.md
"REVERIE", the object-level probe.)

  build/bin/travel-bench-reverie-object-probe --data DATA --pairs PAIRS --out PROBE_DIR
  python3 bench/reverie_object_probe.py RUN_DIR PROBE_DIR DATA

RUN_DIR: a `travel run --task reverie` output (its targets, stops and the reference's goal);
PAIRS: its distinct (scan TAB target) lines; PROBE_DIR: what the probe binary wrote for them
(every box of each scan, and the target's similarity to the caption each box lies in, as the
pointer computes it). Reads the objects' ids, views and boxes, never their names; the target's
objId only to score. Prints (1) the pointer's accuracy among the objects seen at the reference's
goal and at the run's stop, per-viewpoint evidence against aggregates over the scan; (2) the
target's rank among all of the scan's objects; (3) whether the best viewpoint by each object
evidence sees the target, against the retriever's; (4) variants of the aggregate at the stop;
(5) the committed pointer ("final", = "run") against sharing each caption among its boxes.
"""
import collections
import json
import sys
import types

import numpy as np

run, probe, data = sys.argv[1:4]

episodes = [json.loads(l) for l in open(run + "/episodes.jsonl")]
by_scan = collections.defaultdict(list)
for e in episodes:
    by_scan[e["scan"]].append(e)

SIZE = 0.02


def load_scan(scan):
    """The probe's boxes of one scan: each box's object, viewpoint, caption sector and row and area
    share, the targets asked about and their similarity to each box's caption; objects and
    viewpoints as indices (oba, vpa) into their sorted ids."""
    rows = [l.rstrip("\n").split("\t") for l in open(f"{probe}/{scan}.boxes.tsv")]
    b = types.SimpleNamespace()
    b.obj = np.array([int(r[0]) for r in rows])
    b.vps = [r[1] for r in rows]
    b.sec = np.array([int(r[3]) for r in rows])
    b.row = np.array([int(r[4]) for r in rows])
    b.share = np.array([float(r[5]) for r in rows])
    targets = [l.rstrip("\n") for l in open(f"{probe}/{scan}.targets.txt")]
    b.sims = np.fromfile(f"{probe}/{scan}.sims.bin", dtype=np.float32).reshape(len(targets), len(rows)).astype(np.float64)
    b.ti = {t: i for i, t in enumerate(targets)}
    b.vp_ids = sorted(set(b.vps))
    b.vpi = {v: i for i, v in enumerate(b.vp_ids)}
    b.vpa = np.array([b.vpi[v] for v in b.vps])
    b.obj_ids = sorted(set(b.obj.tolist()))
    b.oi = {o: i for i, o in enumerate(b.obj_ids)}
    b.oba = np.array([b.oi[o] for o in b.obj])
    b.nO, b.nV = len(b.obj_ids), len(b.vp_ids)
    return b


stats = collections.Counter()
for scan, eps in sorted(by_scan.items()):
    b = load_scan(scan)
    obj, vps, share, sims, vp_ids, vpi, vpa, obj_ids, oi, oba = (b.obj, b.vps, b.share, b.sims, b.vp_ids, b.vpi, b.vpa, b.obj_ids, b.oi, b.oba)
    tindex = b.ti
    # (object, viewpoint) pairs
    pair_key = oba * len(vp_ids) + vpa
    pairs, pinv = np.unique(pair_key, return_inverse=True)
    p_obj = pairs // len(vp_ids)
    p_vp = pairs % len(vp_ids)
    p_area = np.bincount(pinv, weights=share, minlength=len(pairs))
    # objects seen at each viewpoint
    seen_at = collections.defaultdict(list)
    for k, (o, v) in enumerate(zip(p_obj, p_vp)):
        seen_at[v].append(k)
    n_obj = len(obj_ids)
    n_views_obj = np.bincount(p_obj, minlength=n_obj)
    cache = {}
    for e in eps:
        t = e["target"]
        if not t or e["target_object"] not in oi:
            continue
        if t not in cache:
            s = np.maximum(sims[tindex[t]], 0)  # no captions: 0, as the pointer
            p_w = np.bincount(pinv, weights=share * s, minlength=len(pairs))
            local = np.where(p_area > 0, p_w / np.maximum(p_area, 1e-12), 0)
            local_score = local + SIZE * np.minimum(1, p_area)
            # aggregates per object
            agg_mean = np.bincount(p_obj, weights=local, minlength=n_obj) / np.maximum(n_views_obj, 1)
            o_area = np.bincount(oba, weights=share, minlength=n_obj)
            o_w = np.bincount(oba, weights=share * s, minlength=n_obj)
            agg_area = o_w / np.maximum(o_area, 1e-12)
            agg_max = np.zeros(n_obj)
            np.maximum.at(agg_max, p_obj, local)
            agg_sum = np.bincount(p_obj, weights=local, minlength=n_obj)
            # box-level max over the scan
            agg_boxmax = np.zeros(n_obj)
            np.maximum.at(agg_boxmax, oba, s)
            # per-box mean (not area weighted)
            agg_boxmean = np.bincount(oba, weights=s, minlength=n_obj) / np.bincount(oba, minlength=n_obj)
            # mean of local relative to the viewpoint's mean over its objects (contrast)
            vp_mean = np.bincount(p_vp, weights=local, minlength=len(vp_ids)) / np.maximum(np.bincount(p_vp, minlength=len(vp_ids)), 1)
            contrast = local - vp_mean[p_vp]
            agg_contrast = np.bincount(p_obj, weights=contrast, minlength=n_obj) / np.maximum(n_views_obj, 1)
            # mean of the top-3 local scores of the object
            cache[t] = dict(local_score=local_score, local=local, agg_mean=agg_mean, agg_area=agg_area,
                            agg_max=agg_max, agg_sum=agg_sum, agg_boxmax=agg_boxmax, agg_boxmean=agg_boxmean,
                            agg_contrast=agg_contrast)
        c = cache[t]
        tgt = oi[e["target_object"]]
        agg_names = [k for k in c if k.startswith("agg")]
        for where, vp in (("gtlast", e["reference"][-1]), ("stop", e["chosen"][-1] if e["chosen"] else None)):
            if vp not in vpi:
                continue
            ks = seen_at.get(vpi[vp], [])
            cand = [p_obj[k] for k in ks]
            if tgt not in cand:
                continue
            stats[where + " n"] += 1
            stats[where + " uniform"] += 1 / len(cand)
            # local pointer: best local_score, ties lower object id (obj_ids sorted -> lower index)
            def pick(values):
                best = max(values)
                return min(o for o, v in zip(cand, values) if v == best)
            chosen = pick([c["local_score"][k] for k in ks])
            stats[where + " local"] += chosen == tgt
            if where == "stop":
                stats["check agree"] += obj_ids[chosen] == e["pointed_object"]
            for name in agg_names:
                stats[where + " " + name] += pick([c[name][o] + SIZE * min(1, p_area[k]) for k, o in zip(ks, cand)]) == tgt
                for w in (0.5, 1.0, 2.0):
                    stats[f"{where} local+{w}*{name}"] += pick([c["local"][k] + w * c[name][o] + SIZE * min(1, p_area[k]) for k, o in zip(ks, cand)]) == tgt
        # scan-wide: the target's rank among all objects by the aggregated score
        for name in agg_names:
            v = c[name]
            rank = int((v > v[tgt]).sum())
            stats["scan n " + name] += 1
            for k in (1, 5, 10, 20):
                stats[f"scan top{k} {name}"] += rank < k
        stats["scan objects"] += n_obj

print("(1) the pointer among the objects seen; the run's pointer reproduced by 'local' at the stop:", stats["check agree"], "of", stats["stop n"])
for where in ("gtlast", "stop"):
    n = stats[where + " n"]
    print(f"{where}: {n} episodes where the target is seen; accuracy of the pointer among the objects seen")
    rows = sorted(((k, v) for k, v in stats.items() if k.startswith(where + " ") and k != where + " n"), key=lambda kv: -kv[1])
    for k, v in rows:
        print(f"  {k[len(where) + 1:]:28s} {100 * v / n:5.1f}")
n = stats["scan n agg_mean"]
print(f"(2) scan-wide ({n} episodes, mean {stats['scan objects'] / n:.0f} objects per scan): target in top-k")
for name in sorted({k.split()[-1] for k in stats if k.startswith("scan top")}):
    print(f"  {name:14s} " + " ".join(f"top{k} {100 * stats[f'scan top{k} {name}'] / n:5.1f}" for k in (1, 5, 10, 20)))


print("\n(3) viewpoints: the best by each evidence sees the target")
episodes = [json.loads(l) for l in open(run + "/episodes.jsonl")]
by_scan = collections.defaultdict(list)
for e in episodes: by_scan[e["scan"]].append(e)
st = collections.Counter()
for scan, eps in sorted(by_scan.items()):
    b = load_scan(scan)
    obj, vps, share, sims, vp_ids, vpi, vpa, obj_ids, oi, oba = (b.obj, b.vps, b.share, b.sims, b.vp_ids, b.vpi, b.vpa, b.obj_ids, b.oi, b.oba)
    ti, nO, nV = b.ti, b.nO, b.nV
    vis = np.zeros((nV, nO), bool); vis[vpa, oba] = True
    o_area = np.bincount(oba, weights=share, minlength=nO)
    for e in eps:
        t=e["target"]
        if not t or e["target_object"] not in oi: continue
        tgt = oi[e["target_object"]]
        good = vis[:, tgt]
        s = np.maximum(sims[ti[t]],0)
        agg = np.bincount(oba, weights=share*s, minlength=nO)/np.maximum(o_area,1e-12)
        # local pair score
        key = vpa*nO+oba
        pw = np.bincount(key, weights=share*s, minlength=nV*nO).reshape(nV,nO)
        pa = np.bincount(key, weights=share, minlength=nV*nO).reshape(nV,nO)
        local = np.where(pa>0, pw/np.maximum(pa,1e-12), -1)
        st["n"]+=1
        st["good share"] += good.mean()
        rl = [vpi.get(v) for v in e["retrieved_last"]]
        st["retr@1"] += rl[0] is not None and good[rl[0]]
        st["retr any@10"] += any(r is not None and good[r] for r in rl[:10])
        for name, vs in (("max agg", np.where(vis, agg[None,:], -1).max(1)),
                         ("max local", local.max(1)),
                         ("mean top3 agg", np.sort(np.where(vis, agg[None,:], 0),1)[:,-3:].mean(1))):
            order = np.argsort(-vs, kind="stable")
            st[name+"@1"] += good[order[0]]
            st[name+" any@10"] += good[order[:10]].any()
n=st["n"]
for k,v in st.items(): print(f"{k:20s} {100*v/n:.1f}")


def variants_at_stops(variants_of, width, count_run=False):
    """Of the episodes whose stop sees the target, how often each variant picks it among the
    objects seen there: variants_of(b, s) gives each variant's score per object of the scan (s:
    the target's similarity to each box's caption), to which the stop's size tie-break is added."""
    st = collections.Counter()
    for scan, eps in sorted(by_scan.items()):
        b = load_scan(scan)
        pa = np.bincount(b.vpa * b.nO + b.oba, weights=b.share, minlength=b.nV * b.nO).reshape(b.nV, b.nO)
        cache = {}
        for e in eps:
            t = e["target"]
            if not t or e["target_object"] not in b.oi or not e["chosen"]:
                continue
            stop = e["chosen"][-1]
            if stop not in b.vpi:
                continue
            v, tgt = b.vpi[stop], b.oi[e["target_object"]]
            cand = np.nonzero(pa[v] > 0)[0]
            if tgt not in cand:
                continue
            if t not in cache:
                cache[t] = variants_of(b, np.maximum(b.sims[b.ti[t]], 0))
            st["n"] += 1
            for name, sc in cache[t].items():
                st[name] += cand[np.argmax(sc[cand] + SIZE * np.minimum(1, pa[v, cand]))] == tgt
            if count_run:
                st["run"] += e["pointed_object"] == e["target_object"]
    n = st.pop("n")
    print(n)
    for k, v in sorted(st.items(), key=lambda kv: -kv[1]):
        print(f"{k:{width}s} {100 * v / n:.2f}")


def aggregate_variants(b, s):
    share, oba, nO = b.share, b.oba, b.nO
    def area_mean(x, w=share):
        return np.bincount(oba, weights=w*x, minlength=nO)/np.maximum(np.bincount(oba, weights=w, minlength=nO),1e-12)
    var = {}
    var["area"] = area_mean(s)
    for p in (2,4,8): var[f"s^{p}"] = area_mean(s**p)
    var["sqrt-area w"] = area_mean(s, np.sqrt(share))
    var["unweighted"] = area_mean(s, np.ones_like(share))
    var["area^2 w"] = area_mean(s, share**2)
    var["s>=.6"] = area_mean((s>=0.6).astype(float))
    var["s>=.8"] = area_mean((s>=0.8).astype(float))
    var["s==1"] = area_mean((s>=0.999).astype(float))
    var["mid row x2"] = area_mean(s, share*np.where(b.row==1,2,1))
    var["area + .02 s1"] = var["area"] + 0.05*area_mean((s>=0.999).astype(float))
    # rank-normalised by caption: subtract the mean sim over the scan's boxes of the target
    var["minus scan mean"] = var["area"]  # same argmax
    # bayes-ish: pseudo count towards scan mean
    m = (share*s).sum()/share.sum()
    A = np.bincount(oba, weights=share, minlength=nO); W = np.bincount(oba, weights=share*s, minlength=nO)
    for k in (0.1, 0.15, 0.2, 0.3): var[f"shrink {k}"] = (W + k*m)/(A + k)
    for k in (0.1, 0.2, 0.5): var[f"shrink0 {k}"] = W/(A + k)
    for k in (0.1, 0.2, 0.5): var[f"shrink.5 {k}"] = (W+0.5*k)/(A + k)
    var["sum W"] = W
    return var


K = 0.15


def shared_caption_variants(b, s):
    share, oba, nO = b.share, b.oba, b.nO
    cap = b.vpa*24 + b.sec*3 + b.row
    cap_total = np.bincount(cap, weights=share, minlength=b.nV*24)
    cap_count = np.bincount(cap, minlength=b.nV*24)
    resp = share / np.maximum(cap_total[cap], 1e-12)
    def shr(w, x, k=K):
        W = np.bincount(oba, weights=w*x, minlength=nO); A = np.bincount(oba, weights=w, minlength=nO)
        m = (w*x).sum()/max(w.sum(),1e-12)
        return (W + k*m)/(A + k)
    var = {}
    var["final"] = shr(share, s)
    for p in (0.5, 1.0):
        var[f"resp^{p}"] = shr(share*resp**p, s)
        var[f"resp^{p} k.05"] = shr(share*resp**p, s, 0.05)
    var["1/count"] = shr(share/np.maximum(cap_count[cap],1), s)
    var["s*resp^.5 (w=share)"] = shr(share, s*np.sqrt(resp))
    return var


print("\n(4) the aggregate's variants at the run's stops")
variants_at_stops(aggregate_variants, 16)

print("\n(5) the committed pointer against captions shared among their boxes, at the run's stops")
variants_at_stops(shared_caption_variants, 22, count_run=True)
