#!/usr/bin/env python3
"""Checks risk tables written by `dppo eval --out FILE.json` against the risky_bridge target:
bridge taken in >= 80% of episodes at the most seeking beta, <= 20% at the most averse one, and a
fall rate that does not rise from seeking to averse. The bridge is the route (`bridge_rate`: on
the edge strip before any gust); --column edge_rate judges by every touch of the strip instead
(what the earlier campaigns' bridge_rate counted: also a cautious walker a gust pushed there).
    experiments/check_risk_table.py [--column COLUMN] TABLE.json [TABLE.json ...]"""
import argparse
import json


def averse_order(rows):
    # wang: larger beta is more averse; cvar / var: smaller beta is more averse
    return sorted(rows, key=lambda r: r["beta"] if r["metric"] == "wang" else -r["beta"])


def check(path, column):
    rows = averse_order(json.load(open(path)))
    falls = [r["fall_rate"] for r in rows]
    bridge = [r.get(column) for r in rows]
    seeking, averse = bridge[0], bridge[-1]
    if seeking is None or averse is None:
        raise SystemExit("%s: no column '%s' in its rows" % (path, column))
    monotone = all(b <= a + 1e-9 for a, b in zip(falls, falls[1:]))
    ok = seeking >= 0.8 and averse <= 0.2 and monotone
    print("%s: %s  %s %.3f -> %.3f, fall %s" % (
        path, "target met" if ok else "target NOT met", column, seeking, averse,
        " -> ".join("%.3f" % f for f in falls)))
    return ok


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--column", default="bridge_rate")
    parser.add_argument("tables", nargs="+")
    args = parser.parse_args()
    results = [check(p, args.column) for p in args.tables]
    print("%d of %d tables meet the target" % (sum(results), len(results)))
