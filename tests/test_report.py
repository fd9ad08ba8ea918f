"""The report command on a tiny real sweep: every figure and table, rebuildable from the
kept CSVs; its definitions on hand-made evaluation records; its metrics declared once; and
the turns it measures speeds at, read from the layouts without changing their worlds."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
from jobs import EAGER, train_py

from envs.layout import LayoutError, layout_digest, layout_to_dict, load_layout, parse_layout
from mdac.analysis import metrics
from mdac.analysis.metrics import METRICS, stable_episode
from mdac.analysis.statistics import mean_ci, mean_difference
from mdac.record.upgrade import shipped_turns

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ("reward.png", "steps.png", "success.png", "routes.png", "speed.png", "routes_speed.png")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The maze1_methods preset, shrunk: 2 methods x 2 speeds, 2 seeds batched per job
    (``python train.py -m ...``, its Hydra sweep in this process)."""
    out = tmp_path_factory.mktemp("sweep")
    train_py(
        "-m",
        "+experiment=maze1_methods",
        "seeds=2",
        "train.episodes=12",
        "eval.interval=3",
        f"hydra.sweep.dir={out}",
        "logger=wandb",
        *EAGER,
    )
    import wandb

    wandb.teardown()  # what the command's exit does: each job's run file written out
    return out


def run_report(*args) -> str:
    """``python -m mdac.report ARGS``, in this process (its entry point); what it printed."""
    from mdac.report import main

    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        main([str(a) for a in args])
    return printed.getvalue()


@pytest.fixture(scope="module")
def kept_report(sweep, tmp_path_factory):
    """``python -m mdac.report SWEEP --keep-runs --smooth 3`` once, for the tests that only
    read it: (its folder, its stdout). --keep-runs and --smooth change no table."""
    out = tmp_path_factory.mktemp("kept_report") / "report"
    return out, run_report(sweep, "--out", out, "--keep-runs", "--smooth", "3")


def test_the_experiment_preset_runs_one_job_per_method_and_speed(sweep):
    jobs = sorted(p.parent.relative_to(sweep).as_posix() for p in sweep.rglob("checkpoint.pt"))
    assert jobs == [f"maze1/{m}/v0_{v}/seeds0-1" for m in ("double_ddpg", "mdac") for v in (40, 60)]


def test_each_job_of_the_sweep_is_its_own_wandb_run_in_the_sweeps_group(sweep):
    runs = sorted(sweep.glob("maze1/*/v0_*/seeds0-1/wandb/offline-run-*/run-*.wandb"))
    assert len(runs) == 4  # one per job: each job finished its run, none merged
    for run in runs:
        data = run.read_bytes()
        assert b"maze1_methods" in data  # the group: the experiment's name
        assert b"seed1/train/return" in data and b"seed0/eval/success_rate" in data


def test_report_writes_every_figure_and_the_table(kept_report):
    out, stdout = kept_report
    assert "8 runs" in stdout
    for name in FIGURES:
        assert (out / name).stat().st_size > 10_000, name  # a real picture, not an empty axes
    table = (out / "results.md").read_text()
    for condition in (
        "double_ddpg, v0 = 40",
        "double_ddpg, v0 = 60",
        "mdac, v0 = 40",
        "mdac, v0 = 60",
    ):
        assert f"| {condition} | 2 |" in table
    results = json.loads((out / "results.json").read_text())
    assert len(results["conditions"]) == 4
    for row in results["conditions"]:
        assert row["seeds"] == [0, 1] and row["episodes"] == [12, 12]
        assert 0 <= row["stats"]["final_success"]["mean"] <= 1


def test_the_methods_are_compared_condition_by_condition_with_a_ci(kept_report):
    out, _ = kept_report
    table = (out / "results.md").read_text()
    assert "## Differences between methods" in table
    for v0 in (40, 60):
        assert f"| v0 = {v0} | mdac - double_ddpg |" in table
    results = json.loads((out / "results.json").read_text())
    means = {(r["method"], r["v0"]): r["stats"]["successes"]["mean"] for r in results["conditions"]}
    assert len(results["differences"]) == 2
    for row in results["differences"]:
        assert row["methods"] == ["mdac", "double_ddpg"]
        stat = row["stats"]["successes"]
        expected = means[("mdac", row["v0"])] - means[("double_ddpg", row["v0"])]
        assert stat["mean"] == pytest.approx(expected)
        assert stat["low"] <= stat["mean"] <= stat["high"]


