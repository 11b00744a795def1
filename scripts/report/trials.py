"""The figures of the quadruped's trials in `scripts/report/report.py` (tables of `dppo stepup` and
`dppo course`): the step-up against height, the critic along the approach and at its probes, the
course's outcomes per route. Each function saves one PNG and returns its caption, or None when
its inputs hold nothing to draw."""
import itertools
import math

from figures import band_plot, beta_colour, grid, plt, save  # noqa: E402


LINE_STYLES = ["-", "--", ":", "-."]  # one per table where several share a figure


def step_up(tables, path):
    tables = [t for t in tables if t.kind == "stepup"]
    if len({r["step_height"] for t in tables for r in t.rows}) < 2:
        return None
    # where height sweeps exist, only they: two-height tables (per checkpoint) would bury them
    sweeps = [t for t in tables if len({r["step_height"] for r in t.rows}) > 2]
    tables = sweeps or tables
    fig, axes = grid(3)
    for ax, outcome in zip(axes, ("refusal", "failure", "success")):
        for t, style in zip(tables, itertools.cycle(LINE_STYLES)):
            for beta in sorted({r["beta"] for r in t.rows}):
                pts = sorted((r["step_height"], r[outcome], r["trials"]) for r in t.rows
                             if r["beta"] == beta)
                xs = [100 * h for h, _, _ in pts]
                ps = [p for _, p, _ in pts]
                bands = [1.96 * math.sqrt(max(p * (1 - p), 0) / n) for _, p, n in pts]
                label = "beta %+g" % beta if len(tables) == 1 else "%s, beta %+g" % (t.name, beta)
                band_plot(ax, xs, ps, bands, label, style)
        ax.set_title(outcome)
        ax.set_xlabel("step height (cm)")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    save(fig, axes, path, 7, 90)
    return ("Step-up height sweep: share of trials refused, failed and succeeded per step height "
            "and beta (the tables with more than two heights, where there are any); the band is "
            "the binomial 95% interval.")


def step_approach(tables, path):
    """The critic 0.6 m before the step, per run: its values against height, and its CDF at the
    paper's 27 / 41 cm."""
    tables = [t for t in tables if t.kind == "stepup" and any("approach" in r for r in t.rows)]
    if not tables:
        return None
    panels = []
    for t in tables:
        heights = sorted({r["step_height"] for r in t.rows if "approach" in r})
        shown = sorted({min(heights, key=lambda h: abs(h - target)) for target in (0.27, 0.41)})
        panels.append((t, shown))
    fig, axes = grid(sum(1 + len(shown) for _, shown in panels))
    at = 0
    for t, shown in panels:
        values, cdfs = axes[at], axes[at + 1:at + 1 + len(shown)]
        at += 1 + len(shown)
        approach_panels(t, shown, values, cdfs)
    save(fig, axes, path, 6, 90)
    return ("The critic's value distribution with the base 0.6 m before the step, averaged over "
            "the trials level by level, per run: first, the risk value the policy optimises "
            "(solid) and the neutral mean (dotted) against step height; then the distribution as "
            "a CDF at the paper's heights with each beta's risk value (the paper's Figure 1, "
            "bottom). Red: risk-averse, blue: risk-seeking.")


def approach_panels(table, shown, values, cdfs):
    rows = [r for r in table.rows if "approach" in r]
    for beta in sorted({r["beta"] for r in rows}):
        cells = sorted((r for r in rows if r["beta"] == beta), key=lambda r: r["step_height"])
        xs = [100 * r["step_height"] for r in cells]
        colour = beta_colour(beta)
        values.plot(xs, [r["approach"]["risk_value"] for r in cells], color=colour, marker=".",
                    label="beta %+g: risk value" % beta)
        values.plot(xs, [r["approach"]["mean"] for r in cells], color=colour, linestyle=":")
        for ax, height in zip(cdfs, shown):
            # a beta whose robots all stopped short of the point has no reading at that height
            a = next((r["approach"] for r in cells if r["step_height"] == height), None)
            if a is None:
                continue
            q = a["quantiles"]
            ax.step(q, [(i + 0.5) / len(q) for i in range(len(q))], where="post", color=colour,
                    linewidth=1.0, label="beta %+g" % beta)
            ax.axvline(a["risk_value"], color=colour, linewidth=1.5)
            ax.set_title("%s: %g cm step" % (table.name, 100 * height), fontsize=9)
            ax.set_xlabel("return")
            ax.set_ylabel("tau")
    values.set_title("%s: critic 0.6 m before the step" % table.name, fontsize=9)
    values.set_xlabel("step height (cm)")
    values.set_ylabel("value")
    for ax in [values, *cdfs]:
        ax.grid(alpha=0.3)


