#!/usr/bin/python3
"""The critic issue's targets, per fine-tune seed, from the step-up tables of
experiments/critic_training.sh (results/critic_training/VARIANT/seedN/step_up.json and
checkpoints/step_up_N.json) beside the start they were fine-tuned from:
    experiments/critic_training_table.py VARIANT [START_TABLE]
START_TABLE (the reference row): default results/critic_calibration/alive2_1575/step_up.json
(the fine-tunes' start, with its critic probes) or, without it,
results/locomotion_rough/wang_alive2/step_up.json; for a run from scratch, e.g. the shipped
policy's results/critic_calibration/shipped_wang/step_up.json.
Per table: at 41 cm the refusal / fell / success at beta -1.5 / 0 / +1.5, success at 27 cm, the
critic's calibration error 0.5 m before the 41 cm edge (beta 0) and the share of realised returns
below its 5% quantile there, and the averse premium (neutral mean minus the Wang +1.5 value, 0.6 m
before the edge) at 41 cm less that at 10 cm. Targets (the issue): averse refuses >= 0.6 and
seeking <= 0.1 at 41 cm, averse falls <= half the seeking's; seeking succeeds at 27 cm at least as
often as the others; calibration error <= 0.1; premium difference >= 0.5."""
import glob
import json
import os
import re
import sys

BETAS = (-1.5, 0.0, 1.5)


def cell(rows, height, beta):
    for r in rows:
        if abs(r["step_height"] - height) < 1e-6 and abs(r["beta"] - beta) < 1e-6:
            return r
    return None


def triple(rows, height, key):
    cells = [cell(rows, height, b) for b in BETAS]
    return " / ".join("-" if c is None else "%.3g" % c[key] for c in cells)


def probe(rows, height, beta, name):
    c = cell(rows, height, beta)
    for p in (c or {}).get("critic_probes", []):
        if p["name"] == name:
            k = min(range(len(p["levels"])), key=lambda i: abs(p["levels"][i] - 0.05))
            return "%.3f" % p["calibration_error"], "%.2f" % p["observed"][k]
    return "-", "-"


def premium(rows, height):
    c = cell(rows, height, 1.5)
    if not c or "approach" not in c:
        return None
    return c["approach"]["mean"] - c["approach"]["risk_value"]


def line(label, rows):
    error, below = probe(rows, 0.41, 0.0, "0.5 m before")
    high, low = premium(rows, 0.41), premium(rows, 0.10)
    gain = "-" if high is None or low is None else "%+.3f" % (high - low)
    return (f"| {label} | {triple(rows, 0.41, 'refusal')} | {triple(rows, 0.41, 'fell')} | "
            f"{triple(rows, 0.41, 'success')} | {triple(rows, 0.27, 'success')} | {error} | "
            f"{below} | {gain} |")


def main():
    variant = sys.argv[1] if len(sys.argv) > 1 else "tall_steps"
    start = sys.argv[2] if len(sys.argv) > 2 else next(
        p for p in ("results/critic_calibration/alive2_1575/step_up.json",
                    "results/locomotion_rough/wang_alive2/step_up.json") if os.path.exists(p))
    print("| policy | 41 cm refusal | 41 cm fell | 41 cm success | 27 cm success | "
          "calibration error, 41 cm, 0.5 m before | below q5% | premium 41 - 10 cm |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    label = "reference " + os.path.dirname(start).replace("results/", "")
    print(line(label, json.load(open(start))))
    for folder in sorted(glob.glob(f"results/critic_training/{variant}/seed*")):
        seed = os.path.basename(folder)
        tables = glob.glob(os.path.join(folder, "checkpoints", "step_up_*.json"))
        for path in sorted(tables, key=lambda p: int(re.findall(r"\d+", os.path.basename(p))[0])):
            iteration = re.findall(r"\d+", os.path.basename(path))[0]
            print(line(f"{seed}, {iteration}", json.load(open(path))))
        final = os.path.join(folder, "step_up.json")
        if os.path.exists(final):
            print(line(f"{seed}, final", json.load(open(final))))


if __name__ == "__main__":
    main()
