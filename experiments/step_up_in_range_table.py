#!/usr/bin/python3
"""The step-up inside the command range (experiments/step_up_in_range.sh) as one Markdown table:
per policy, speed and actions, refusal / fell / success at 27 and 41 cm for beta -1.5 / 0 / +1.5,
and the share of falls below the critic's predicted 5% quantile at the edge, pooled over beta."""
import json
import os
import sys

def triple(rows, height, key):
    values = [r[key] for r in sorted(rows, key=lambda r: r["beta"]) if abs(r["step_height"] - height) < 1e-9]
    return " / ".join("%.3g" % v for v in values)


def falls_below_q05(rows, height):
    row = next(r for r in rows if abs(r["step_height"] - height) < 1e-9)
    for probe in row.get("critic_probes_pooled", []):
        if probe["name"] == "edge":
            for o in probe["by_outcome"]:
                if o["end"] == "fell":
                    return "%.2f (%d)" % (o["below_q05"], o["trials"])
    return "-"


def main(root):
    print("| policy | speed | actions | 27 cm refusal | 27 cm fell | 41 cm refusal | 41 cm fell | 41 cm success | falls below q05 at the 41 cm edge |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name in sorted(os.listdir(root)):
        for speed in ("1.0", "0.8"):
            for actions in ("mean", "drawn"):
                path = os.path.join(root, name, "%sms_%s.json" % (speed, actions))
                if not os.path.exists(path):
                    continue
                rows = json.load(open(path))
                print("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    name, speed, actions, triple(rows, 0.27, "refusal"), triple(rows, 0.27, "fell"),
                    triple(rows, 0.41, "refusal"), triple(rows, 0.41, "fell"),
                    triple(rows, 0.41, "success"), falls_below_q05(rows, 0.41)))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/step_up_in_range")
