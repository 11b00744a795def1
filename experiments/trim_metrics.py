"""What results/ keeps of a run's metrics.jsonl: every 10th iteration (by number, so that an
already trimmed log stays as it is) and the last one; with --after N only the iterations past N
(a fine-tune's own rows, not those of the run it started from).
    python3 experiments/trim_metrics.py RUN/metrics.jsonl [--after N] > KEPT/metrics.jsonl"""
import argparse
import json

parser = argparse.ArgumentParser()
parser.add_argument("metrics")
parser.add_argument("--after", type=int, default=None)
args = parser.parse_args()
lines = [l for l in open(args.metrics) if l.strip()]
last = int(json.loads(lines[-1])["iteration"]) if lines else None
for line in lines:
    iteration = int(json.loads(line)["iteration"])
    if args.after is not None and iteration <= args.after:
        continue
    if iteration % 10 == 0 or iteration == last:
        print(line, end="")
