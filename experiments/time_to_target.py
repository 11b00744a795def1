#!/usr/bin/env python3
"""Training wall time until a locomotion policy first meets the tracking target.

Reads RUN/metrics.jsonl and RUN/eval/beta0_it<N>.json (written by experiments/locomotion_flat.sh)
and prints, per evaluated checkpoint, the training time, samples, velocity error and
early-termination rate, then the first checkpoint meeting: lin_vel_error <= 0.2 m/s and
fall_rate <= 0.05.
    experiments/time_to_target.py RUN_DIR
"""
import json
import pathlib
import re
import sys

MAX_VELOCITY_ERROR, MAX_FALL_RATE = 0.2, 0.05


def main(run):
    run = pathlib.Path(run)
    metrics = {}
    for line in (run / "metrics.jsonl").read_text().splitlines():
        row = json.loads(line)
        metrics[row["iteration"]] = row
    evals = []
    for path in (run / "eval").glob("beta0_it*.json"):
        iteration = int(re.search(r"it(\d+)", path.name).group(1))
        evals.append((iteration, json.loads(path.read_text())[0]))
    evals.sort()
    first = None
    print(f"{'iteration':>9} {'train_s':>8} {'samples':>10} {'lin_vel_error':>13} {'fall_rate':>9}")
    for iteration, row in evals:
        m = metrics[iteration]
        met = row["lin_vel_error"] <= MAX_VELOCITY_ERROR and row["fall_rate"] <= MAX_FALL_RATE
        print(f"{iteration:>9} {m['elapsed_s']:>8.0f} {m['total_steps']:>10} "
              f"{row['lin_vel_error']:>13.3f} {row['fall_rate']:>9.3f}{'  target met' if met else ''}")
        if met and first is None:
            first = (iteration, m["elapsed_s"])
    if first is None:
        print("target not met by any evaluated checkpoint")
        return 1
    print(f"target first met at iteration {first[0]}: {first[1] / 60:.1f} min of training")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
