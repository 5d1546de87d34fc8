#!/usr/bin/env python3
"""Probe for issue 21 ("exact stops"): does a room-transition cue re-rank a run's written
hypotheses better? Offline, on a run's episodes.jsonl; use the R2R TRAIN split only (never val):

    # keep_hypotheses only changes what is written (the chosen path and metrics are the same as
    # with the default 3; checked on all of train). 1000 writes every hypothesis (all nodes within
    # max_hops: at most 158, mean 54 on train), so the re-ranking below is the one the method would
    # make with the extra term: a copy of configs/local.yaml with data_root: ../shared/data and
    # method.keep_hypotheses: 1000 (episodes.jsonl ~400 MB; the probe takes ~2 minutes)
    build/bin/travel run --config local-keepall.yaml --split train --data ../shared/data --out out/train-keepall
    python3 bench/room_transition_probe.py out/train-keepall ../shared/data [--tsv grid.tsv]

With a smaller keep (e.g. 30) the probe only re-ranks the written hypotheses: a lower bound on what
the term can pick.

The cue. Room words are read from the instruction with a small word list (ROOMS: bedroom,
bathroom, kitchen, living room (sitting room, lounge, family room, den), dining room, hallway
(hall, corridor), office (study), laundry, closet, foyer (entryway, lobby), garage, patio/porch/
deck, balcony, gym). The GOAL room is a room named in the instruction's last sentence (the one
before it when the last is a short "Stop there." without a room): the last room word there that is not preceded
(within 4 words) by exit/leave/out/outside/past/front/through/toward/door/doorway/entrance/edge
and not followed by door/doorway/entrance/entry/threshold ("stop at the bedroom door") and
  strict  is preceded (within 4 words) by in/into/inside/enter/within, or
  loose   any such room word.
The START room is the first room after exit/exiting/leave/leaving/"out of" anywhere in the
instruction. A viewpoint's evidence for a room = how many of its 24 BLIP-2 captions (8 heading
sectors x down/middle/top) name it (CAPTION_ROOMS; "names"), or name it or an object typical of it
("objects": stove/refrigerator -> kitchen, toilet/shower/bathtub -> bathroom, bed -> bedroom, ...).
Normalized as  frac = count / 24,  sat = min(count, 3) / 3,  rel = count / the episode's largest
count over its hypotheses' goals (0 when none names it).

Re-ranking: each episode's written hypotheses (fields hypotheses, scores: the combined ranking's
score per hypothesis; the method chose the argmax, chosen_per_repeat[0]) by
    scores[h] + w * ev(goal(h), goal room) - v * ev(goal(h), start room)
(the start-room term only when the start room differs from the goal room); ties keep the
method's choice, then the higher original score. Per (w, v): moves (chosen goal changes), SR
gained/lost (success = navigation error < 3 m, the shortest-path distance on the connectivity graph
with Euclidean edge lengths), exact gained/lost (chosen goal == reference goal), net of each, and
the nDTW change (mean over all episodes). Train is split by scan (sorted scan ids, alternate: A =
even positions, B = odd): (w, v) is chosen on A by SR net + exact net and reported on B.

Also printed: the ceiling (a written hypothesis succeeds / ends on the reference goal but is not
chosen) and the signal's statistics (how often a goal/start room is parsed; how often the
captions at the reference goal / start name it; success rate of written goals that do / do not).
Fields used from each episodes.jsonl record: scan, instruction, hypotheses, scores,
chosen_per_repeat, reference, metrics_per_repeat (only to check this script's NE / exact /
nDTW of the chosen path: they agree on all of train), error.

Result on train (keep 1000, configs/local.yaml weights): the best on A is loose/objects/sat,
w = 1.0, v = 0; on B (6,980 episodes, 30 scans) SR +141 net (+2.02 %: 245 gained, 104 lost),
exact goal +51 (+0.73 %), nDTW +0.013. Any start-room penalty (v > 0) hurts. The control (the
same bonus for the wrong room class) loses ~2 % SR, so the gain is room-specific.
"""
import json
import math
import os
import re
import sys
from collections import Counter

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "verify_metrics"))
from verify_metrics import Distances, load_graph  # noqa: E402  (the independent check's graph reader)