def test_a_mean_difference_has_the_bootstrap_interval_of_both_seed_sets():
    stat = mean_difference([3.0, 4.0, 5.0, 6.0], [1.0, 1.0, 2.0, 2.0])
    assert stat["mean"] == pytest.approx(3.0)
    assert 1.5 <= stat["low"] < 3.0 < stat["high"] <= 4.5  # within the extreme resamples
    no_spread = mean_difference([2.0, 2.0], [1.0, 1.0])
    assert no_spread == {"n": 2, "of": 2, "mean": 1.0, "low": 1.0, "high": 1.0}


def test_a_difference_over_strata_weighs_each_stratum_alike_whatever_its_seeds():
    """Each arm finishes everything in one stratum and nothing in the other, but holds
    most of its seeds where it finishes: pooled seed by seed it would look 0.6 ahead."""
    from scipy.stats import t as student
    from scipy.stats import ttest_ind

    from mdac.analysis.statistics import stratified_difference, welch_p

    a, b = [[1.0] * 8, [0.0, 0.0]], [[1.0, 1.0], [0.0] * 8]
    assert stratified_difference(a, b) == {"n": 10, "of": 10, "mean": 0.0, "low": 0.0, "high": 0.0}
    a, b = [[0.6, 0.9, 0.7], [0.2, 0.4]], [[0.5, 0.6], [0.1, 0.3, 0.2, 0.2]]
    stat = stratified_difference(a, b)
    assert stat["mean"] == pytest.approx(((0.6 + 0.9 + 0.7) / 3 - 0.55 + 0.3 - 0.2) / 2)
    assert stat["low"] < stat["mean"] < stat["high"]
    assert stratified_difference(a[:1], b[:1]) == mean_difference(a[0], b[0])
    # Welch's test: one stratum is scipy's; two strata use the variance of their mean.
    assert welch_p(a[:1], b[:1]) == pytest.approx(ttest_ind(a[0], b[0], equal_var=False).pvalue)
    parts = [np.var(x, ddof=1) / len(x) / 4 for x in (*a, *b)]
    t = stat["mean"] / np.sqrt(sum(parts))
    dof = sum(parts) ** 2 / sum(v**2 / (len(x) - 1) for v, x in zip(parts, (*a, *b), strict=True))
    assert welch_p(a, b) == pytest.approx(2 * student.sf(t, dof))
    assert math.isnan(welch_p([[1.0]], [[0.0, 1.0]]))  # one seed: no test


def test_holm_adjusts_every_finite_p_step_down_and_never_below_a_smaller_ones():
    from mdac.analysis.statistics import holm

    adjusted = holm([0.01, 0.04, 0.03, math.nan, 0.005])  # m = 4: x4, x3, x2, x1
    assert adjusted[:3] + adjusted[4:] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert math.isnan(adjusted[3])
    assert holm([0.5, 0.9]) == [1.0, 1.0] and holm([]) == []


