#!/usr/bin/python3
"""The report in a real browser: scripts/report/report.py draws the committed risky_bridge results (ten
seeds: training curves and risk tables), two runs' step-up tables (kept apart) and an
obstacle-course table, after checking the risk sweep's common axis of the methods' betas; headless Chromium opens the page,
every figure must load (the page counts images whose naturalWidth > 0 after the load event) and a
screenshot must not be blank. Exits non-zero with the reason on failure.
    check_report_page.py SOURCE_DIR WORK_DIR"""
import json
import os
import re
import shutil
import subprocess
import sys

from PIL import Image


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def chromium(*args):
    binary = shutil.which("chromium") or fail("chromium not found (scripts/install-deps.sh)")
    command = [binary, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--virtual-time-budget=5000"] + list(args)
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def check_risk_axis(source):
    """Every method's betas on one axis: -1 most seeking, +1 most averse (hand-computed)."""
    sys.path.insert(0, os.path.join(source, "scripts", "report"))
    from figures import risk_aversion
    cases = [("dppo-wang", "wang", [-1.5, -0.5, 0.0, 0.5, 1.5], [-1, -1 / 3, 0, 1 / 3, 1]),
             ("dppo-cvar", "cvar", [0.1, 0.5, 1.0], [1, 5 / 9, 0]),
             ("ppo1", "neutral", [0.0, 0.5, 1.0, 2.0], [1, 0.5, 0, -1]),
             ("ppo2", "wang", [-0.25, 0.0, 0.25], [-1, 0, 1]),
             ("ppo", "neutral", [0.0], [0])]
    for algorithm, metric, betas, expected in cases:
        axis = risk_aversion([{"algorithm": algorithm, "metric": metric, "beta": b} for b in betas])
        got = [axis(b) for b in betas]
        if any(abs(g - e) > 1e-12 for g, e in zip(got, expected)):
            fail("risk axis of %s: %s, expected %s" % (algorithm, got, expected))


def main(source, work):
    check_risk_axis(source)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # two runs' step-up tables (each named by its directory), with the critic's approach values
    step_ups = []
    for run in ("first_run", "second_run"):
        os.makedirs(os.path.join(work, run))
        step_ups.append(os.path.join(work, run, "step_up.json"))
        json.dump([{"step_height": h, "beta": b, "trials": 40, "refusal": r,
                    "failure": 0.5 - r / 2, "success": 0.5 - r / 2, "fell": 0.1,
                    "approach": {"trials": 40, "quantiles": [1.0 - h, 2.0 - h, 3.0 - h],
                                 "mean": 2.0 - h, "risk_value": 2.0 - h - b / 3}}
                   for h in (0.27, 0.41) for b, r in ((-1.5, 0.0), (1.5, 0.6))],
                  open(step_ups[-1], "w"))
    course = os.path.join(work, "course.json")
    json.dump([{"route": route, "beta": b, "trials": 40, "refusal": r, "failure": 0.6 - r,
                "success": 0.4, "fell": 0.2 if r < 0.6 else 0.0, "mean_success_time_s": 5.0}
               for route in ("barrier", "pit") for b, r in ((-1.5, 0.0), (1.5, 0.6))],
              open(course, "w"))
    out = os.path.join(work, "report")
    subprocess.run(["/usr/bin/python3", os.path.join(source, "scripts", "report", "report.py"),
                    os.path.join(source, "results", "risk_testbed", "wang"), *step_ups, course,
                    "--out", out], check=True)
    page = "file://" + os.path.join(out, "index.html")
    for figure in ("training.png", "training_time.png", "risk_sweep.png", "step_up.png",
                   "step_approach.png", "course.png"):
        if not os.path.exists(os.path.join(out, figure)):
            fail("the report did not draw " + figure)

    dom = chromium("--dump-dom", page)
    if dom.returncode != 0:
        fail("chromium --dump-dom: " + dom.stderr[-2000:])
    total = re.search(r'data-images="(\d+)"', dom.stdout)
    loaded = re.search(r'data-images-loaded="(\d+)"', dom.stdout)
    if not total or not loaded:
        fail("the page's load script did not run: " + dom.stdout[:500])
    if int(total.group(1)) < 5 or loaded.group(1) != total.group(1):
        fail("%s of %s images loaded" % (loaded.group(1), total.group(1)))
    if any(t not in dom.stdout for t in ("Step-up", "Risk sweep table", "Obstacle course")):
        fail("the page lacks its tables")
    step_up_rows = re.findall(r"<tr><td>(first_run|second_run)</td>", dom.stdout)
    if sorted(step_up_rows) != ["first_run"] * 2 + ["second_run"] * 2:
        fail("the step-up table does not keep the runs apart: %s" % step_up_rows)

    shot = os.path.join(work, "screenshot.png")
    result = chromium("--screenshot=" + shot, "--window-size=1300,1800", page)
    if result.returncode != 0 or not os.path.exists(shot):
        fail("chromium --screenshot: " + result.stderr[-2000:])
    image = Image.open(shot).convert("RGB")
    colours = image.getcolors(maxcolors=1 << 20) or []
    if len(colours) < 50:
        fail("the screenshot is blank (%d colours)" % len(colours))
    print("ok: %s images loaded, screenshot %dx%d with %d colours" % (
        total.group(1), image.width, image.height, len(colours)))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
