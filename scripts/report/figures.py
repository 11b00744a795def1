"""The figures of `scripts/report/report.py`, drawn with matplotlib: training curves (seeds of a group as
mean and 95% band), the risk sweep against beta (the paper's Figure 5), step-up heights and the
calibration reliability diagram. Each function saves one PNG and returns its caption, or None
when its inputs hold nothing to draw."""
import math

import matplotlib
import numpy

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from inputs import by_group, mean_and_band  # noqa: E402

TRAINING_PANELS = [
    ("mean_return", "episode return"), ("recent_return", "episode return, last 100 episodes"),
    ("mean_length", "episode length (steps)"),
    ("termination_rate", "early terminations"), ("episode/terrain_level", "terrain level"),
    ("value_loss", "value loss"), ("kl", "KL"), ("learning_rate", "learning rate"),
    ("steps_per_s", "samples / s"), ("action_std", "action noise std"),
]
RISK_PANELS = [
    ("mean_return", "return (original reward)"), ("fall_rate", "early terminations / falls"),
    ("lin_vel_error", "linear velocity error (m/s)"), ("bridge_rate", "bridge taken"),
    ("edge_rate", "on the edge strip (also when pushed)"),
]


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def seed_band(values):
    """Mean and band across a group's seeds: the 95% confidence interval from three seeds on;
    for two, half their range (a t-interval on two values is 12.7 standard errors wide and would
    flatten every other line of the figure)."""
    values = [v for v in values if finite(v)]
    if len(values) == 2:
        return (values[0] + values[1]) / 2, abs(values[0] - values[1]) / 2
    return mean_and_band(values)


def grid(count, width=4.2, height=3.0):
    cols = min(3, count)
    rows = (count + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    flat = [a for row in axes for a in row]
    for a in flat[count:]:
        a.set_visible(False)
    return fig, flat[:count]


def legend(ax, **options):
    """ax's legend, when something on it has a label"""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**options)