def test_a_report_of_several_mazes_and_variants_has_a_panel_per_maze_and_method():
    """Each panel one method on one maze, its variants in colours that mean the same
    variant in every panel; labels name the maze once a report spans several."""
    from mdac.analysis.plots import _facets, condition_names

    groups = {
        (maze, method, v0, f"worker={worker}"): []
        for maze, v0 in (("maze2", 50.0), ("maze3", 40.0))
        for method in ("double_ddpg", "mdac")
        for worker in ("ddpg", "td3")
    }
    panels, colors, series, columns = _facets(groups)
    assert list(panels) == [
        "maze2, double_ddpg",
        "maze2, mdac",
        "maze3, double_ddpg",
        "maze3, mdac",
    ]
    assert columns == 2
    assert {series[c] for c in groups} == {"worker=ddpg", "worker=td3"}
    for condition in groups:
        assert colors[condition] == colors[("maze2", "mdac", 50.0, condition[3])]
    assert (
        colors[("maze2", "mdac", 50.0, "worker=ddpg")]
        != colors[("maze2", "mdac", 50.0, "worker=td3")]
    )
    assert (
        condition_names(groups)[("maze3", "mdac", 40.0, "worker=td3")]
        == "maze3, mdac, v0 = 40 (worker=td3)"
    )
    one_maze = {("maze1", m, v0, ""): [] for m in ("ddpg", "mdac") for v0 in (40.0, 60.0)}
    panels, colors, series, columns = _facets(one_maze)
    assert list(panels) == [""] and len(set(colors.values())) == 4  # one panel, as before
    assert condition_names(one_maze)[("maze1", "mdac", 60.0, "")] == "mdac, v0 = 60"


def test_the_report_rebuilds_from_the_kept_runs_alone(kept_report, tmp_path):
    first, _ = kept_report
    assert not list((first / "runs").rglob("checkpoint.pt"))  # only the small files
    again = tmp_path / "again"
    run_report(first / "runs", "--out", again)
    assert (again / "results.md").read_text() == (first / "results.md").read_text()


def test_stable_success_is_the_first_episode_of_a_good_window():
    episodes = np.arange(10, 210, 10, dtype=float)  # evaluations every 10 episodes
    success = np.zeros_like(episodes)
    success[episodes >= 80] = 1.0
    success[episodes == 120] = 0.0  # one failure: windows holding it are 4/5 = 0.8 < 0.9
    evals = {"episode": episodes, "success_rate": success}
    assert stable_episode(evals) == 130.0
    success[episodes >= 170] = 0.0  # no complete good window any more
    assert np.isnan(stable_episode(evals))


def test_mean_ci_counts_the_seeds_without_a_value():
    stat = mean_ci([100.0, 200.0, np.nan, 300.0])
    assert stat["n"] == 3 and stat["of"] == 4 and stat["mean"] == 200.0
    assert 100.0 <= stat["low"] < 200.0 < stat["high"] <= 300.0
    assert mean_ci([np.nan, np.nan])["n"] == 0


def test_runs_that_differ_in_a_setting_are_separate_conditions_never_pooled():
    from mdac.analysis.runs import _variants

    def config(seed, gamma, method, commit):
        history = [{"commit": commit, "started": {"episodes": [0]}, "ended": {"episodes": [9]}}]
        return {
            "seed": seed,
            "speed": 40,
            "learner": {"gamma": gamma, "tau": 0.1},
            "method": {"name": method, "modules": [method]},
            "code": {"commit": commit},
            "history": history,
            "maze": {"name": "maze1", "settings": {"step_reward": None}},
        }

    same = _variants({"a": config(0, 0.9, "mdac", "x"), "b": config(1, 0.9, "ddpg", "y")})
    assert same == {"a": "", "b": ""}  # seed, method, code version and history: no condition
    apart = _variants({"a": config(0, 0.9, "mdac", "x"), "b": config(0, 0.99, "mdac", "x")})
    assert apart == {"a": "learner.gamma=0.9", "b": "learner.gamma=0.99"}
    both = {"a": config(0, 0.9, "mdac", "x"), "b": config(0, 0.9, "mdac", "x")}
    both["b"]["maze"]["settings"]["step_reward"] = 0.0
    assert _variants(both)["b"] == "maze.settings.step_reward=0.0"
    assert _variants(both)["a"] == "maze.settings.step_reward=None"
    today = {"a": config(0, 0.9, "mdac", "x"), "b": config(0, 0.9, "mdac", "x")}
    today["a"]["maze"]["settings"] = {}  # today's record of a mapping none of whose keys is set
    today["b"]["maze"]["settings"] = {"step_reward": 0.0}
    assert _variants(today) == _variants(both)
    older = {"a": config(0, 0.9, "mdac", "x"), "b": config(0, 0.9, "mdac", "y")}
    older["b"]["network"] = {"activation": "relu"}  # a key the older job did not have yet
    assert _variants(older) == {"a": "", "b": ""}


