#!/usr/bin/env python3
"""Golden results: the numbers the README and BENCHMARKS.md quote, pinned.

For each case (configs/paper.yaml and configs/local.yaml, on the paper's five scans and on all
of val seen; configs/r4r.yaml on R4R val seen, made by `travel data make-r4r`; configs/reverie.yaml
on REVERIE val seen, captions only and, as a labelled oracle, with the objects' names) this runs
`travel run` (in-process; the five-scan, R4R and REVERIE cases through the services too),
checks every reported number with tools/verify_metrics/verify_metrics.py (an implementation of
its own), and compares the summary numbers and a hash of every episode's chosen paths with
tests/golden/<case>.json. Any difference fails, printing the old and the new value.

    python3 tests/golden/golden.py --travel build/bin/travel [--data ../shared/data] [--update]

--update (after a deliberate change) rewrites the golden files, the README's results rows and
BENCHMARKS.md's "Golden results" section, so that all three change in one commit (with --cases,
only those cases' golden files). Without it, the README's rows and BENCHMARKS.md's tables are
also rendered from the golden files and compared with what the two files say (a hand edit of
either fails); --docs-only does only that, without running anything or needing the data. Exits
77 (skipped) where the R2R data is absent.
"""
import argparse
import datetime
import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GOLDEN_DIR = os.path.join(SOURCE, "tests", "golden")
FIVE = "8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF"
CASES = [
    # name, config, scans (None: all of val seen), modes, README label
    ("paper-five", "configs/paper.yaml", FIVE, ["in-process", "services"], "`configs/paper.yaml`: the paper's procedure"),
    ("paper-valseen", "configs/paper.yaml", None, ["in-process"], "`configs/paper.yaml`"),
    ("local-five", "configs/local.yaml", FIVE, ["in-process", "services"],
     "`configs/local.yaml` (default): all-node hypotheses, combined ranking"),
    ("local-valseen", "configs/local.yaml", None, ["in-process"], "`configs/local.yaml` (default)"),
    # R4R val seen, on a data root whose val seen and train are R4R's (r4r_root).
    ("r4r-valseen", "configs/r4r.yaml", None, ["in-process", "services"],
     "`configs/r4r.yaml` on **R4R** val seen: waypoint hypotheses"),
    # REVERIE val seen (reverie/REVERIE_val_seen.json), scored as REVERIE scores it.
    ("reverie-valseen", "configs/reverie.yaml", None, ["in-process", "services"],
     "`travel run --task reverie --config configs/reverie.yaml` (fitted on REVERIE train)"),
    ("reverie-oracle-valseen", "configs/reverie.yaml", None, ["in-process"],
     "oracle: the same with `--oracle-object-names` (reads the answer key; no comparison)"),
]
R4R_CASES = {"r4r-valseen"}
# The REVERIE cases' extra arguments of `travel run`, and the perception the README names.
REVERIE_CASES = {"reverie-valseen": (["--task", "reverie"], "captions + boxes, no names"),
                 "reverie-oracle-valseen": (["--task", "reverie", "--oracle-object-names"], "object names + captions + boxes")}
REVERIE_METRICS = ["rgs", "rgspl"]
# Published REVERIE results quoted beside ours (val unseen, which is not here): not measured.
REVERIE_ANCHORS = ["| DUET, supervised (val unseen) | pixels | 47.0 | – | 33.7 | 32.2 | – |",
                   "| MapGPT + GPT-4V, zero-shot (500-episode val-unseen subset) | pixels | 31.6 | – | 20.3 | – | – |",
                   "| NavGPT re-run, zero-shot | pixels | 19.2 | – | – | – | – |"]
METRICS = ["hypothesis_accuracy", "ndtw", "ndtw_std", "accuracy", "accuracy_std", "sr", "spl", "ne", "osr", "sdtw",
           "cls", "tl", "unreachable_on_map", "exact_goal"]
README_BEGIN, README_END = "<!-- golden results: begin -->", "<!-- golden results: end -->"
REVERIE_BEGIN, REVERIE_END = "<!-- golden reverie results: begin -->", "<!-- golden reverie results: end -->"
BENCH_BEGIN, BENCH_END = "<!-- golden tables: begin -->", "<!-- golden tables: end -->"


def run(travel, data, config, scans, mode, out, extra=()):
    command = [travel, "run", "--mode", mode, "--config", os.path.join(SOURCE, config), "--data", data,
               "--split", "val_seen", "--out", out, *extra]
    if scans:
        command += ["--scans", scans]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} exited {done.returncode}:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")


