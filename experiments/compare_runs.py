#!/usr/bin/env python3
"""Compares two runs' metrics.jsonl row by row, ignoring wall-clock fields: the same seed must give
the same metrics before and after a change that claims not to change behaviour.
    experiments/compare_runs.py RUN_A RUN_B [--tolerance 1e-9]"""
import argparse
import json
import math

# wall-clock and CPU-time measures, which no change of behaviour keeps
TIMING = {"elapsed_s", "steps_per_s", "update_s", "collect_cores", "update_cores", "critic/seconds"}


def rows(run):
    return [json.loads(line) for line in open(run + "/metrics.jsonl")]


def same(a, b, tol):
    if a is None or b is None:
        return a is b
    return math.isclose(a, b, rel_tol=tol, abs_tol=tol)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--tolerance", type=float, default=1e-9)
    args = parser.parse_args()
    a, b = rows(args.a), rows(args.b)
    differences = 0
    if len(a) != len(b):
        print("iterations differ: %d vs %d" % (len(a), len(b)))
        differences += 1
    for i, (ra, rb) in enumerate(zip(a, b)):
        for key in sorted((set(ra) | set(rb)) - TIMING):
            if key not in ra or key not in rb or not same(ra[key], rb[key], args.tolerance):
                print("iteration %d, %s: %s vs %s" % (i + 1, key, ra.get(key), rb.get(key)))
                differences += 1
    fields = len(set(a[0]) - TIMING) if a else 0
    print("%d iterations x %d fields compared, %d differences" % (len(a), fields, differences))
    raise SystemExit(1 if differences else 0)


if __name__ == "__main__":
    main()
