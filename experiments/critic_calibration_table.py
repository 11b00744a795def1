#!/usr/bin/python3
"""The tables of docs/experiments/critic_at_the_step.md from results/critic_calibration/*/:
    experiments/critic_calibration_table.py [results/critic_calibration]
Per policy, step height and beta: the falls, and at each probe the trials that reached it, the
calibration error, the mean predicted and realised return, and the share of realised returns
below the predicted 5% quantile (0.05 if calibrated); then the averse premium (mean minus the
beta = +1.5 risk value, 0.6 m before the edge) per height; then `dppo calibrate` on training's
own pit and stairs_down tiles."""
import glob
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "results/critic_calibration"
for folder in sorted(glob.glob(os.path.join(root, "*"))):
    name = os.path.basename(folder)
    path = os.path.join(folder, "step_up.json")
    if not os.path.exists(path):
        continue
    rows = json.load(open(path))
    print(f"\n### {name}\n")
    print("| step | beta | fell | probe | trials | calibration error | predicted | realised "
          "| share below q5% |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        for p in r.get("critic_probes", []):
            if p["name"] == "engaged":
                continue
            k = min(range(len(p["levels"])), key=lambda i: abs(p["levels"][i] - 0.05))
            print(f"| {100 * r['step_height']:.0f} cm | {r['beta']:+g} | {r['fell']:.3f} | "
                  f"{p['name']} | {p['trials']} | {p['calibration_error']:.3f} | "
                  f"{p['mean_predicted']:.2f} | {p['mean_realised']:.2f} | {p['observed'][k]:.2f} |")
    premium = {r["step_height"]: r["approach"]["mean"] - r["approach"]["risk_value"]
               for r in rows if r["beta"] == 1.5 and "approach" in r}
    print("\naverse premium (mean - Wang(+1.5) value, 0.6 m before the edge): " +
          ", ".join(f"{100 * h:.0f} cm {v:.3f}" for h, v in sorted(premium.items())))
    for terrain in ("pit", "stairs_down"):
        for world in ("", "_randomized", "_sampled", "_randomized_sampled"):
            cal = os.path.join(folder, f"calibrate_{terrain}{world}.json")
            if not os.path.exists(cal):
                continue
            rows = json.load(open(cal))["rows"]  # one per beta and quantile level
            by_beta = {}
            for x in rows:
                by_beta.setdefault(x["beta"], []).append(x)
            print(f"\n`dppo calibrate` on {terrain} tiles, "
                  f"{'training' if 'randomized' in world else 'evaluation'} world, "
                  f"{'drawn' if 'sampled' in world else 'mean'} actions: " + "; ".join(
                      f"beta {b:+g}: error {xs[0]['calibration_error']:.3f}, share below "
                      f"q5% {min(xs, key=lambda x: abs(x['tau'] - 0.05))['observed']:.2f}, "
                      f"below the median {min(xs, key=lambda x: abs(x['tau'] - 0.5))['observed']:.2f}"
                      f" ({xs[0]['samples']} states)" for b, xs in sorted(by_beta.items())))
