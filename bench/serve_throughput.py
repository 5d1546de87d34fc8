#!/usr/bin/env python3
"""Requests per second and latency of `travel serve` on the five paper scans' val-seen
instructions (105 requests, embedded backends), in-process and in front of running services
(travel-launch on private ipc:// endpoints). Each request is one POST /v1/navigate from one of
CONCURRENCY client threads; every answer must be 200 with the path `travel run` chose for that
episode. Last, the services' per-request overhead: their median latency less the in-process
median of the same round. BENCHMARKS.md "travel serve".

    python3 bench/serve_throughput.py [--bin build/bin] [--data ../shared/data] [--scans A,B] [--concurrency 8] [--rounds 3]
    python3 bench/serve_throughput.py --data data/demo --scans "" --concurrency 1 --repeat 8   # the demo world, one at a time
"""
import argparse
import concurrent.futures
import http.client
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

FIVE = "8WUmhLawc2A,JeFG25nYj2p,mJXqzFtmKg4,r1Q1Z4BcV1o,sT4fr6TAbpF"


def start(command, prefix):
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    for line in process.stdout:
        if line.startswith(prefix):
            return process, line[len(prefix):].strip()
    raise SystemExit(f"{command[0]} did not print {prefix!r}")


def ask(port, episode):
    body = json.dumps({k: episode[k] for k in ("scan", "start", "instruction", "heading", "id")})
    started = time.perf_counter()
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=300)
    connection.request("POST", "/v1/navigate", body, {"Content-Type": "application/json"})
    response = connection.getresponse()
    answer = json.loads(response.read())
    return time.perf_counter() - started, response.status == 200 and answer["chosen"] == episode["chosen"]


def measure(port, episodes, concurrency):
    started = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(concurrency) as pool:
        results = list(pool.map(lambda e: ask(port, e), episodes))
    wall = time.perf_counter() - started
    latencies = sorted(r[0] for r in results)
    p99 = latencies[min(len(latencies) - 1, int(0.99 * len(latencies)))]
    return len(episodes) / wall, statistics.median(latencies), p99, all(r[1] for r in results)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", default="build/bin")
    parser.add_argument("--data", default="../shared/data")
    parser.add_argument("--scans", default=FIVE, help="comma separated; empty: every scan of val seen")
    parser.add_argument("--concurrency", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=1, help="ask each episode this many times per round")
    args = parser.parse_args()
    travel = os.path.join(args.bin, "travel")
    with tempfile.TemporaryDirectory() as tmp:
        selection = ["--scans", args.scans] if args.scans else []
        subprocess.run([travel, "run", "--data", args.data, "--out", os.path.join(tmp, "run")] + selection,
                       check=True, capture_output=True)
        episodes = [json.loads(line) for line in open(os.path.join(tmp, "run", "episodes.jsonl"))] * args.repeat
        config = os.path.join(tmp, "config.yaml")
        with open(config, "w") as f:
            f.write(f"data_root: {os.path.abspath(args.data)}\n")
        launcher, coordinator = start([os.path.join(args.bin, "travel-launch"), "--config", config, "--ipc-dir", tmp,
                                       "--log-dir", os.path.join(tmp, "logs"), "--bin-dir", args.bin],
                                      "ready coordinator=")
        rows = []
        try:
            for mode, extra in (("in-process", ["--in-process"]), ("services", ["--coordinator", coordinator])):
                server, url = start([travel, "serve", "--http", "127.0.0.1:0", "--config", config] + extra, "listening ")
                port = int(url.rsplit(":", 1)[1])
                try:
                    measure(port, episodes[:8], args.concurrency)  # warm: scenes loaded, caches read
                    for r in range(args.rounds):
                        rows.append((mode, r + 1) + measure(port, episodes, args.concurrency))
                finally:
                    server.terminate()
                    server.wait()
        finally:
            launcher.terminate()
            launcher.wait()
    print(f"| mode | round | requests/s | p50 ms | p99 ms | all as `travel run` |  ({len(episodes)} requests, "
          f"{args.concurrency} clients)")
    print("|---|---|---|---|---|---|")
    for mode, r, rps, p50, p99, same in rows:
        print(f"| {mode} | {r} | {rps:.1f} | {1000 * p50:.1f} | {1000 * p99:.1f} | {'yes' if same else 'NO'} |")
    local = {r: p50 for mode, r, _, p50, _, _ in rows if mode == "in-process"}
    overhead = [1000 * (p50 - local[r]) for mode, r, _, p50, _, _ in rows if mode == "services"]
    print(f"services' per-request overhead at p50, by round: {', '.join(f'{o:.1f} ms' for o in overhead)}; "
          f"median {statistics.median(overhead):.1f} ms")
    return 0 if all(row[-1] for row in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
