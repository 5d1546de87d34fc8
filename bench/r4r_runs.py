#!/usr/bin/env python3
"""R4R runs: the data roots `travel run` reads R4R from, and a small grid on R4R *train*.

A data root for R4R is the shared one with its r2r/ files replaced: R2R_<split>.json is the R4R
file `travel data make-r4r` wrote, and R2R_train.json (the length prior's counts, and the
train_trajectories map) is R2R train or R4R train (--prior). The grid runs `travel run` on a
fixed subset of R4R train (--scans scans, every --every-th path) for each configuration given
as YAML overrides of configs/local.yaml, and prints SR, nDTW, SDTW, CLS and hypothesis accuracy.
Never on val seen.

    python3 bench/r4r_runs.py root --data ../shared/data --r4r out/r4r/R2R_r4r_val_seen.json --split val_seen \
        --prior r2r --out out/r4r/root-val-seen
    python3 bench/r4r_runs.py grid --travel build/bin/travel --data ../shared/data --r4r-train out/r4r/R2R_r4r_train.json \
        --prior r4r --scans 6 --every 8 --trial 'waypoints 0' '{}' --trial 'waypoints 2' '{"method": {"waypoints": 2}}'
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

from tune_combined import to_yaml

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def make_root(data, files, out):
    """`files`: {split: path}; the rest of the root links to `data`."""
    os.makedirs(os.path.join(out, "r2r"), exist_ok=True)
    for part in ("mp3d", "observations"):
        link = os.path.join(out, part)
        if not os.path.lexists(link):
            os.symlink(os.path.abspath(os.path.join(data, part)), link)
    for split, path in files.items():
        link = os.path.join(out, "r2r", f"R2R_{split}.json")
        if os.path.lexists(link):
            os.remove(link)
        os.symlink(os.path.abspath(path), link)


def subset(r4r_train, scans, every, out_file):
    entries = json.load(open(r4r_train))
    order = sorted({e["scan"] for e in entries})
    keep = set(order[:: max(1, len(order) // scans)][:scans])
    picked = [e for e in entries if e["scan"] in keep][::every]
    json.dump(picked, open(out_file, "w"))
    return sorted(keep), len(picked), sum(len(e["instructions"]) for e in picked)


def merged(base, over):
    out = dict(base)
    for k, v in over.items():
        out[k] = merged(base.get(k, {}), v) if isinstance(v, dict) else v
    return out


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command", required=True)
    root = sub.add_parser("root")
    root.add_argument("--data", required=True)
    root.add_argument("--r4r", required=True, help="the R4R file of --split")
    root.add_argument("--split", required=True)
    root.add_argument("--prior", choices=["r2r", "r4r"], default="r2r")
    root.add_argument("--r4r-train", help="R4R train (with --prior r4r)")
    root.add_argument("--out", required=True)
    grid = sub.add_parser("grid")
    grid.add_argument("--travel", required=True)
    grid.add_argument("--data", required=True)
    grid.add_argument("--r4r-train", required=True)
    grid.add_argument("--prior", choices=["r2r", "r4r"], default="r4r")
    grid.add_argument("--scans", type=int, default=6)
    grid.add_argument("--every", type=int, default=8)
    grid.add_argument("--config", default=os.path.join(SOURCE, "configs", "local.yaml"))
    grid.add_argument("--trial", nargs=2, action="append", metavar=("NAME", "JSON"), required=True)
    args = parser.parse_args()
    if args.command == "root":
        train = os.path.join(args.data, "r2r", "R2R_train.json") if args.prior == "r2r" else args.r4r_train
        make_root(args.data, {args.split: args.r4r, "train": train}, args.out)
        return
    import yaml  # python3-yaml
    base = yaml.safe_load(open(args.config))
    work = tempfile.mkdtemp(prefix="r4r-grid-")
    tune = os.path.join(work, "R2R_tune.json")
    scans, paths, episodes = subset(args.r4r_train, args.scans, args.every, tune)
    train = os.path.join(args.data, "r2r", "R2R_train.json") if args.prior == "r2r" else args.r4r_train
    make_root(args.data, {"tune": tune, "train": train}, os.path.join(work, "root"))
    print(f"R4R train subset: scans {','.join(scans)}, {paths} paths, {episodes} episodes; prior {args.prior}")
    print("| trial | SR | nDTW | SDTW | CLS | hyp. acc. | TL | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, over in args.trial:
        config = os.path.join(work, "config.yaml")
        with open(config, "w") as f:
            f.write("\n".join(to_yaml(merged(base, json.loads(over)))) + "\n")
        out = os.path.join(work, "out")
        began = time.time()
        done = subprocess.run([args.travel, "run", "--config", config, "--data", os.path.join(work, "root"),
                               "--split", "tune", "--out", out], capture_output=True, text=True)
        wall = time.time() - began
        if done.returncode != 0:
            print(f"| {name} | failed: {done.stderr[-300:]} |")
            continue
        o = json.load(open(os.path.join(out, "summary.json")))["overall"]
        print(f"| {name} | {100 * o['sr']:.1f} | {100 * o['ndtw']:.1f} | {100 * o['sdtw']:.1f} | {100 * o['cls']:.1f} | "
              f"{100 * o['hypothesis_accuracy']:.1f} | {o['tl']:.2f} | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