# Instruction side: room class -> regex of its names (lower case, word-bounded).
ROOMS = {
    "bedroom": r"bed ?rooms?|guest ?rooms?|master suite|nursery",
    "bathroom": r"bath ?rooms?|rest ?rooms?|wash ?rooms?|toilet rooms?|powder rooms?|lavatory|half bath",
    "kitchen": r"kitchens?|kitchenette",
    "living": r"living ?rooms?|sitting rooms?|lounge|family rooms?|tv rooms?|television rooms?|great rooms?|den",
    "dining": r"din?ning ?rooms?|dining area",
    "hallway": r"hallways?|halls?|corridors?",
    "office": r"offices?|study",
    "laundry": r"laundry(?: rooms?)?|utility rooms?",
    "closet": r"closets?",
    "foyer": r"foyer|entry ?way|entrance ?way|lobby",
    "garage": r"garages?",
    "outdoor": r"patio|porch|deck|terrace",
    "balcony": r"balcony",
    "gym": r"gym|exercise rooms?|fitness rooms?|workout rooms?",
}
# Caption side: names of the room, and (for "objects") objects typical of it.
CAPTION_ROOMS = {
    "bedroom": (r"bedrooms?", r"beds?"),
    "bathroom": (r"bathrooms?|restrooms?", r"toilets?|showers?|bathtubs?|tub"),
    "kitchen": (r"kitchens?", r"stoves?|refrigerators?|fridge|oven"),
    "living": (r"living rooms?|lounge|family room", r"couch(?:es)?|sofas?"),
    "dining": (r"dining rooms?", r"dining table"),
    "hallway": (r"hallways?|corridors?|hall", r""),
    "office": (r"offices?", r"desks?|computers?"),
    "laundry": (r"laundry(?: rooms?)?", r"washing machines?|washer|dryer"),
    "closet": (r"closets?", r""),
    "foyer": (r"foyer|entryway|lobby", r""),
    "garage": (r"garages?", r""),
    "outdoor": (r"patio|porch|deck", r""),
    "balcony": (r"balcony", r""),
    "gym": (r"gym|fitness|exercise", r"treadmills?|exercise equipment"),
}
ROOM_RE = re.compile(r"\b(?:" + "|".join(f"(?P<{k}>{v})" for k, v in ROOMS.items()) + r")\b")
INTO = {"in", "into", "inside", "enter", "enters", "entering", "within"}
NOT_INTO = {"exit", "exits", "exiting", "leave", "leaves", "leaving", "out", "outside", "past", "front",
            "through", "toward", "towards", "door", "doorway", "entrance", "entry", "edge"}
AFTER_DOOR = re.compile(r"^\s*(door|doors|doorway|doorways|entrance|entry|threshold)\b")
START_RE = re.compile(r"\b(exit|exiting|leave|leaving|out of)\b")
WS = (0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0, 3.0)
VS = (0.0, 0.1, 0.3)
CLASSES = list(ROOMS)


def room_mentions(text):
    """[(class, start, end)] of the room words in text (lower case)."""
    return [(m.lastgroup, m.start(), m.end()) for m in ROOM_RE.finditer(text)]


def goal_room(instruction, mode):
    sentences = [s for s in re.split(r"[.!?;]", instruction.lower()) if s.strip()]
    if not sentences:
        return None
    last = sentences[-1]
    if not room_mentions(last) and len(last.split()) <= 5 and len(sentences) > 1:
        last = sentences[-2]  # "... enter the bathroom. Stop there."
    for cls, a, b in reversed(room_mentions(last)):
        if AFTER_DOOR.match(last[b:]):
            continue
        before = set(re.findall(r"[a-z]+", last[:a])[-4:])
        if before & NOT_INTO:
            continue
        if mode == "loose" or before & INTO:
            return cls
    return None


