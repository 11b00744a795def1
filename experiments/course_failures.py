#!/usr/bin/python3
"""How the trials that did not get across ended (the critic issue's ramp stalls and the step-up's
refusals): per row of `dppo course` / `dppo stepup --out` tables, the failures and the refusals
that did not fall grouped by how they ended, with their share of the trials and mean forward
speed. A trial slower than 0.1 m/s over its whole duration "stood" (it never walked off), one
that went back faster than that "backed away"; the others are placed along the ramp (course) or by distance to the step (step-up).

    experiments/course_failures.py results/locomotion_rough/wang_alive2/course.json [...]
"""
import json
import sys

STOOD = 0.1  # m/s
COURSE_START_X = 1.5  # scenes.h CourseLayout::kStartX: end positions are from the scene's start
# m along the course (scenes.h CourseLayout) where the ramp's parts end
RAMP_ZONES = [(11.0, "before the ramp"), (15.0, "on the ramp"), (15.5, "on the platform"),
              (float("inf"), "past the goal line")]
STEP_X = 1.0  # scenes.h: the step-up scene's step is 1 m ahead of its start


def where(row, trial):
    x, y, _ = trial["end_position"]
    if trial["mean_speed"] < -STOOD:
        return "backed away"
    if trial["mean_speed"] < STOOD:
        return "stood"
    if "route" not in row:  # a step-up row
        return "within 0.5 m of the step" if x > STEP_X - 0.5 else "short of the step"
    if abs(y) > 4.5:
        return "off the course's side"
    if row["route"] != "ramp":
        return "x %.0f" % (x + COURSE_START_X)
    return next(name for end, name in RAMP_ZONES if x + COURSE_START_X < end)


def describe(row, trials):
    if trials is None:
        return "not logged"
    groups = {}
    for trial in trials:
        if not trial["fell"]:
            groups.setdefault(where(row, trial), []).append(trial["mean_speed"])
    return "; ".join(
        "%s %.3f (%.2f m/s)" % (name, len(speeds) / row["trials"], sum(speeds) / len(speeds))
        for name, speeds in sorted(groups.items())) or "-"


def main(paths):
    print("| table | cell | beta | refusal | how the refusals ended | failure | fell | how the "
          "failures that did not fall ended |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for path in paths:
        with open(path) as f:
            rows = json.load(f)
        for row in rows:
            if "failed_trials" not in row:
                sys.exit(f"{path}: no failed_trials (a table from before dppo logged them)")
            cell = row.get("route") or "%.2f m" % row["step_height"]
            print(f"| {path} | {cell} | {row['beta']:+.1f} | {row['refusal']:.3f} | "
                  f"{describe(row, row.get('refused_trials'))} | {row['failure']:.3f} | "
                  f"{row['fell']:.3f} | {describe(row, row['failed_trials'])} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
