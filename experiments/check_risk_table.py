#!/usr/bin/env python3
"""Checks risk tables written by `dppo eval --out FILE.json` against the risky_bridge target:
bridge taken in >= 80% of episodes at the most seeking beta, <= 20% at the most averse one, and a
fall rate that does not rise from seeking to averse.
    experiments/check_risk_table.py TABLE.json [TABLE.json ...]"""
import json
import sys


def averse_order(rows):
    # wang: larger beta is more averse; cvar / var: smaller beta is more averse
    return sorted(rows, key=lambda r: r["beta"] if r["metric"] == "wang" else -r["beta"])


def check(path):
    rows = averse_order(json.load(open(path)))
    falls = [r["fall_rate"] for r in rows]
    bridge = [r["bridge_rate"] for r in rows]
    seeking, averse = bridge[0], bridge[-1]
    monotone = all(b <= a + 1e-9 for a, b in zip(falls, falls[1:]))
    ok = seeking is not None and seeking >= 0.8 and averse <= 0.2 and monotone
    print("%s: %s  bridge %.3f -> %.3f, fall %s" % (
        path, "target met" if ok else "target NOT met", seeking, averse,
        " -> ".join("%.3f" % f for f in falls)))
    return ok


if __name__ == "__main__":
    results = [check(p) for p in sys.argv[1:]]
    print("%d of %d tables meet the target" % (sum(results), len(results)))