def start_room(instruction):
    text = instruction.lower()
    m = START_RE.search(text)
    if not m:
        return None
    after = room_mentions(text[m.end():m.end() + 40])
    return after[0][0] if after else None


def caption_lines(text):
    return [line.split(":", 1)[1].lower() for line in text.split("\n")
            if line.startswith(("down:", "middle:", "top:"))]


def compile_caption_res(with_objects):
    out = {}
    for cls, (names, objects) in CAPTION_ROOMS.items():
        pattern = names + ("|" + objects if with_objects and objects else "")
        out[cls] = re.compile(r"\b(" + pattern + r")\b")
    return out


CAPTION_RES = {"names": compile_caption_res(False), "objects": compile_caption_res(True)}


class Scan:
    def __init__(self, data, scan):
        self.pos, adj = load_graph(data, scan)
        self.distances = Distances(self.pos, adj)
        captions = json.load(open(f"{data}/observations/captions/{scan}.json"))
        self.evidence = {}  # (evidence kind, viewpoint) -> {class: count}
        for vp, text in captions.items():
            lines = caption_lines(text)
            for kind, res in CAPTION_RES.items():
                self.evidence[(kind, vp)] = {c: sum(1 for ln in lines if r.search(ln)) for c, r in res.items()}

    def dist(self, a, b):
        return self.distances(a, b)

    def count(self, kind, vp, cls):
        return self.evidence.get((kind, vp), {}).get(cls, 0)


def ndtw(s, pred, ref):
    inf = math.inf
    n, m = len(pred), len(ref)
    prev = [0.0] + [inf] * m
    for i in range(1, n + 1):
        cur = [inf] * (m + 1)
        for j in range(1, m + 1):
            cur[j] = s.dist(pred[i - 1], ref[j - 1]) + min(prev[j], cur[j - 1], prev[j - 1])
        prev = cur
    return math.exp(-prev[m] / (m * 3.0))


class LazyNdtw:
    """nDTW of each hypothesis against the reference, computed when first read."""

    def __init__(self, scan, hyps, ref):
        self.scan, self.hyps, self.ref, self.cache = scan, hyps, ref, {}

    def __getitem__(self, h):
        if h not in self.cache:
            self.cache[h] = ndtw(self.scan, self.hyps[h], self.ref)
        return self.cache[h]


def tally(choices):
    """Totals of choosing hypothesis `best` instead of each episode's chosen one, over (episode,
    best) pairs (a best with the chosen one's goal changes nothing): moves, SR gained, lost,
    exact gained, lost, nDTW change."""
    moves = sg = sl = eg = el = 0
    dn = 0.0
    for p, best in choices:
        c = p["chosen"]
        if p["goal"][best] == p["goal"][c]:
            continue
        moves += 1
        sg += p["sr"][best] and not p["sr"][c]
        sl += p["sr"][c] and not p["sr"][best]
        eg += p["exact"][best] and not p["exact"][c]
        el += p["exact"][c] and not p["exact"][best]
        dn += p["ndtw"][best] - p["ndtw"][c]
    return moves, sg, sl, eg, el, dn


def normalize(counts, norm):
    if norm == "frac":
        return [c / 24.0 for c in counts]
    if norm == "sat":
        return [min(c, 3) / 3.0 for c in counts]
    top = max(counts, default=0)
    return [c / top if top else 0.0 for c in counts]


def evaluate(eps, key, norm, w, v):
    """Totals over eps of the re-ranking with weights w, v: moves, sr+, sr-, exact+, exact-, dndtw."""
    return tally(reranked(eps, key, norm, w, v))


