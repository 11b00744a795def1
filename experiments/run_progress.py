#!/usr/bin/env python3
"""Progress of a run over wall time, from its metrics.jsonl: for every STEP minutes of training
time, the iteration, samples, mean terrain level and mean episode return (averaged over the
iterations of that window).
    experiments/run_progress.py RUN_DIR [--step-minutes 15]"""
import argparse
import json
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run")
    parser.add_argument("--step-minutes", type=float, default=15.0)
    args = parser.parse_args()
    path = os.path.join(args.run, "metrics.jsonl")
    try:
        rows = [json.loads(line) for line in open(path) if line.strip()]
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    print("| training time | iteration | samples | terrain level | mean return |")
    print("|---|---|---|---|---|")
    window, edge = [], args.step_minutes
    for row in rows:
        window.append(row)
        minutes = row["elapsed_s"] / 60
        if minutes >= edge or row is rows[-1]:
            level = [r["episode/terrain_level"] for r in window if "episode/terrain_level" in r]
            ret = [r["mean_return"] for r in window if r.get("episodes", 0) > 0]
            mean = lambda xs: sum(xs) / len(xs) if xs else float("nan")
            print(f"| {minutes:.0f} min | {row['iteration']} | {row['total_steps'] / 1e6:.1f} M "
                  f"| {mean(level):.2f} | {mean(ret):.2f} |")
            window = []
            while edge <= minutes:
                edge += args.step_minutes


if __name__ == "__main__":
    main()
