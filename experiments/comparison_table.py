"""Experiment A's table and figure from results/algorithm_comparison/TERRAIN (written by
experiments/algorithm_comparison.sh): for each method, the evaluation of the last checkpoint of
each seed (deterministic actions at the neutral beta, the original reward) as the mean over
seeds with its 95% confidence interval (Student t) and the range, beside the training return of
the last iteration, and the evaluation return of every checkpoint against samples and against
training time (mean and 95% band over seeds).
    python3 experiments/comparison_table.py results/algorithm_comparison/flat
Writes table.md, table.json and curves.png into that directory and prints the table."""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "scripts" / "report"))
from inputs import mean_and_band  # noqa: E402

# the evaluation's columns, and the training return (the stochastic policy's mean episode
# return in the last iteration that ended episodes, on the training reward): a view of each
# seed that does not depend on the evaluation protocol
COLUMNS = [("mean_return", "return"), ("lin_vel_error", "lin. vel. error (m/s)"),
           ("fall_rate", "falls"), ("train_return", "training return")]


def last_return(rows, iteration):
    """The training return at `iteration`: over the last 100 episodes where the run logged it
    (recent_return), else of the last row at or before `iteration` in which episodes ended (on
    flat ground episodes end together: some iterations end none, others only early falls)."""
    for key in ("recent_return", "mean_return"):
        for i in sorted((i for i in rows if i <= iteration), reverse=True):
            if rows[i].get(key) is not None:
                return rows[i][key]
    return float("nan")


def seed_results(seed_dir, suffix=""):
    """[(iteration, samples, training seconds, eval row)] of one seed, by iteration, from
    eval/itN{suffix}.json (suffix "_sampled": the evaluation with actions drawn as in training)."""
    rows = {int(r["iteration"]): r for r in map(json.loads, (seed_dir / "metrics.jsonl")
                                                .read_text().splitlines()) if r}
    out = []
    for path in (seed_dir / "eval").glob("it*%s.json" % suffix):
        number = path.stem[2:len(path.stem) - len(suffix)]
        if not number.isdigit():
            continue
        iteration, table = int(number), json.loads(path.read_text())
        if table and iteration in rows:
            row = rows[iteration]
            evaluation = dict(table[0], train_return=last_return(rows, iteration))
            out.append((iteration, row["total_steps"], row["elapsed_s"], evaluation))
    return sorted(out, key=lambda r: r[0])


def summary(values):
    mean, band = mean_and_band(values)
    return {"mean": mean, "ci95": band, "min": min(values), "max": max(values), "n": len(values)}


def summarise(root, suffix=""):
    table, curves = {}, {}
    for method_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        seeds = [seed_results(d, suffix) for d in sorted(method_dir.glob("seed*"))
                 if (d / "metrics.jsonl").exists() and (d / "eval").is_dir()]
        seeds = [s for s in seeds if s]
        if not seeds:
            continue
        finals = [s[-1] for s in seeds]
        table[method_dir.name] = {
            "iterations": [f[0] for f in finals], "samples": [f[1] for f in finals],
            "training_hours": summary([f[2] / 3600 for f in finals]),
            **{c: summary([f[3][c] for f in finals]) for c, _ in COLUMNS}}
        curves[method_dir.name] = seeds
    return table, curves


def markdown(table):
    head = "| method | seeds | samples | " + " | ".join(name for _, name in COLUMNS) + " |"
    lines = [head, "|" + " --- |" * (3 + len(COLUMNS))]
    for method, row in table.items():
        cells = [f"{row[c]['mean']:.3f} ± {row[c]['ci95']:.3f} [{row[c]['min']:.3f}, "
                 f"{row[c]['max']:.3f}]" for c, _ in COLUMNS]
        samples = "/".join(sorted({f"{s:.3g}" for s in row["samples"]}))
        lines.append(f"| {method} | {row['mean_return']['n']} | {samples} | " +
                     " | ".join(cells) + " |")
    note = ("\nmean ± 95% confidence half-width over seeds [min, max]; the last checkpoint of "
            "each seed, deterministic, neutral beta, original reward; training return: the "
            "mean return of the last 100 episodes (runs that log it) or of the last iteration's "
            "episodes (stochastic actions)\n")
    return "\n".join(lines) + "\n" + note


def band_plot(ax, seeds, x_of, color, label):
    """Mean and 95% band over seeds at the checkpoints all seeds have."""
    common = sorted(set.intersection(*({r[0] for r in s} for s in seeds)))
    xs, means, lows, highs = [], [], [], []
    for it in common:
        at = [next(r for r in s if r[0] == it) for s in seeds]
        mean, band = mean_and_band([r[3]["mean_return"] for r in at])
        xs.append(sum(x_of(r) for r in at) / len(at))
        means.append(mean)
        lows.append(mean - band)
        highs.append(mean + band)
    ax.plot(xs, means, marker="o", ms=3, color=color, label=f"{label} ({len(seeds)})")
    if len(seeds) > 1:
        ax.fill_between(xs, lows, highs, color=color, alpha=0.2)
    for s in seeds:  # each seed too: with 2-3 seeds the t band is wide
        ax.plot([x_of(r) for r in s], [r[3]["mean_return"] for r in s], color=color, lw=0.7,
                alpha=0.5)
    return [r[3]["mean_return"] for s in seeds for r in s]


def plot(curves, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    values = []
    for i, (method, seeds) in enumerate(curves.items()):
        values += band_plot(axes[0], seeds, lambda r: r[1], f"C{i}", method)
        band_plot(axes[1], seeds, lambda r: r[2] / 3600, f"C{i}", method)
    margin = 0.1 * (max(values) - min(values) + 1e-9)
    for ax in axes:  # the seeds' range; a band beyond it is clipped
        ax.set_ylim(min(values) - margin, max(values) + margin)
    axes[0].set_xlabel("samples")
    axes[1].set_xlabel("training time (h, this machine)")
    for ax in axes:
        ax.set_ylabel("evaluation return (neutral beta)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle("Experiment A: one sample budget; mean, 95% band and each of the n seeds")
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
    sampled, _ = summarise(root, "_sampled")
    if sampled:  # `STOCHASTIC=1 experiments/algorithm_comparison.sh eval`
        (root / "table_sampled.json").write_text(json.dumps(sampled, indent=2) + "\n")
        text = markdown(sampled).replace("deterministic, ", "actions drawn as in training, ")
        (root / "table_sampled.md").write_text(text)
        print("\nactions drawn as in training:\n" + text, end="")


if __name__ == "__main__":
    main()
