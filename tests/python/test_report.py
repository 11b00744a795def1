"""scripts/report/report.py's grouping: the seeds of one experiment make one group, runs of another task
under the same name do not join it."""
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "report"))
import inputs as report_inputs  # noqa: E402


def write_run(directory, task, returns, quote='"'):
    directory.mkdir(parents=True)
    (directory / "config.toml").write_text("task = %s%s%s\nseed = 1\n" % (quote, task, quote))
    (directory / "metrics.jsonl").write_text(
        "".join(json.dumps({"iteration": k + 1, "mean_return": r}) + "\n"
                for k, r in enumerate(returns)))


def test_runs_of_one_name_and_two_tasks_are_two_groups(tmp_path):
    for seed in (1, 2):
        write_run(tmp_path / "risk_testbed" / "wang" / ("seed%d" % seed), "risky_bridge", [1, 2])
    write_run(tmp_path / "locomotion_rough" / "wang", "locomotion_rough", [5, 6])
    runs, _ = report_inputs.discover([str(tmp_path / "risk_testbed" / "wang"),
                                      str(tmp_path / "locomotion_rough")])
    groups = report_inputs.by_group(runs)
    assert sorted(groups) == ["wang (locomotion_rough)", "wang (risky_bridge)"]
    assert len(groups["wang (risky_bridge)"]) == 2


def test_seeds_of_one_task_stay_one_group(tmp_path):
    for seed in (1, 2, 3):  # older configs quote with ' (toml++ 3.3's writer)
        write_run(tmp_path / ("wang_seed%d" % seed), "risky_bridge", [1, 2], "'" if seed == 2 else '"')
    runs, _ = report_inputs.discover([str(tmp_path)])
    assert list(report_inputs.by_group(runs)) == ["wang"]


def test_the_kept_layout_names_runs_and_tables_by_method_and_seed(tmp_path):
    """results/EXPERIMENT/METHOD/seedN/: the run and its table three deep are found, named
    METHOD_seedN, and the seeds of a method are one group."""
    risk_row = {"beta": 0.0, "mean_return": 1.0, "algorithm": "dppo_wang"}
    for seed in (1, 2):
        seed_dir = tmp_path / "comparison" / "dppo_wang" / ("seed%d" % seed)
        write_run(seed_dir, "locomotion_rough", [1, 2])
        (seed_dir / "risk_table.json").write_text(json.dumps([risk_row]))
        (seed_dir / "eval").mkdir()  # a seed's own subfolders are not searched
        (seed_dir / "eval" / "it10.json").write_text(json.dumps([risk_row]))
    runs, tables = report_inputs.discover([str(tmp_path / "comparison")])
    assert sorted(r.name for r in runs) == ["dppo_wang_seed1", "dppo_wang_seed2"]
    assert sorted(t.name for t in tables) == ["dppo_wang_seed1", "dppo_wang_seed2"]
    assert list(report_inputs.by_group(runs)) == ["dppo_wang"]


def test_a_step_up_cell_without_an_approach_reading_is_left_out_of_the_figure(tmp_path):
    """Every robot of one beta stopped short of the point where the critic is read: that beta's
    CDF is missing at that height, the figure is still drawn."""
    import trials as report_figures
    approach = {"trials": 40, "quantiles": [1.0, 2.0, 3.0], "mean": 2.0, "risk_value": 1.8}
    rows = [dict({"step_height": h, "beta": b, "trials": 40, "refusal": 0.5, "failure": 0.5,
                  "success": 0.0, "fell": 0.0}, **({} if (h, b) == (0.41, 0.0) else
                                                   {"approach": approach}))
            for h in (0.27, 0.41) for b in (-1.5, 0.0, 1.5)]
    table = report_inputs.Table("run", str(tmp_path / "step_up.json"), "stepup", rows)
    assert report_figures.step_approach([table], str(tmp_path / "approach.png"))
    assert (tmp_path / "approach.png").stat().st_size > 0