def r4r_root(travel, data, tmp):
    """A data root in `tmp` with R4R val seen and R4R train as its r2r/ files, linking the rest to `data`."""
    root = os.path.join(tmp, "r4r-root")
    if os.path.isdir(root):
        return root
    os.makedirs(os.path.join(root, "r2r"))
    for part in ("mp3d", "observations"):
        os.symlink(os.path.abspath(os.path.join(data, part)), os.path.join(root, part))
    for split in ("val_seen", "train"):
        command = [travel, "data", "make-r4r", "--data", data, "--split", split,
                   "--out", os.path.join(root, "r2r", f"R2R_{split}.json")]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(command)} exited {done.returncode}:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")
    return root


def chosen_paths_hash(out):
    """sha256 of every episode's chosen path per repeat (REVERIE's: and the object pointed at), in id order."""
    lines = []
    with open(os.path.join(out, "episodes.jsonl")) as f:
        for line in f:
            e = json.loads(line)
            hypotheses = e.get("hypotheses") or []
            paths = [hypotheses[k] if k >= 0 else None for k in (e.get("chosen_per_repeat") or [])]
            lines.append(e["id"] + "\t" + json.dumps(paths, separators=(",", ":")))
            if e.get("task") == "reverie":
                lines[-1] += f"\t{e.get('pointed_object', -1)}"
    return hashlib.sha256("\n".join(sorted(lines)).encode()).hexdigest()


def rounded(value):
    return float(f"{value:.12g}") if isinstance(value, float) else value


def record(out, config, scans):
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    reverie = s.get("task") == "reverie"
    extra = REVERIE_METRICS if reverie else []
    r = {
        "config": config, "split": "val_seen", "scans": scans.split(",") if scans else "all",
        "episodes": s["episodes"], "errors": s["errors"], "options_digest": s["options_digest"],
        "overall": {k: rounded(s["overall"][k]) for k in METRICS + extra},
        "per_scan": {scan: {k: rounded(m[k]) for k in ["episodes", "hypothesis_accuracy", "ndtw", "ndtw_std",
                                                         "accuracy", "accuracy_std", "sr", "spl", "ne", "osr", "tl"] + extra}
                     for scan, m in sorted(s["per_scan"].items())},
        "retrieval_precision_at_10": {k: rounded(v) for k, v in s["retrieval_precision_at_10"].items()},
        "chosen_paths_sha256": chosen_paths_hash(out),
    }
    if reverie:
        r["task"], r["oracle_object_names"] = "reverie", s["oracle_object_names"]
    return r


def differences(old, new, where=""):
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new)):
            out += differences(old.get(key), new.get(key), f"{where}.{key}" if where else key)
        return out
    if isinstance(old, float) and isinstance(new, float) and abs(old - new) <= 1e-9 * max(1.0, abs(old)):
        return []
    return [] if old == new else [f"{where}: golden {old}, now {new}"]


def pct(x):
    return f"{100 * x:.1f}"


def readme_rows(records):
    rows = ["| configuration | episodes | hypothesis accuracy | nDTW | accuracy | SR | SPL |",
            "|---|---|---|---|---|---|---|"]
    for name, _, scans, _, label in CASES:
        if name in REVERIE_CASES:
            continue
        r, o = records[name], records[name]["overall"]
        slice_ = f"five scans ({r['episodes']})" if scans else f"all ({r['episodes']:,})"
        if name in R4R_CASES:
            slice_ = f"R4R val seen ({r['episodes']:,})"
        rows.append(f"| {label} | {slice_} | {pct(o['hypothesis_accuracy'])} | {pct(o['ndtw'])} ± {pct(o['ndtw_std'])} | "
                    f"{pct(o['accuracy'])} ± {pct(o['accuracy_std'])} | {pct(o['sr'])} | {pct(o['spl'])} |")
    rows.append("| paper, SigLIP + GPT-4o (its Table 2) | five scans (105) | 65.7 | 88.9 | 57.5 | – | – |")
    return "\n".join(rows)


def reverie_rows(records):
    rows = ["| configuration | perception | SR | OSR | SPL | RGS | RGSPL |", "|---|---|---|---|---|---|---|"]
    for name, _, _, _, label in CASES:
        if name in REVERIE_CASES:
            o = records[name]["overall"]
            rows.append(f"| {label} | {REVERIE_CASES[name][1]} | {pct(o['sr'])} | {pct(o['osr'])} | {pct(o['spl'])} | "
                        f"{pct(o['rgs'])} | {pct(o['rgspl'])} |")
    return "\n".join(rows + REVERIE_ANCHORS)


