"""What results/ keeps of a run's metrics.jsonl: every 10th iteration (by number, so that an
already trimmed log stays as it is) and the last one.
    python3 experiments/trim_metrics.py RUN/metrics.jsonl > KEPT/metrics.jsonl"""
import json
import sys

lines = [l for l in open(sys.argv[1]) if l.strip()]
last = int(json.loads(lines[-1])["iteration"]) if lines else None
for line in lines:
    iteration = int(json.loads(line)["iteration"])
    if iteration % 10 == 0 or iteration == last:
        print(line, end="")
