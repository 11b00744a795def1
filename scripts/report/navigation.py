"""The navigation figure of `scripts/report/report.py` (tables of `dppo navigate --out`): per route, the
outcomes per planner (reached with its binomial standard error, fell, stopped) and, along the
route, the beta each planner chose and the critic's lower tail the robots met."""
from figures import plt

OUTCOMES = [("reached", "reached the goal", "#2a9d8f"), ("stopped", "stopped (refused)", "#e9c46a"),
            ("fell", "fell", "#e76f51")]


def profile_line(ax, row, key, **style):
    profile = row["profile"]
    xs = [(k + 0.5) * profile["bin_m"] for k, v in enumerate(profile[key]) if v is not None]
    ys = [v for v in profile[key] if v is not None]
    ax.plot(xs, ys, **style)


def navigation(tables, path):
    named = [(t.name, r) for t in tables if t.kind == "navigation" for r in t.rows]
    rows = [r for _, r in named]
    routes = list(dict.fromkeys(r["route"] for r in rows))
    if not routes:
        return None
    fig, grid_axes = plt.subplots(len(routes), 2, figsize=(11, 3.4 * len(routes)), squeeze=False)
    for (outcome, trace), route in zip(grid_axes, routes):
        cells = [r for r in rows if r["route"] == route]
        sources = [n for n, r in named if r["route"] == route]
        # a route in several tables (a replication): each bar names its table and trials
        labels = [r["planner"] if len(set(sources)) == 1 else "%s\n%s (%d)" % (r["planner"], n, r["trials"])
                  for n, r in zip(sources, cells)]
        bottom = [0.0] * len(cells)
        for key, label, colour in OUTCOMES:
            outcome.bar(labels, [r[key] for r in cells], bottom=bottom, color=colour, label=label)
            bottom = [b + r[key] for b, r in zip(bottom, cells)]
        outcome.errorbar(labels, [r["reached"] for r in cells],
                         yerr=[r["reached_se"] for r in cells], fmt="none", ecolor="black",
                         capsize=3)
        outcome.set_ylim(0, 1)
        outcome.tick_params(axis="x", labelsize=6 if len(set(sources)) > 1 else 7, rotation=30)
        name = route.rsplit("/", 1)[-1]
        trials = sorted(set(r["trials"] for r in cells))
        outcome.set_title("%s (%s trials per planner)" % (name, " or ".join(map(str, trials))),
                          fontsize=9)
        outcome.legend(fontsize=6, loc="upper left")
        tail = trace.twinx()
        for r, label in zip(cells, labels):
            profile_line(trace, r, "beta", label=label.replace("\n", " "))
        # the tail the critic planner's robots met (its own rule reads it), else the first's
        shown = next((r for r in cells if r["planner"].startswith("critic")), cells[0])
        profile_line(tail, shown, "tail", color="grey", linestyle=":")
        starts = [0.0] + shown["segment_ends_m"][:-1]
        for start, segment in zip(starts, shown["segments"]):
            trace.axvline(start, color="lightgrey", linewidth=0.8)
            trace.text(start + 0.1, 1.55, segment, fontsize=6, rotation=90, va="top")
        trace.set_ylim(-1.6, 1.6)
        trace.set_xlabel("m along the route")
        trace.set_ylabel("beta (> 0 averse)")
        tail.set_ylabel("dotted: CVaR 10%% of the critic (%s)" % shown["planner"], fontsize=7)
        trace.legend(fontsize=6, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return ("Navigation: robots sent along each route by the waypoint follower while a planner "
            "sets beta; left, the share that reached the goal (bar: binomial standard error), "
            "stopped or fell; right, the mean beta each planner chose along the route (segments "
            "start at the grey lines) and the critic's lower tail its robots met (dotted).")
