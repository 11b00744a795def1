#!/usr/bin/python3
"""dppo's report: a self-contained HTML page (figures embedded) and the PNG figures, from training
runs and evaluation tables.
    scripts/report/report.py PATH... --out DIR [--title TITLE]
PATH: a run directory (metrics.jsonl), a directory of runs or results (searched two deep), a
`*.metrics.jsonl` file, or a table written by `dppo eval --out`, `dppo stepup --out`,
`dppo course --out`, `dppo calibrate --out` or `dppo navigate --out`. Runs and tables named alike
but for a seed suffix (`wang_seed3`) are one group: one curve, with a 95% confidence band across
its seeds."""
import argparse
import base64
import datetime
import html
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures  # noqa: E402
import navigation  # noqa: E402
import trials  # noqa: E402
from inputs import by_group, discover, mean_and_band  # noqa: E402


def cell(v):
    if isinstance(v, float):
        return "%.3f" % v
    return html.escape(str(v))


def html_table(header, rows):
    head = "".join("<th>%s</th>" % html.escape(h) for h in header)
    body = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % cell(v) for v in r) for r in rows)
    return "<table><tr>%s</tr>%s</table>" % (head, body)


def risk_summary(tables):
    """Per method and beta: the mean over its tables (seeds) of the reported columns."""
    columns = ["mean_return", "fall_rate", "lin_vel_error", "bridge_rate", "edge_rate"]
    risk = [t for t in tables if t.kind == "risk"]
    present = [c for c in columns if any(c in r for t in risk for r in t.rows)]
    rows = []
    for name, members in sorted(by_group(risk).items()):
        for beta in sorted({r["beta"] for t in members for r in t.rows}):
            line = [name, len(members), beta]
            for c in present:
                m, h = mean_and_band([r.get(c) for t in members for r in t.rows if r["beta"] == beta])
                line.append("" if m is None else ("%.3f" % m if not h else "%.3f &plusmn; %.3f" %
                                                  (m, h)))
            rows.append(line)
    if not rows:
        return ""
    head = "".join("<th>%s</th>" % h for h in ["method", "tables", "beta"] + present)
    body = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % (v if isinstance(v, str) else cell(v))
                                            for v in r) for r in rows)
    return "<h2>Risk sweep table</h2><table><tr>%s</tr>%s</table>" % (head, body)


def step_up_table(tables):
    """The paper's Table IV layout: per run and beta, refusal / failure / success at each height."""
    tables = [t for t in tables if t.kind == "stepup"]
    if not tables:
        return ""
    heights = sorted({r["step_height"] for t in tables for r in t.rows})
    header = ["run", "beta"] + ["%d cm %s" % (round(100 * h), o) for h in heights
                                for o in ("refusal", "failure", "success", "fell")]
    lines = []
    for t in tables:
        for beta in sorted({r["beta"] for r in t.rows}):
            line = [t.name, beta]
            for h in heights:
                match = [r for r in t.rows if r["beta"] == beta and r["step_height"] == h]
                line += [match[0][o] if match else "" for o in ("refusal", "failure", "success",
                                                                "fell")]
            lines.append(line)
    trials = sorted({r["trials"] for t in tables for r in t.rows})
    return "<h2>Step-up (trials per cell: %s)</h2>%s" % (
        ", ".join(map(str, trials)), html_table(header, lines))


def course_table(tables):
    """Per route and beta: the outcomes of the obstacle course's trials."""
    rows = [(t.group, r) for t in tables if t.kind == "course" for r in t.rows]
    if not rows:
        return ""
    columns = ["trials", "refusal", "failure", "success", "fell", "mean_success_time_s"]
    lines = [[group, r["route"], r["beta"]] + [r.get(c, "") for c in columns] for group, r in rows]
    return "<h2>Obstacle course</h2>%s" % html_table(["policy", "route", "beta"] + columns, lines)


