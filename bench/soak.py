#!/usr/bin/env python3
"""A soak: sample a long-running dppo process's memory, open files and threads every minute.

    bench/soak.py --pid PID --out soak.jsonl                  # a process that runs already
    bench/soak.py --out soak.jsonl -- build/dppo train ...    # start one and follow it
    bench/soak.py --summary soak.jsonl [--warmup-minutes 10]  # the slopes of a finished soak

Each line of the output: minutes since the first sample, VmRSS and VmHWM (MiB), open file
descriptors, threads. The summary fits a least-squares line to RSS after the warm-up (MiB per
hour) and prints the ranges of files and threads: a leak shows as a positive slope or a growing
count. Not part of the test suite (hours long); the numbers belong in performance.md.
"""
import argparse
import json
import os
import subprocess
import sys
import time


def sample(pid):
    fields = {}
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            key, _, value = line.partition(":")
            fields[key] = value.split()
    return {
        "rss_mib": int(fields["VmRSS"][0]) / 1024,
        "hwm_mib": int(fields["VmHWM"][0]) / 1024,
        "fds": len(os.listdir(f"/proc/{pid}/fd")),
        "threads": int(fields["Threads"][0]),
    }


def follow(pid, out, interval, alive):
    start = time.monotonic()
    with open(out, "a") as log:
        while alive():
            try:
                row = sample(pid)
            except (FileNotFoundError, ProcessLookupError, KeyError):
                break
            row["minutes"] = round((time.monotonic() - start) / 60, 3)
            log.write(json.dumps(row) + "\n")
            log.flush()
            time.sleep(interval)


def slope_per_hour(rows):
    xs = [r["minutes"] / 60 for r in rows]
    ys = [r["rss_mib"] for r in rows]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0


def summary(path, warmup):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    steady = [r for r in rows if r["minutes"] >= warmup]
    if len(steady) < 3:
        sys.exit(f"{path}: {len(steady)} samples after {warmup} min of warm-up; need at least 3")
    print(f"{path}: {len(rows)} samples over {rows[-1]['minutes']:.0f} min, "
          f"{len(steady)} after {warmup} min of warm-up")
    print(f"  RSS {steady[0]['rss_mib']:.1f} -> {steady[-1]['rss_mib']:.1f} MiB, "
          f"slope {slope_per_hour(steady):+.2f} MiB/h (least squares), peak {rows[-1]['hwm_mib']:.1f} MiB")
    for key in ("fds", "threads"):
        values = [r[key] for r in steady]
        print(f"  {key}: {min(values)}..{max(values)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pid", type=int)
    parser.add_argument("--out", default="soak.jsonl")
    parser.add_argument("--interval", type=float, default=60.0, help="seconds between samples")
    parser.add_argument("--summary", metavar="JSONL")
    parser.add_argument("--warmup-minutes", type=float, default=10.0)
    parser.add_argument("command", nargs="*")
    args = parser.parse_args()
    if args.summary:
        return summary(args.summary, args.warmup_minutes)
    if args.pid:
        follow(args.pid, args.out, args.interval, lambda: os.path.exists(f"/proc/{args.pid}"))
    elif args.command:
        child = subprocess.Popen(args.command)
        follow(child.pid, args.out, args.interval, lambda: child.poll() is None)
        sys.exit(child.wait())
    else:
        parser.error("give --pid, a command after --, or --summary")
    summary(args.out, args.warmup_minutes)


if __name__ == "__main__":
    main()