def critic_probes(tables, path):
    """Calibration of the critic where the step-up trials read it (critic_probes): per run and
    step height, the share of realised returns at or below each predicted quantile against its
    level, one line per beta and probe."""
    cells = [(t, r) for t in tables if t.kind == "stepup" for r in t.rows if r.get("critic_probes")]
    keys = list(dict.fromkeys((t.name, r["step_height"]) for t, r in cells))
    if not keys:
        return None
    fig, axes = grid(len(keys), 4.2, 3.6)
    styles = {"0.5 m before": "-", "edge": "--", "engaged": ":", "1.0 m before": "-."}
    for ax, (name, height) in zip(axes, keys):
        for _, r in [(t, r) for t, r in cells if (t.name, r["step_height"]) == (name, height)]:
            for p in r["critic_probes"]:
                if p["name"] not in ("0.5 m before", "edge"):
                    continue
                ax.plot(p["levels"], p["observed"], color=beta_colour(r["beta"]),
                        linestyle=styles[p["name"]], linewidth=1.2,
                        label="beta %+g, %s (error %.2f, %d)" % (r["beta"], p["name"],
                                                               p["calibration_error"],
                                                               p["trials"]))
        ax.plot([0, 1], [0, 1], color="black", linewidth=0.6)
        ax.set_title("%s: %g cm step" % (name, 100 * height), fontsize=9)
        ax.set_xlabel("predicted quantile level tau")
        ax.set_ylabel("share of realised returns below")
        ax.set_xlim(0, 1), ax.set_ylim(0, 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=5)
    save(fig, axes, path, 0, 90)
    return ("The critic against the returns the trials then realised (training's reward and "
            "gamma; a trial that ends upright bootstraps from the critic's last quantiles): for "
            "the critic read with the base 0.5 m before the step's edge (solid) and at the edge "
            "(dashed), the share of realised returns at or below each predicted quantile. On the "
            "diagonal the critic is calibrated; above it at small tau the returns have a low "
            "mode (falls) the predicted distribution lacks. Red: risk-averse, blue: "
            "risk-seeking; error: mean |share - tau|; the count is the trials with that reading.")


COURSE_OUTCOMES = [  # stacked from the bottom: what the trial ended as
    ("success", "success", "tab:green"), ("refusal", "refusal", "tab:gray"),
    ("tried", "failure, standing", "tab:orange"), ("fell", "fell", "tab:red"),
]


def course(tables, path):
    """Per route, one stacked bar per beta: the shares of success, refusal, failure and fall."""
    tables = [t for t in tables if t.kind == "course"]
    rows = [(t.name, r) for t in tables for r in t.rows]  # bars grouped by table, then beta
    routes = list(dict.fromkeys(r["route"] for _, r in rows))
    if not routes:
        return None
    fig, axes = grid(len(routes), 3.6 if len(tables) == 1 else 5.0, 3.0)
    for ax, route in zip(axes, routes):
        named = [(n, r) for n, r in rows if r["route"] == route]
        cells = [r for _, r in named]
        labels = ["%+g" % r["beta"] if len(tables) == 1 else "%s\n%+g" % (n, r["beta"])
                  for n, r in named]
        shares = {"success": [r["success"] for r in cells], "refusal": [r["refusal"] for r in cells],
                  "fell": [r["fell"] for r in cells],
                  "tried": [r["failure"] - r["fell"] for r in cells]}
        bottom = [0.0] * len(cells)
        for key, label, colour in COURSE_OUTCOMES:
            ax.bar(labels, shares[key], bottom=bottom, color=colour, label=label)
            bottom = [b + v for b, v in zip(bottom, shares[key])]
        if len(tables) > 1:
            ax.tick_params(axis="x", labelsize=6)
        ax.set_title("%s (%d trials)" % (route, cells[0]["trials"]))
        ax.set_xlabel("beta (Wang: > 0 risk-averse)")
        ax.set_ylim(0, 1)
    save(fig, axes, path, 7, 90)
    return ("Obstacle course: robots sent along each route under a forward command at fixed beta; "
            "the share of trials that got across, refused (never engaged the obstacle), engaged "
            "without getting across, and fell.")
