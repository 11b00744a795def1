#!/usr/bin/python3
"""The step-up and the course on the URDF's robot (experiments/anymal_c.sh eval) as Markdown: per
run and action mode, the 27 and 41 cm cells for beta -1.5 / 0 / +1.5, the course's routes, and
the paper's direction checked against the targets, and each rough run's risk sweep. Targets:
  at 41 cm the averse robot refuses >= 60% and >= 40 points more often than the seeking one;
  at 27 cm the seeking robot succeeds more often than the averse one;
  the averse robot falls less than the seeking one at both heights.
    experiments/anymal_c_table.py [RESULTS_DIR]     (default results/anymal_c)"""
import glob
import json
import os
import sys

from step_up_in_range_table import falls_below_q05, triple


# the step-up files of a run (step_up_1.0ms_NAME.json) by the actions they took
ACTIONS = {"mean": "mean", "drawn": "drawn", "mean160": "mean, 160 trials from seed 8"}


def cell(rows, height, beta, key):
    return next(r[key] for r in rows if abs(r["step_height"] - height) < 1e-9 and r["beta"] == beta)


def targets(rows):
    """(name, met, figures) for each target; seeking beta -1.5, averse +1.5"""
    seek, avert = -1.5, 1.5
    r41 = cell(rows, 0.41, avert, "refusal"), cell(rows, 0.41, seek, "refusal")
    s27 = cell(rows, 0.27, seek, "success"), cell(rows, 0.27, avert, "success")
    fell = [(cell(rows, h, avert, "fell"), cell(rows, h, seek, "fell")) for h in (0.27, 0.41)]
    return [
        ("41 cm: averse refuses >= 0.6", r41[0] >= 0.6, "%.3g" % r41[0]),
        ("41 cm: averse refuses >= 0.4 more than seeking", r41[0] - r41[1] >= 0.4,
         "%+.3g" % (r41[0] - r41[1])),
        ("27 cm: seeking succeeds more than averse", s27[0] > s27[1], "%.3g vs %.3g" % s27),
        ("averse falls less at 27 and 41 cm", all(a < s for a, s in fell),
         ", ".join("%.3g vs %.3g" % f for f in fell)),
    ]


def main(root):
    print("| run | actions | 27 cm refusal | 27 cm success | 27 cm fell | 41 cm refusal | "
          "41 cm success | 41 cm fell | falls below q05 at the 41 cm edge |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    found = []
    for path in sorted(glob.glob(os.path.join(root, "*", "*", "seed*", "step_up_1.0ms_*.json"))):
        run = os.path.relpath(os.path.dirname(path), root)
        actions = ACTIONS[os.path.basename(path)[len("step_up_1.0ms_"):-len(".json")]]
        rows = json.load(open(path))
        found.append((run, actions, rows))
        print("| %s | %s | %s |" % (run, actions, " | ".join(
            [triple(rows, h, k) for h in (0.27, 0.41) for k in ("refusal", "success", "fell")] +
            [falls_below_q05(rows, 0.41)])))
    print()
    print("| run | actions | target | met | figures |")
    print("| --- | --- | --- | --- | --- |")
    for run, actions, rows in found:
        for name, met, figures in targets(rows):
            print("| %s | %s | %s | %s | %s |" % (run, actions, name, "yes" if met else "no",
                                                  figures))
    print()
    print("| run | actions | route | refusal | success | fell |")
    print("| --- | --- | --- | --- | --- | --- |")
    for path in sorted(glob.glob(os.path.join(root, "*", "*", "seed*", "course_1.0ms_*.json"))):
        run = os.path.relpath(os.path.dirname(path), root)
        actions = path.rsplit("_", 1)[1][:-len(".json")]
        rows = json.load(open(path))
        for route in dict.fromkeys(r["route"] for r in rows):
            mine = sorted((r for r in rows if r["route"] == route), key=lambda r: r["beta"])
            print("| %s | %s | %s | %s |" % (run, actions, route, " | ".join(
                " / ".join("%.3g" % r[k] for r in mine) for k in ("refusal", "success", "fell"))))


def sweep_table(root):
    """each rough run's risk sweep (dppo eval, 200 episodes a beta, one robot per tile)"""
    print("| run | falls, beta -1.5 / -0.5 / 0 / 0.5 / 1.5 | unstable | velocity error at 0, m/s | "
          "return at 0 |")
    print("| --- | --- | --- | --- | --- |")
    for path in sorted(glob.glob(os.path.join(root, "rough", "*", "seed*", "risk_table.json"))):
        rows = sorted(json.load(open(path)), key=lambda r: r["beta"])
        at0 = next(r for r in rows if r["beta"] == 0)
        print("| %s | %s | %s | %.3g | %.3g |" % (
            os.path.relpath(os.path.dirname(path), root),
            " / ".join("%.3g" % r["fall_rate"] for r in rows),
            " / ".join("%.3g" % r["unstable"] for r in rows), at0["lin_vel_error"],
            at0["mean_return"]))


if __name__ == "__main__":
    results = sys.argv[1] if len(sys.argv) > 1 else "results/anymal_c"
    main(results)
    print()
    sweep_table(results)
