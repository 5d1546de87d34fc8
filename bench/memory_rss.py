#!/usr/bin/env python3
"""Peak and shared memory of every process of a TRAVEL run (the Performance issue's memory
check; not a timed test).

    python3 bench/memory_rss.py [--bin build/bin] [--interval 0.2] -- travel run ... [--mode services]

Runs the command and, every --interval seconds until it exits, reads for each live process
whose executable lies in --bin (the run's own processes, not other people's):
/proc/PID/status VmHWM (peak resident set) and VmRSS, /proc/PID/smaps_rollup Rss and Pss
(resident pages shared with k processes count 1/k in Pss), and from /proc/PID/smaps the Rss
and Pss of the GloVe vector file's mapping. Reported per process: the peak VmHWM seen, and the
other columns from the sample where its VmRSS was largest (a stopping process frees and
unmaps, so its last sample would understate them). Prints a Markdown table,
one row per process, and the GloVe mapping's Rss against Pss summed over processes: equal
sums mean nothing is shared; Pss sum == one process's Rss means one copy for all.
"""
import argparse
import os
import subprocess
import sys
import time


def read_kb(path, keys):
    out = {}
    try:
        with open(path) as f:
            for line in f:
                name, _, rest = line.partition(":")
                if name in keys:
                    out[name] = int(rest.split()[0])
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return out


def glove_mapping(pid, needle):
    rss = pss = 0
    inside = False
    try:
        with open(f"/proc/{pid}/smaps") as f:
            for line in f:
                first = line.split(maxsplit=1)[0]
                if "-" in first and not first.endswith(":"):
                    inside = needle in line
                elif inside and first == "Rss:":
                    rss += int(line.split()[1])
                elif inside and first == "Pss:":
                    pss += int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return rss, pss


def label(pid):
    try:
        args = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
    except (FileNotFoundError, ProcessLookupError):
        return None
    name = os.path.basename(args[0].decode())
    if name == "travel" and len(args) > 1:
        name += " " + args[1].decode()
    return name


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", default="build/bin")
    p.add_argument("--interval", type=float, default=0.2)
    p.add_argument("--glove", default="glove-6B-100d.bin", help="a substring of the word-vector file's path")
    p.add_argument("command", nargs=argparse.REMAINDER)
    a = p.parse_args()
    command = a.command[1:] if a.command[:1] == ["--"] else a.command
    bin_dir = os.path.realpath(a.bin)
    child = subprocess.Popen(command)
    seen = {}
    while True:
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                exe = os.path.realpath(f"/proc/{pid}/exe")
            except OSError:
                continue
            if os.path.dirname(exe) != bin_dir:
                continue
            status = read_kb(f"/proc/{pid}/status", {"VmHWM", "VmRSS"})
            rollup = read_kb(f"/proc/{pid}/smaps_rollup", {"Rss", "Pss"})
            glove = glove_mapping(pid, a.glove)
            name = seen.get(pid, {}).get("name") or label(pid)
            if status and rollup and glove is not None and name:
                sample = {"name": name, **status, **rollup, "glove_rss": glove[0], "glove_pss": glove[1]}
                # The sample with the most resident memory (a process unmaps and frees as it stops).
                if pid not in seen or sample["VmRSS"] >= seen[pid]["VmRSS"]:
                    hwm = max(sample["VmHWM"], seen.get(pid, {}).get("VmHWM", 0))
                    seen[pid] = {**sample, "VmHWM": hwm}
                else:
                    seen[pid]["VmHWM"] = max(seen[pid]["VmHWM"], sample["VmHWM"])
        if child.poll() is not None:
            break
        time.sleep(a.interval)
    mib = lambda kb: f"{kb / 1024:.1f}"
    print("| process | peak RSS (VmHWM) MiB | RSS at peak MiB | PSS at peak MiB | GloVe mapping RSS MiB | GloVe mapping PSS MiB |")
    print("|---|---|---|---|---|---|")
    rows = sorted(seen.values(), key=lambda r: r["name"])
    for r in rows:
        print(f"| {r['name']} | {mib(r['VmHWM'])} | {mib(r['VmRSS'])} | {mib(r['Pss'])} | {mib(r['glove_rss'])} | {mib(r['glove_pss'])} |")
    total = lambda k: sum(r[k] for r in rows)
    print(f"| **all {len(rows)}** | {mib(total('VmHWM'))} | {mib(total('VmRSS'))} | {mib(total('Pss'))} | "
          f"{mib(total('glove_rss'))} | {mib(total('glove_pss'))} |")
    sys.exit(child.returncode)


if __name__ == "__main__":
    main()