def test_a_setting_is_named_wherever_it_was_varied_and_the_default_speed_is_the_typed_one():
    """A job at the maze's default speed (speed: null, v0 40 in its world) and one at
    speed=40 are the same speed: a worker that differs between them is a condition; and a
    key varied in one maze's jobs labels the jobs of the other maze too."""
    from mdac.analysis.runs import _variants

    def config(maze, speed, worker, v0=40.0):
        return {
            "speed": speed,
            "world": {"settings": {"v0": v0}},
            "method": {"name": "mdac"},
            "maze": {"name": maze},
            "worker": {"name": worker, "twin_critics": worker == "td3"},
        }

    labels = _variants({"a": config("maze1", None, "ddpg"), "b": config("maze1", 40.0, "td3")})
    assert labels == {"a": "worker=ddpg", "b": "worker=td3"}
    partial = _variants(
        {
            "a": config("maze1", None, "ddpg"),
            "b": config("maze1", None, "td3"),
            "c": config("maze3", None, "td3"),
        }
    )
    assert partial["c"] == "worker=td3"


# The inner corners the report measured corner and straight speeds at while it typed them
# itself (TURN_CORNERS: "all" and "tightest"), and the digests of the shipped worlds before
# the layouts carried their turns: moving the turns into the layouts changed neither.
REPORT_TURNS = {
    "maze1": {"corners": [(60, 160)], "tightest": [(60, 160)]},
    "maze2": {"corners": [(250, 80), (260, 255), (250, 285), (55, 285)], "tightest": [(55, 285)]},
    "maze3": {
        "corners": [(420, 60), (420, 140), (60, 180), (60, 260)],
        "tightest": [(420, 60), (420, 140), (60, 180), (60, 260)],
    },
}
SHIPPED_DIGESTS = {
    "maze1": "7098c1a4ff431ae2",
    "maze2": "5cd269ec5ea7eda1",
    "maze3": "dd7a17968caf240f",
}
COMMITTED = ROOT / "docs" / "results" / "maze2_methods" / "runs"  # two methods, 10 seeds each


@pytest.mark.parametrize("maze", sorted(REPORT_TURNS))
def test_the_shipped_layouts_hold_the_reports_turns_and_keep_their_digests(maze):
    layout = load_layout(maze)
    expected = {k: tuple(tuple(map(float, p)) for p in v) for k, v in REPORT_TURNS[maze].items()}
    assert layout.turns == expected
    assert layout_digest(layout) == SHIPPED_DIGESTS[maze]
    record = layout_to_dict(layout)  # what a new run records: with the turns, read back
    assert parse_layout(record).turns == expected
    older = {k: v for k, v in record.items() if k != "turns"}  # what runs recorded before
    assert layout_digest(older) == layout_digest(record) == SHIPPED_DIGESTS[maze]
    # A world recorded without turns takes the shipped layout's, if its walls are the same.
    assert shipped_turns(parse_layout(older)) == expected
    moved = dataclasses.replace(layout, turns=None, walls=(layout.walls[0] + 1.0,))
    assert shipped_turns(moved) is None
    assert shipped_turns(dataclasses.replace(layout, name="mine", turns=None)) is None


def test_committed_runs_recorded_without_turns_are_measured_at_the_shipped_turns():
    from omegaconf import OmegaConf

    from mdac.analysis.runs import find_runs

    runs = find_runs(COMMITTED)
    for run in runs:
        assert "turns" not in OmegaConf.load(run.job / "config.yaml").world  # recorded before
        assert run.layout.turns == load_layout(run.maze).turns
        assert layout_digest(run.layout) == SHIPPED_DIGESTS[run.maze]