def save(fig, axes, path, legend_size, dpi):
    if axes and legend_size:
        legend(axes[0], fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def band_plot(ax, xs, means, bands, label, linestyle="-"):
    marker = "o" if len(xs) == 1 else None  # a single point (PPO's one beta) stays visible
    line, = ax.plot(xs, means, label=label, linestyle=linestyle, marker=marker)
    if any(b for b in bands):
        ax.fill_between(xs, [m - b for m, b in zip(means, bands)],
                        [m + b for m, b in zip(means, bands)], color=line.get_color(), alpha=0.2)


def group_curve(runs, key, x_key):
    """x values and the mean / band across the group's runs: at each iteration they share, or,
    over training time (minutes), on a common grid each run is interpolated to."""
    series = []
    for run in runs:
        pts = [(row[x_key], row[key]) for row in run.rows
               if finite(row.get(key)) and finite(row.get(x_key))]
        if pts:
            series.append(pts)
    if not series:
        return [], [], []
    if x_key == "iteration":
        by_x = {}
        for pts in series:
            for x, v in pts:
                by_x.setdefault(x, []).append(v)
        xs = sorted(by_x)
        stats = [seed_band(by_x[x]) for x in xs]
    else:
        end = min(pts[-1][0] for pts in series)
        start = max(pts[0][0] for pts in series)
        xs = list(numpy.linspace(start, end, 60)) if end > start else [start]
        values = [numpy.interp(xs, [p[0] for p in pts], [p[1] for p in pts]) for pts in series]
        stats = [seed_band([float(v[i]) for v in values]) for i in range(len(xs))]
        xs = [x / 60.0 for x in xs]
    return xs, [s[0] for s in stats], [s[1] for s in stats]


def group_curves(ax, groups, key, x_key):
    """One curve per group of runs, labelled with its run count."""
    for name, members in sorted(groups.items()):
        xs, means, bands = group_curve(members, key, x_key)
        if xs:
            band_plot(ax, xs, means, bands, "%s (%d)" % (name, len(members)))


def training(runs, path, x_key="iteration"):
    groups = by_group(runs)
    keys = [(k, t) for k, t in TRAINING_PANELS
            if any(finite(r.get(k)) for run in runs for r in run.rows)]
    if x_key != "iteration":
        keys = [(k, t) for k, t in keys if k in ("mean_return", "episode/terrain_level",
                                               "termination_rate")]
    if not keys:
        return None
    fig, axes = grid(len(keys))
    for ax, (key, title) in zip(axes, keys):
        group_curves(ax, groups, key, x_key)
        ax.set_title(title)
        ax.set_xlabel("iteration" if x_key == "iteration" else "training time (min)")
        ax.grid(alpha=0.3)
    save(fig, axes, path, 7, 90)
    seeds = ", ".join("%s: %d" % (g, len(m)) for g, m in sorted(groups.items()))
    return ("Training curves over %s; runs per group (%s); the band is the 95%% confidence "
            "interval of the mean across a group's runs (for two runs, half their range)." %
            ("iterations" if x_key == "iteration" else "wall-clock training time", seeds))


def reward_terms(runs, path):
    keys = sorted({k for run in runs for r in run.rows for k in r
                   if k.startswith("episode/reward/") and finite(r.get(k))})
    if not keys:
        return None
    fig, axes = grid(len(keys), 3.4, 2.5)
    for ax, key in zip(axes, keys):
        for name, members in sorted(by_group(runs).items()):
            xs, means, bands = group_curve(members, key, "iteration")
            if xs:
                band_plot(ax, xs, means, bands, name)
        ax.set_title(key[len("episode/reward/"):], fontsize=9)
        ax.grid(alpha=0.3)
    save(fig, axes, path, 6, 80)
    return "Per-term episode rewards over iterations (mean per episode)."


CRITIC_PANELS = [("critic/calibration_error", "calibration error (0 = calibrated)", None),
                 ("critic/below_q05", "returns below the predicted 5% quantile", 0.05),
                 ("critic/below_q01", "returns below the predicted 1% quantile", 0.01),
                 ("critic/terminal_below_q05", "falls (terminal states) below the 5% quantile", None)]


def critic_in_training(runs, path):
    """The critic's calibration on training's own episodes (critic/* of metrics.jsonl)."""
    panels = [p for p in CRITIC_PANELS if any(finite(r.get(p[0])) for run in runs for r in run.rows)]
    if not panels:
        return None
    fig, axes = grid(len(panels))
    for ax, (key, title, target) in zip(axes, panels):
        group_curves(ax, by_group(runs), key, "iteration")
        if target is not None:
            ax.axhline(target, color="black", linewidth=0.8, linestyle="--")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    save(fig, axes, path, 7, 90)
    return ("The critic against the returns its own training episodes realised: a sampled state's "
            "predicted quantiles resolved at its episode's end (a fall ends the return, a time-out "
            "bootstraps from the critic), over the last iterations' resolved states; dashed: what "
            "a calibrated critic gives.")


def row_band(row, key):
    """A table row's own 95% band for `key` (its standard error over evaluation episodes)."""
    se = row.get(key + "_se")
    return 1.96 * se if finite(se) else 0.0


def risk_aversion(rows):
    """A function putting a method's betas on one axis: -1 its most risk-seeking beta, +1 its most
    averse, 0 neutral, so that methods with different parameters share a panel as in the paper's
    Figure 5. The conventions are those of src/dppo/risk/distortion.cc and the PPO1 reward: Wang
    (also PPO2's Wang-distorted reward) is averse above 0; CVaR and VaR are neutral at 1 and more
    averse below; PPO1 scales the tracking reward, 1 = the original reward, smaller = more averse."""
    first = rows[0] if rows else {}
    below_one_is_averse = first.get("algorithm") == "ppo1" or first.get("metric") in ("cvar", "var")

    def deviation(beta):
        return 1.0 - beta if below_one_is_averse else beta

    scale = max((abs(deviation(r["beta"])) for r in rows), default=0.0) or 1.0
    return lambda beta: deviation(beta) / scale


def risk_sweep(tables, path):
    tables = [t for t in tables if t.kind == "risk"]
    keys = [(k, t) for k, t in RISK_PANELS
            if any(finite(r.get(k)) for tab in tables for r in tab.rows)]
    if not tables or not keys:
        return None
    fig, axes = grid(len(keys))
    for ax, (key, title) in zip(axes, keys):
        for name, members in sorted(by_group(tables).items()):
            axis = risk_aversion([r for t in members for r in t.rows])
            betas = sorted({r["beta"] for t in members for r in t.rows}, key=axis)
            means, bands = [], []
            for b in betas:
                rows = [r for t in members for r in t.rows if r["beta"] == b and finite(r.get(key))]
                if len(members) > 1:  # seeds: the band across them
                    m, h = seed_band([r[key] for r in rows])
                else:
                    m, h = (rows[0][key], row_band(rows[0], key)) if rows else (None, None)
                means.append(m)
                bands.append(h)
            keep = [i for i, m in enumerate(means) if m is not None]
            if keep:
                band_plot(ax, [axis(betas[i]) for i in keep], [means[i] for i in keep],
                          [bands[i] for i in keep], "%s (%d)" % (name, len(members)))
        ax.set_title(title)
        ax.set_xlabel("risk aversion (-1 most seeking, +1 most averse)")
        ax.grid(alpha=0.3)
    save(fig, axes, path, 7, 90)
    return ("Risk sweep: the deterministic policy at fixed beta, one line per method, each "
            "method's betas scaled to one axis (-1 its most risk-seeking beta, 0 neutral, +1 its "
            "most averse; Wang beta / 1.5, CVaR (1 - alpha) / 0.9, PPO1 (1 - beta), PPO2 "
            "beta / 0.25 with the default betas); the band is the 95% confidence interval across "
            "seeds (several tables of a method; for two, half their range) or across evaluation "
            "episodes (one table).")


def beta_colour(beta):
    """Red: risk-averse (Wang beta > 0), blue: risk-seeking, dark grey: neutral."""
    return "dimgray" if beta == 0 else plt.cm.coolwarm(0.5 + beta / 3.0)


def calibration(tables, path):
    tables = [t for t in tables if t.kind == "calibration"]
    if not tables:
        return None
    fig, axes = grid(len(tables))
    for ax, table in zip(axes, tables):
        for beta in sorted({r["beta"] for r in table.rows}):
            pts = sorted((r["tau"], r["observed"]) for r in table.rows if r["beta"] == beta)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=".", label="beta %+g" % beta)
        ax.plot([0, 1], [0, 1], color="grey", linestyle="--", linewidth=1)
        ax.set_title(table.name)
        ax.set_xlabel("quantile level tau")
        ax.set_ylabel("share of returns below the quantile")
        ax.grid(alpha=0.3)
        legend(ax, fontsize=7)
    save(fig, None, path, 0, 90)
    return ("Calibration: the share of realised discounted returns below each predicted quantile "
            "against its level; a calibrated critic lies on the diagonal. Calibration error "
            "(mean |share - tau|): " + "; ".join(
                "%s beta %+g: %.3f" % (t.name, r["beta"], r["calibration_error"])
                for t in tables for r in t.rows if r["tau"] == t.rows[0]["tau"]) + ".")