def reranked(eps, key, norm, w, v):
    for p in eps:
        gc, sc = p[key]
        if gc is None and sc is None:
            continue
        bonus = [0.0] * len(p["scores"])
        if gc is not None and w:
            for h, x in enumerate(normalize(gc, norm)):
                bonus[h] += w * x
        if sc is not None and v:
            for h, x in enumerate(normalize(sc, norm)):
                bonus[h] -= v * x
        c = p["chosen"]
        yield p, max(range(len(bonus)), key=lambda h: (p["scores"][h] + bonus[h], h == c, p["scores"][h], -h))


def rankable(run, counts):
    """The episodes of run/episodes.jsonl with a choice a re-ranking can change; counts["total"]
    counts every line, counts["skipped"] those without (an error or no hypothesis)."""
    for line in open(f"{run}/episodes.jsonl"):
        e = json.loads(line)
        counts["total"] += 1
        if e["error"] or not e["hypotheses"] or e["chosen_per_repeat"][0] < 0:
            counts["skipped"] += 1
            continue
        yield e


def main(run, data, tsv):
    scans, eps = {}, []
    counts = Counter()
    checked = mismatched = 0
    for e in rankable(run, counts):
        if e["scan"] not in scans:
            scans[e["scan"]] = Scan(data, e["scan"])
        s = scans[e["scan"]]
        ref = e["reference"]
        hyps = e["hypotheses"]
        goals = [h[-1] for h in hyps]
        ne = [s.dist(g, ref[-1]) for g in goals]
        p = dict(scan=e["scan"], scores=e["scores"], chosen=e["chosen_per_repeat"][0], goal=goals,
                 sr=[x < 3.0 for x in ne], exact=[g == ref[-1] for g in goals],
                 ndtw=LazyNdtw(s, hyps, ref), instruction=e["instruction"])
        c, m = p["chosen"], e["metrics_per_repeat"][0]
        checked += 1
        if (abs(ne[c] - m["ne"]) > 1e-6 or p["exact"][c] != m["exact_goal"] or p["sr"][c] != m["sr"]
                or abs(p["ndtw"][c] - m["ndtw"]) > 1e-6):
            mismatched += 1
        groom = {mode: goal_room(e["instruction"], mode) for mode in ("strict", "loose")}
        sroom = start_room(e["instruction"])
        p["groom"], p["sroom"], p["start"], p["ref_goal"] = groom, sroom, ref[0], ref[-1]
        for mode in ("strict", "loose"):
            for kind in ("names", "objects"):
                gr = groom[mode]
                gc = [s.count(kind, g, gr) for g in goals] if gr else None
                sc = [s.count(kind, g, sroom) for g in goals] if sroom and sroom != gr else None
                p[(mode, kind)] = (gc, sc)
                # control: the same evidence for a wrong room (the next class in ROOMS order)
                wrong = CLASSES[(CLASSES.index(gr) + 1) % len(CLASSES)] if gr else None
                p[(mode, kind, "control")] = ([s.count(kind, g, wrong) for g in goals] if wrong else None, None)
        p["scan_obj"] = s
        eps.append(p)
    n = len(eps)
    print(f"{counts['total']} episodes in {run}; {counts['skipped']} skipped (error or no hypothesis); {n} considered;"
          f" this script's NE/SR/exact/nDTW of the chosen path differ from metrics_per_repeat[0] in"
          f" {mismatched} of {checked}")
    print(f"written hypotheses per episode: mean {sum(len(p['goal']) for p in eps) / n:.1f}")
    sr0 = sum(p["sr"][p["chosen"]] for p in eps)
    ex0 = sum(p["exact"][p["chosen"]] for p in eps)
    nd0 = sum(p["ndtw"][p["chosen"]] for p in eps) / n
    print(f"\n== baseline (repeat 0): SR {sr0} ({sr0 / n:.2%}), exact goal {ex0} ({ex0 / n:.2%}), nDTW {nd0:.4f}")
    csr = sum(any(p["sr"]) and not p["sr"][p["chosen"]] for p in eps)
    cex = sum(any(p["exact"]) and not p["exact"][p["chosen"]] for p in eps)
    print(f"ceiling: a written hypothesis succeeds but the chosen fails: {csr} ({csr / n:.2%});"
          f" a written one ends on the reference goal but the chosen does not: {cex} ({cex / n:.2%})")
    for mode in ("strict", "loose"):
        sub = [p for p in eps if p["groom"][mode]]
        a = sum(any(p["sr"]) and not p["sr"][p["chosen"]] for p in sub)
        b = sum(any(p["exact"]) and not p["exact"][p["chosen"]] for p in sub)
        print(f"  ... of them with a {mode} goal room: SR {a}, exact {b}")

    print("\n== signal statistics (all considered episodes)")
    for mode in ("strict", "loose"):
        sub = [p for p in eps if p["groom"][mode]]
        cls = Counter(p["groom"][mode] for p in sub)
        print(f"goal room ({mode}) parsed in {len(sub)} ({len(sub) / n:.1%}); classes: "
              + ", ".join(f"{k} {v}" for k, v in cls.most_common(8)))
        for kind in ("names", "objects"):
            rec = sum(p["scan_obj"].count(kind, p["ref_goal"], p["groom"][mode]) > 0 for p in sub)
            rec_ch = sum(p["scan_obj"].count(kind, p["goal"][p["chosen"]], p["groom"][mode]) > 0 for p in sub)
            named = [(p["sr"][h], p["exact"][h]) for p in sub for h in range(len(p["goal"]))
                     if p["scan_obj"].count(kind, p["goal"][h], p["groom"][mode]) > 0]
            unnamed = [(p["sr"][h], p["exact"][h]) for p in sub for h in range(len(p["goal"]))
                       if p["scan_obj"].count(kind, p["goal"][h], p["groom"][mode]) == 0]
            anyname = sum(any(p["scan_obj"].count(kind, g, p["groom"][mode]) > 0 for g in p["goal"]) for p in sub)
            print(f"  [{kind:7}] captions at the reference goal name it: {rec} ({rec / len(sub):.1%});"
                  f" at the chosen goal: {rec_ch} ({rec_ch / len(sub):.1%}); some written goal names it: {anyname}")
            print(f"            written goals naming it: {len(named)}, SR {sum(a for a, _ in named) / max(1, len(named)):.1%},"
                  f" exact {sum(b for _, b in named) / max(1, len(named)):.1%}; not naming it: {len(unnamed)},"
                  f" SR {sum(a for a, _ in unnamed) / max(1, len(unnamed)):.1%},"
                  f" exact {sum(b for _, b in unnamed) / max(1, len(unnamed)):.1%}")
    sub = [p for p in eps if p["sroom"]]
    cls = Counter(p["sroom"] for p in sub)
    print(f"start room parsed in {len(sub)} ({len(sub) / n:.1%}); classes: "
          + ", ".join(f"{k} {v}" for k, v in cls.most_common(8)))
    for kind in ("names", "objects"):
        at_start = sum(p["scan_obj"].count(kind, p["start"], p["sroom"]) > 0 for p in sub)
        diff = [p for p in sub if p["sroom"] != p["groom"]["loose"]]
        at_goal = sum(p["scan_obj"].count(kind, p["ref_goal"], p["sroom"]) > 0 for p in diff)
        at_chosen = sum(p["scan_obj"].count(kind, p["goal"][p["chosen"]], p["sroom"]) > 0 for p in diff)
        print(f"  [{kind:7}] captions at the start name it: {at_start} ({at_start / len(sub):.1%}); where it"
              f" differs from the loose goal room ({len(diff)}): at the reference goal {at_goal}"
              f" ({at_goal / max(1, len(diff)):.1%}), at the chosen goal {at_chosen} ({at_chosen / max(1, len(diff)):.1%})")

    order = sorted(scans)
    half = {sc: "AB"[i % 2] for i, sc in enumerate(order)}
    parts = {h: [p for p in eps if half[p["scan"]] == h] for h in "AB"}
    print(f"\nhalves by scan: A {len(parts['A'])} episodes ({len(order[0::2])} scans),"
          f" B {len(parts['B'])} ({len(order[1::2])} scans)")
    rows = []
    for mode in ("strict", "loose"):
        for kind in ("names", "objects"):
            for norm in ("frac", "sat", "rel"):
                for w in WS:
                    for v in VS:
                        ra = evaluate(parts["A"], (mode, kind), norm, w, v)
                        rb = evaluate(parts["B"], (mode, kind), norm, w, v)
                        rows.append(((mode, kind, norm, w, v), ra, rb))
    if tsv:
        with open(tsv, "w") as f:
            f.write("mode\tevidence\tnorm\tw\tv\t" + "\t".join(
                f"{h}_{x}" for h in "AB" for x in ("moves", "sr_gain", "sr_loss", "ex_gain", "ex_loss", "dndtw_sum")) + "\n")
            for key, ra, rb in rows:
                f.write("\t".join(map(str, key + ra + rb)) + "\n")

    def fmt(r, size):
        moves, sg, sl, eg, el, dn = r
        return (f"{moves:5} {sg:4} {sl:4} {sg - sl:+5} ({(sg - sl) / size:+.2%}) {eg:4} {el:4} {eg - el:+5}"
                f" ({(eg - el) / size:+.2%}) {dn / size:+.4f}")

    head = f"{'moves':>5} {'SR+':>4} {'SR-':>4} {'SRnet':>5} {'':10} {'ex+':>4} {'ex-':>4} {'exnet':>5} {'':10} {'dnDTW':>7}"
    na, nb = len(parts["A"]), len(parts["B"])
    print("\n== per variant: (w, v) chosen on A by SR net + exact net, its result on B")
    print(f"{'variant':24} {'w':>4} {'v':>4} | A: {head} | B: {head}")
    for mode in ("strict", "loose"):
        for kind in ("names", "objects"):
            for norm in ("frac", "sat", "rel"):
                cand = [r for r in rows if r[0][:3] == (mode, kind, norm)]
                key, ra, rb = max(cand, key=lambda r: (r[1][1] - r[1][2] + r[1][3] - r[1][4], -r[1][0]))
                print(f"{mode + ' ' + kind + ' ' + norm:24} {key[3]:4} {key[4]:4} | A: {fmt(ra, na)} | B: {fmt(rb, nb)}")
    best = max(rows, key=lambda r: (r[1][1] - r[1][2] + r[1][3] - r[1][4], -r[1][0]))
    mode, kind, norm = best[0][:3]
    print(f"\n== the best variant on A ({mode} {kind} {norm}), every (w, v), A and B")
    print(f"{'w':>4} {'v':>4} | A: {head} | B: {head}")
    for key, ra, rb in rows:
        if key[:3] == (mode, kind, norm):
            print(f"{key[3]:4} {key[4]:4} | A: {fmt(ra, na)} | B: {fmt(rb, nb)}")
    w, v = best[0][3:]
    print(f"\n== control: {mode} {kind} {norm} w={w} v={v}, but the evidence is for a wrong room (the next class)")
    print(f"{'':9} | A: {fmt(evaluate(parts['A'], (mode, kind, 'control'), norm, w, 0.0), na)}"
          f" | B: {fmt(evaluate(parts['B'], (mode, kind, 'control'), norm, w, 0.0), nb)}")
    print(f"\n== {mode} {kind} {norm} w={w} v={v} by goal room class, all train")
    print(f"{'class':9} {'eps':>5} | {head}")
    for cls in CLASSES:
        sub = [p for p in eps if p["groom"][mode] == cls]
        if sub:
            print(f"{cls:9} {len(sub):5} | {fmt(evaluate(sub, (mode, kind), norm, w, v), n)}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    tsv = None
    if "--tsv" in sys.argv:
        tsv = sys.argv[sys.argv.index("--tsv") + 1]
        args.remove(tsv)
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], tsv)