def navigation_table(tables):
    """Per route and planner: the outcomes of the navigation trials."""
    rows = [(t.group, r) for t in tables if t.kind == "navigation" for r in t.rows]
    if not rows:
        return ""
    columns = ["trials", "reached", "reached_se", "fell", "stopped", "mean_time_s", "time_sd_s"]
    lines = [[group, r["route"].rsplit("/", 1)[-1], r["planner"]] + [r.get(c, "") for c in columns]
             for group, r in rows]
    return "<h2>Navigation</h2>%s" % html_table(["policy", "route", "planner"] + columns, lines)


def embed(path):
    with open(path, "rb") as f:
        return "data:image/png;base64," + base64.b64encode(f.read()).decode()


PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;max-width:1300px;margin:2em auto;color:#222}}
img{{max-width:100%;border:1px solid #ddd}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #ccc;padding:3px 8px;font-size:13px;text-align:right}}
figcaption{{color:#555;font-size:13px;margin-bottom:2em}}</style></head>
<body><h1>{title}</h1><p>Made by <code>scripts/report/report.py</code> on {date} from: {sources}</p>
{body}
<script>window.addEventListener("load", function () {{
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; ++i)
    if (images[i].complete && images[i].naturalWidth > 0) ++loaded;
  document.body.setAttribute("data-images", images.length);
  document.body.setAttribute("data-images-loaded", loaded);
}});</script></body></html>
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+")
    parser.add_argument("--out", required=True, help="directory for index.html and the PNGs")
    parser.add_argument("--title", default="dppo report")
    args = parser.parse_args()
    runs, tables = discover(args.paths)
    if not runs and not tables:
        raise SystemExit("report: no metrics.jsonl or evaluation table found under " +
                         " ".join(args.paths))
    os.makedirs(args.out, exist_ok=True)
    plan = [
        ("training.png", "Training", lambda p: figures.training(runs, p)),
        ("training_time.png", "Training over time",
         lambda p: figures.training(runs, p, "elapsed_s")),
        ("reward_terms.png", "Reward terms", lambda p: figures.reward_terms(runs, p)),
        ("critic_in_training.png", "The critic's calibration during training",
         lambda p: figures.critic_in_training(runs, p)),
        ("risk_sweep.png", "Risk sweep", lambda p: figures.risk_sweep(tables, p)),
        ("step_up.png", "Step-up height sweep", lambda p: trials.step_up(tables, p)),
        ("step_approach.png", "The critic before the step",
         lambda p: trials.step_approach(tables, p)),
        ("critic_probes.png", "The critic at the step against what followed",
         lambda p: trials.critic_probes(tables, p)),
        ("course.png", "Obstacle course", lambda p: trials.course(tables, p)),
        ("navigation.png", "Navigation: beta along the route",
         lambda p: navigation.navigation(tables, p)),
        ("calibration.png", "Calibration", lambda p: figures.calibration(tables, p)),
        ("value_distributions.png", "Value distributions",
         lambda p: figures.value_distributions(tables, p)),
    ]
    body = []
    for name, heading, draw in plan:
        path = os.path.join(args.out, name)
        caption = draw(path)
        if caption is None:
            continue
        body.append('<h2>%s</h2><figure><img src="%s" alt="%s"><figcaption>%s</figcaption>'
                    "</figure>" % (heading, embed(path), name, html.escape(caption)))
        print("wrote", path)
    body.append(risk_summary(tables))
    body.append(step_up_table(tables))
    body.append(course_table(tables))
    body.append(navigation_table(tables))
    sources = ", ".join(html.escape(p) for p in args.paths)
    page = PAGE.format(title=html.escape(args.title), body="\n".join(body), sources=sources,
                       date=datetime.date.today().isoformat())
    index = os.path.join(args.out, "index.html")
    with open(index + ".tmp", "w") as f:
        f.write(page)
    os.replace(index + ".tmp", index)
    print("wrote", index)


if __name__ == "__main__":
    main()