def bench_tables(records, today=None):
    today = today or datetime.date.today().isoformat()
    text = [f"Written by `python3 tests/golden/golden.py --travel build/bin/travel --update` on {today}; "
            "`ctest` (cli.golden_results) fails on any difference. Percent, mean ± std over 3 repeats; NE, TL in metres.",
            "", "| case | episodes | hypothesis accuracy | nDTW | accuracy | NE | SR | OSR | SPL | SDTW | CLS | TL | exact goal | P@10 near goal / by name (pairs) |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, config, scans, modes, _ in CASES:
        if name in REVERIE_CASES:
            continue
        r, o, p = records[name], records[name]["overall"], records[name]["retrieval_precision_at_10"]
        text.append(f"| {name} (`{config}`, {' and '.join(modes)}) | {r['episodes']} | {pct(o['hypothesis_accuracy'])} | "
                    f"{pct(o['ndtw'])} ± {pct(o['ndtw_std'])} | {pct(o['accuracy'])} ± {pct(o['accuracy_std'])} | "
                    f"{o['ne']:.2f} | {pct(o['sr'])} | {pct(o['osr'])} | {pct(o['spl'])} | {pct(o['sdtw'])} | "
                    f"{pct(o['cls'])} | {o['tl']:.2f} | {pct(o['exact_goal'])} | {pct(p['near_goal'])} / "
                    f"{pct(p['by_name'])} ({p['pairs']}) |")
    text += ["", "REVERIE val seen, scored as REVERIE's eval_release.py scores it (`travel run --task reverie`):", "",
             "| case | episodes | SR | OSR | SPL | RGS | RGSPL | NE | nDTW | TL |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, config, _, modes, _ in CASES:
        if name in REVERIE_CASES:
            r, o = records[name], records[name]["overall"]
            text.append(f"| {name} (`{config}` {' '.join(REVERIE_CASES[name][0])}, {' and '.join(modes)}) | "
                        f"{r['episodes']} | {pct(o['sr'])} | {pct(o['osr'])} | {pct(o['spl'])} | {pct(o['rgs'])} | "
                        f"{pct(o['rgspl'])} | {o['ne']:.2f} | {pct(o['ndtw'])} | {o['tl']:.2f} |")
    for name in ("paper-five", "local-five"):
        text += ["", f"Per scan, {name}:", "", "| scan | hypothesis accuracy | nDTW | accuracy | SR | SPL |",
                 "|---|---|---|---|---|---|"]
        for scan, m in records[name]["per_scan"].items():
            text.append(f"| {scan} | {pct(m['hypothesis_accuracy'])} | {pct(m['ndtw'])} ± {pct(m['ndtw_std'])} | "
                        f"{pct(m['accuracy'])} ± {pct(m['accuracy_std'])} | {pct(m['sr'])} | {pct(m['spl'])} |")
    return "\n".join(text)


def between(path, begin, end):
    with open(path) as f:
        text = f.read()
    match = re.search(re.escape(begin) + r"\n(.*?)\n" + re.escape(end), text, re.S)
    if not match:
        raise SystemExit(f"{path} has no {begin} ... {end} block")
    return match.group(1)


def golden_records():
    records = {}
    for name, *_ in CASES:
        with open(os.path.join(GOLDEN_DIR, f"{name}.json")) as f:
            records[name] = json.load(f)
    return records


def docs_differences(records):
    """The README's rows and BENCHMARKS.md's tables against those rendered from `records`."""
    out = []
    readme = os.path.join(SOURCE, "README.md")
    bench = os.path.join(SOURCE, "BENCHMARKS.md")
    written = between(bench, BENCH_BEGIN, BENCH_END)
    date = re.search(r"--update` on (\d{4}-\d{2}-\d{2});", written)
    for path, found, expected in ((readme, between(readme, README_BEGIN, README_END), readme_rows(records)),
                                  (readme, between(readme, REVERIE_BEGIN, REVERIE_END), reverie_rows(records)),
                                  (bench, written, bench_tables(records, date.group(1) if date else "?"))):
        found_lines, expected_lines = found.split("\n"), expected.split("\n")
        for number, (have, want) in enumerate(zip(found_lines, expected_lines), 1):
            if have != want:
                out.append(f"{os.path.basename(path)}: golden block line {number} says\n  {have}\n"
                           f"the golden files say\n  {want}")
        if len(found_lines) != len(expected_lines):
            out.append(f"{os.path.basename(path)}: the golden block has {len(found_lines)} lines, "
                       f"the golden files give {len(expected_lines)}")
    return out


def replace_between(path, begin, end, body):
    with open(path) as f:
        text = f.read()
    pattern = re.compile(re.escape(begin) + r"\n.*?" + re.escape(end), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{path} has no {begin} ... {end} block")
    with open(path, "w") as f:
        f.write(pattern.sub(lambda _: begin + "\n" + body + "\n" + end, text))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--travel", help="the travel binary (needed unless --docs-only)")
    parser.add_argument("--data", default=os.environ.get("TRAVEL_DATA_ROOT", os.path.join(SOURCE, "..", "shared", "data")))
    parser.add_argument("--update", action="store_true")
    parser.add_argument("--docs-only", action="store_true",
                        help="only compare README.md's and BENCHMARKS.md's golden blocks with the golden files")
    parser.add_argument("--cases", default=",".join(c[0] for c in CASES), help="a subset, comma-separated")
    args = parser.parse_args()
    if args.docs_only:
        found = docs_differences(golden_records())
        for f in found:
            print(f)
        print("README.md and BENCHMARKS.md " + ("differ from the golden files" if found else "match the golden files"))
        return 1 if found else 0
    if not args.travel:
        parser.error("--travel is needed (unless --docs-only)")
    if not os.path.isfile(os.path.join(args.data, "r2r", "R2R_val_seen.json")):
        print(f"skipped: no R2R data at {args.data}")
        return 77
    failures, records = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, config, scans, modes, _ in CASES:
            if name not in args.cases.split(","):
                continue
            if name in REVERIE_CASES and not os.path.isfile(os.path.join(args.data, "reverie", "REVERIE_val_seen.json")):
                failures.append(f"{name}: no REVERIE data at {args.data}/reverie (README \"REVERIE\" says where it comes from)")
                continue
            outputs = []
            data = r4r_root(args.travel, args.data, tmp) if name in R4R_CASES else args.data
            for mode in modes:
                out = os.path.join(tmp, f"{name}-{mode}")
                run(args.travel, data, config, scans, mode, out, REVERIE_CASES.get(name, ([], ""))[0])
                check = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "verify_metrics", "verify_metrics.py"),
                                        out, data], capture_output=True, text=True)
                if check.returncode != 0:
                    failures.append(f"{name} ({mode}): the independent check disagrees:\n{check.stdout}")
                if name in REVERIE_CASES:  # predictions.json as REVERIE's eval_release.py reads and scores it
                    check = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "verify_metrics",
                                                                         "check_reverie_submission.py"),
                                            os.path.join(out, "predictions.json"), data, "--run", out],
                                           capture_output=True, text=True)
                    if check.returncode != 0:
                        failures.append(f"{name} ({mode}): predictions.json is no REVERIE submission:\n{check.stdout}")
                outputs.append(record(out, config, scans))
                if name in R4R_CASES:
                    outputs[-1]["data"] = "R4R val seen and train (travel data make-r4r)"
            for mode, other in zip(modes[1:], outputs[1:]):
                failures += [f"{name}: {mode} differs from in-process: {d}" for d in differences(outputs[0], other)]
            records[name] = outputs[0]
            golden_file = os.path.join(GOLDEN_DIR, f"{name}.json")
            if args.update:
                with open(golden_file, "w") as f:
                    json.dump(records[name], f, indent=1, sort_keys=True)
                    f.write("\n")
                continue
            if not os.path.exists(golden_file):
                failures.append(f"{name}: no {golden_file} (python3 tests/golden/golden.py --update writes it)")
                continue
            with open(golden_file) as f:
                found = differences(json.load(f), records[name])
            failures += [f"{name}: {d}" for d in found]
            print(f"{name}: {'as golden' if not found else f'{len(found)} differences'} "
                  f"(SR {pct(records[name]['overall']['sr'])}, nDTW {pct(records[name]['overall']['ndtw'])})")
    if args.update and len(records) != len(CASES):
        print("updated tests/golden/ for " + ", ".join(sorted(records)) + " (README.md and BENCHMARKS.md need every case)")
    elif args.update:
        replace_between(os.path.join(SOURCE, "README.md"), README_BEGIN, README_END, readme_rows(records))
        replace_between(os.path.join(SOURCE, "README.md"), REVERIE_BEGIN, REVERIE_END, reverie_rows(records))
        replace_between(os.path.join(SOURCE, "BENCHMARKS.md"), BENCH_BEGIN, BENCH_END, bench_tables(records))
        print("updated tests/golden/*.json, README.md and BENCHMARKS.md")
    else:
        failures += docs_differences(golden_records())
    for f in failures:
        print(f)
    if failures:
        print("a deliberate change: python3 tests/golden/golden.py --travel build/bin/travel --update, "
              "and commit the golden files, README.md and BENCHMARKS.md together")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