@pytest.mark.parametrize(
    "turns, message",
    [
        ("[[60, 160]]", r"'turns' must be a mapping"),
        ("{corners: [[60, 160]]}", r"turns must have exactly .*missing \['tightest'\]"),
        ("{corners: [[60]], tightest: [[60, 160]]}", r"turns.corners\[0\] must be a list of 2"),
        ("{corners: [], tightest: [[60, 160]]}", r"turns.corners must be a non-empty list"),
        (
            "{corners: [[60, 160], [600, 160]], tightest: [[60, 160]]}",
            r"turns.corners\[1\] \[600.0, 160.0\] lies outside the world",
        ),
        (
            "{corners: [[60, 160]], tightest: [[60, 200]]}",
            r"turns.tightest\[0\] \[60.0, 200.0\] is not one of turns.corners",
        ),
    ],
)
def test_bad_turns_are_refused_naming_the_key(write_layout, turns, message):
    path = write_layout(turns=turns)
    with pytest.raises(LayoutError, match=message) as err:
        load_layout(path)
    assert path in str(err.value)


def test_turns_annotate_a_layout_without_changing_its_world(write_layout):
    plain = load_layout(write_layout("plain"))
    turned = load_layout(
        write_layout("turned", turns="{corners: [[60, 160]], tightest: [[60, 160]]}")
    )
    assert plain.turns is None and turned.turns == {
        "corners": ((60.0, 160.0),),
        "tightest": ((60.0, 160.0),),
    }
    assert layout_digest(plain) == layout_digest(turned) == SHIPPED_DIGESTS["maze1"]
    assert "turns" not in layout_to_dict(plain)


def test_a_metric_is_declared_once_and_every_table_reads_it(tmp_path, monkeypatch):
    """Rename and redefine a metric in the registry alone: the results table's column, its
    definition under the table, the differences table and results.json all follow."""
    from mdac.analysis import results

    for figure in (
        "plot_curves",
        "plot_success",
        "plot_routes",
        "plot_speeds",
        "plot_speed_routes",
    ):
        monkeypatch.setattr(results, figure, lambda *args, **kwargs: None)
    renamed = tuple(
        dataclasses.replace(m, header="SPEED (renamed)", definition="a new text")
        if m.name == "mean_speed"
        else m
        for m in METRICS
    )
    monkeypatch.setattr(metrics, "METRICS", renamed)
    results.report(COMMITTED, tmp_path)
    table = (tmp_path / "results.md").read_text()
    header, differences = (line for line in table.splitlines() if line.startswith("| condition"))
    assert header == "| condition | seeds | " + " | ".join(m.header for m in renamed) + " |"
    assert (
        differences
        == "| condition | difference | "
        + " | ".join(m.header for m in renamed if m.differences)
        + " |"
    )
    assert "SPEED (renamed)" in differences and "| mean speed |" not in table
    assert "- *SPEED (renamed)*: a new text" in table
    for m in renamed:
        assert f"- *{m.header}*: {m.definition}" in table
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["metrics"] == {m.name: m.definition for m in renamed}
    assert list(results["conditions"][0]["per_seed"][0]) == [m.name for m in renamed]
    assert list(results["differences"][0]["stats"]) == [m.name for m in renamed if m.differences]


def test_a_curve_figure_says_what_its_band_is_and_no_window_longer_than_its_runs(tmp_path):
    from mdac.analysis.plots import plot_curves, plot_success
    from mdac.analysis.runs import find_runs

    runs = sorted(find_runs(COMMITTED), key=lambda r: r.seed)
    condition = runs[0].condition
    short = [  # a 15-episode run of the same seeds
        dataclasses.replace(r, episodes={k: v[:15] for k, v in r.episodes.items()})
        for r in runs
        if r.condition == condition
    ]
    title = plot_curves({condition: short}, "return", "reward", tmp_path / "r.png", 20, "t")
    assert "15-episode trailing mean" in title and "20" not in title
    assert "95% bootstrap CI of that mean over seeds" in title.replace("\n", " ")
    title = plot_success({condition: short}, tmp_path / "s.png", "t")
    assert "last 5 evaluations" in title and "95% bootstrap" in title.replace("\n", " ")
    assert (tmp_path / "r.png").exists() and (tmp_path / "s.png").exists()
