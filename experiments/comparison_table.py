"""Experiment A's table and learning curves from results/comparison/TERRAIN (written by
experiments/algorithm_comparison.sh): for each method, the evaluation of the last checkpoint of
each seed (deterministic actions at the neutral beta, the original reward) as mean, standard
deviation and range over seeds, and the evaluation return against samples.
    python3 experiments/comparison_table.py results/comparison/flat
Writes table.md, table.json and curves.png into that directory and prints the table."""
import json
import pathlib
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = [("mean_return", "return"), ("lin_vel_error", "lin. vel. error (m/s)"),
           ("fall_rate", "falls")]


def evaluations(seed_dir):
    """{iteration: row at the neutral beta} of one seed's eval/itN.json files."""
    out = {}
    for path in (seed_dir / "eval").glob("it*.json"):
        rows = json.loads(path.read_text())
        if rows:
            out[int(path.stem[2:])] = rows[0]
    return out


def samples_per_iteration(seed_dir):
    rows = [json.loads(l) for l in (seed_dir / "metrics.jsonl").read_text().splitlines() if l]
    last = rows[-1]
    return last["total_steps"] / last["iteration"], last


def spread(values):
    if not values:
        return {}
    return {"mean": statistics.fmean(values), "std": statistics.stdev(values) if len(values) > 1
            else 0.0, "min": min(values), "max": max(values), "n": len(values)}


def summarise(root):
    table, curves = {}, {}
    for method_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        finals, hours, budget = {c: [] for c, _ in COLUMNS}, [], None
        for seed_dir in sorted(method_dir.glob("seed*")):
            evals = evaluations(seed_dir)
            if not evals or not (seed_dir / "metrics.jsonl").exists():
                continue
            per_iteration, last = samples_per_iteration(seed_dir)
            final = evals[max(evals)]
            for column, _ in COLUMNS:
                finals[column].append(final[column])
            hours.append(last["elapsed_s"] / 3600)
            budget = max(evals) * per_iteration
            curves.setdefault(method_dir.name, []).append(
                sorted((it * per_iteration, row["mean_return"]) for it, row in evals.items()))
        if hours:
            table[method_dir.name] = {"samples": budget, "training_hours": spread(hours),
                                      **{c: spread(v) for c, v in finals.items()}}
    return table, curves


def markdown(table):
    head = "| method | seeds | samples | " + " | ".join(name for _, name in COLUMNS) + " |"
    lines = [head, "|" + " --- |" * (3 + len(COLUMNS))]
    for method, row in table.items():
        cells = [f"{row[c]['mean']:.3f} ± {row[c]['std']:.3f} [{row[c]['min']:.3f}, "
                 f"{row[c]['max']:.3f}]" for c, _ in COLUMNS]
        lines.append(f"| {method} | {row['mean_return']['n']} | {row['samples']:.3g} | " +
                     " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot(curves, path):
    fig, ax = plt.subplots(figsize=(6, 4))
    for method, seeds in curves.items():
        for i, curve in enumerate(seeds):
            x, y = zip(*curve)
            ax.plot(x, y, marker="o", ms=3, color=f"C{list(curves).index(method)}",
                    label=method if i == 0 else None, alpha=0.8)
    ax.set_xlabel("samples")
    ax.set_ylabel("evaluation return (neutral beta)")
    ax.set_title("Experiment A: algorithms at one sample budget (one line per seed)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    root = pathlib.Path(sys.argv[1])
    table, curves = summarise(root)
    (root / "table.json").write_text(json.dumps(table, indent=2) + "\n")
    text = markdown(table)
    (root / "table.md").write_text(text)
    if curves:
        plot(curves, root / "curves.png")
    print(text, end="")


if __name__ == "__main__":
    main()