def value_distributions(tables, path):
    """The critic's quantiles at a state as a CDF, its mean and the risk value at each beta."""
    shots = [(t.name, d) for t in tables if t.kind == "calibration" for d in t.distributions]
    states = sorted({(name, d["step"]) for name, d in shots})
    if not states:
        return None
    fig, axes = grid(len(states))
    for ax, (name, step) in zip(axes, states):
        # each beta's own state (trajectories part after step 0) and its risk value
        for d in sorted((d for n, d in shots if n == name and d["step"] == step),
                        key=lambda d: d["beta"]):
            colour = beta_colour(d["beta"])
            q = d["quantiles"]
            ax.step(q, [(i + 0.5) / len(q) for i in range(len(q))], where="post", color=colour,
                    linewidth=1.0, alpha=0.8)
            ax.axvline(d["distorted"], color=colour, linewidth=1.5, label="beta %+g" % d["beta"])
            ax.axvline(d["mean"], color=colour, linestyle=":", linewidth=1.0)
        ax.set_title("%s, step %d" % (name, step), fontsize=9)
        ax.set_xlabel("return")
        ax.set_ylabel("tau")
        ax.grid(alpha=0.3)
    save(fig, axes, path, 6, 90)
    return ("The critic's value distribution (its quantiles as a CDF) at a step of the first "
            "evaluation episode, for each beta at the state that beta's policy reached (all "
            "start alike), with its risk-distorted value (solid line) and neutral mean (dotted): "
            "the paper's Figure 1, bottom. Red: risk-averse, blue: risk-seeking.")
