"""What `scripts/report/report.py` reads: training runs (metrics.jsonl), risk-sweep tables (`dppo eval
--out`), step-up tables (`dppo stepup --out`), obstacle-course tables (`dppo course --out`) and calibration tables (`dppo calibrate --out`),
found in the paths given, and grouped so that the seeds of one experiment make one curve with a
confidence band."""
import json
import math
import os
import re

GENERIC_TABLE_NAMES = {"risk_table", "step_up", "calibration", "course"}
SEED_SUFFIX = re.compile(r"[_-]?(seed|s)\d+$")

# two-sided 95% Student-t quantiles by degrees of freedom (1.96 beyond the table)
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
       2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060,
       2.056, 2.052, 2.048, 2.045, 2.042]


def t95(n):
    return T95[n - 2] if 2 <= n <= len(T95) + 1 else 1.96


def mean_and_band(values):
    """Mean and the half-width of its 95% confidence interval (0 for a single value)."""
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return None, None
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, t95(n) * math.sqrt(var / n)


TASK_LINE = re.compile(r"""^task = ["']([^"']*)["']""", re.M)  # older configs: single quotes


def task_of(metrics_path):
    """The task of the run whose metrics these are (its config.toml beside them), or ''."""
    config = os.path.join(os.path.dirname(metrics_path), "config.toml")
    try:
        found = TASK_LINE.search(open(config).read())
    except OSError:
        return ""
    return found.group(1) if found else ""


class Run:
    """One training run: its metrics rows, its task and its group (its name without a seed
    suffix; with the task beside it where runs of one name train different tasks)."""

    def __init__(self, name, metrics_path):
        self.name = name
        self.path = metrics_path
        self.rows = [json.loads(line) for line in open(metrics_path) if line.strip()]
        self.task = task_of(metrics_path)
        self.group = group_of(name)


def separate_tasks(runs):
    """Runs named alike but of different tasks (risk_testbed/wang/seed1 and
    locomotion_rough/wang) are different groups: 'wang (risky_bridge)', 'wang (locomotion_rough)'."""
    tasks = {}
    for run in runs:
        if run.task:
            tasks.setdefault(run.group, set()).add(run.task)
    for run in runs:
        if len(tasks.get(run.group, ())) > 1:
            run.group = "%s (%s)" % (run.group, run.task or "unknown task")


class Table:
    """One evaluation table: kind is 'risk', 'stepup', 'course', 'calibration' or 'navigation'."""

    def __init__(self, name, path, kind, rows, distributions=()):
        self.name, self.path, self.kind, self.rows = name, path, kind, rows
        self.distributions = list(distributions)  # calibration: the critic at a few states
        self.group = group_of(name)
        if kind == "risk" and rows:
            self.method = rows[0].get("algorithm", self.group)


def group_of(name):
    """Runs and tables named alike but for a seed suffix (wang_seed3, rough_s2) form one group."""
    return SEED_SUFFIX.sub("", name)


def run_name(path):
    """A run directory's name; one named only by its seed (comparison/flat/dppo/seed1) takes its
    parent's name in front (dppo_seed1)."""
    path = os.path.normpath(path)
    name = os.path.basename(path)
    if not group_of(name):
        name = os.path.basename(os.path.dirname(path)) + "_" + name
    return name


def table_kind(rows):
    if not isinstance(rows, list) or not rows or not isinstance(rows[0], dict):
        return None
    keys = rows[0].keys()
    if "step_height" in keys and "refusal" in keys:
        return "stepup"
    if "route" in keys and "refusal" in keys:
        return "course"
    if "beta" in keys and "mean_return" in keys:
        return "risk"
    return None


def discover(paths):
    """Runs and tables under the given files and directories (directories searched two deep, and
    a seed's directory, METHOD/seedN, whatever its depth: results/EXPERIMENT/METHOD/seedN/)."""
    runs, tables = [], []

    def visit(path, depth):
        if os.path.isdir(path):
            metrics = os.path.join(path, "metrics.jsonl")
            if os.path.exists(metrics):
                runs.append(Run(run_name(path), metrics))
            if depth < 2 or not group_of(os.path.basename(os.path.normpath(path))):
                for entry in sorted(os.listdir(path)):
                    if entry != "metrics.jsonl":
                        visit(os.path.join(path, entry), depth + 1)
        elif path.endswith(".metrics.jsonl"):
            runs.append(Run(os.path.basename(path)[:-len(".metrics.jsonl")], path))
        elif path.endswith(".json"):
            try:
                rows = json.load(open(path))
            except (OSError, ValueError):
                return
            name = os.path.basename(path)[:-len(".json")]
            base, sampled = (name[:-len("_sampled")], "_sampled") if name.endswith("_sampled") \
                else (name, "")
            # the folder's name, or for a folder named by its seed (tall_steps/seed1) both
            folder = run_name(os.path.dirname(os.path.abspath(path)))
            if base in GENERIC_TABLE_NAMES:  # results/locomotion_rough/wang/course.json: wang
                name = folder + sampled
            elif name.startswith("calibrate_"):  # critic_calibration/NAME/calibrate_pit: NAME_pit
                name = folder + "_" + name[len("calibrate_"):]
            if isinstance(rows, dict) and "rows" in rows and "distributions" in rows:
                tables.append(Table(name, path, "calibration", rows["rows"],
                                    rows["distributions"]))
            elif isinstance(rows, dict) and rows.get("rows") and "planner" in rows["rows"][0]:
                tables.append(Table(name, path, "navigation", rows["rows"]))
            elif table_kind(rows):
                tables.append(Table(name, path, table_kind(rows), rows))

    for p in paths:
        if not os.path.exists(p):
            raise SystemExit("report: %s: no such file or directory" % p)
        visit(p, 0)
    separate_tasks(runs)
    return runs, tables


def by_group(items):
    groups = {}
    for item in items:
        groups.setdefault(item.group, []).append(item)
    return groups
