"""The reproduction docs say what their data show (issue 21): the sustained-success metric
on hand-made runs, and scripts/check_docs_numbers.py, which checks every figure the docs
quote against the committed results.json files and kept runs, passing on the docs and
failing on a copy with a figure changed. Reads JSON and CSV only: no training."""

from __future__ import annotations

import importlib.util
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from mdac.analysis import metrics
from mdac.analysis.metrics import METRICS, sustained_episode

ROOT = Path(__file__).resolve().parents[1]


def _script():
    spec = importlib.util.spec_from_file_location(
        "check_docs_numbers", ROOT / "scripts" / "check_docs_numbers.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


check = _script()


def run(success) -> dict[str, np.ndarray]:
    """A run's episodes.csv columns from its per-episode successes (episodes 1, 2, ...)."""
    success = np.asarray(success, dtype=float)
    return {"episode": np.arange(1, len(success) + 1, dtype=float), "success": success}


# -- the metric


def test_a_run_that_converges_is_sustained_from_the_first_window_of_40_successes():
    success = np.zeros(300)
    success[99:] = 1  # episodes 100-300 reach the target
    # The window starting at 90 holds episodes 90-139: 40 successes, exactly 0.8; every later
    # window holds more. The one starting at 89 holds 39.
    assert sustained_episode(run(success)) == 90.0


def test_a_dip_moves_the_sustained_episode_past_the_last_window_below_the_level():
    success = np.zeros(300)
    success[99:] = 1
    success[199:215] = 0  # episodes 200-215 fail: 16 failures
    # The last window with more than 10 of them starts at 205 (205-254: 11 failures).
    assert sustained_episode(run(success)) == 206.0


def test_a_run_that_converges_and_then_drops_is_never_sustained():
    success = np.zeros(300)
    success[99:250] = 1  # converged from 100 on, then fails its last 50 episodes
    assert np.isnan(sustained_episode(run(success)))
    success[250:261] = 1  # the last window 251-300 holds 11 successes: still below
    assert np.isnan(sustained_episode(run(success)))


def test_a_run_that_never_converges_or_is_shorter_than_a_window_has_no_value():
    assert np.isnan(sustained_episode(run(np.zeros(300))))
    assert np.isnan(sustained_episode(run(np.tile([1, 1, 1, 0], 75))))  # 0.75 everywhere
    assert np.isnan(sustained_episode(run(np.ones(49))))  # no window fits in the run
    assert sustained_episode(run(np.ones(50))) == 1.0  # one window, all successes
    assert np.isnan(sustained_episode({}))


def test_the_sustained_episode_counts_episodes_as_the_run_numbers_them():
    episodes = run(np.ones(120))
    episodes["episode"] = episodes["episode"] + 500  # a run whose records start at 501
    assert sustained_episode(episodes) == 501.0


def test_the_sustained_metric_is_declared_with_its_exact_definition():
    (metric,) = [m for m in METRICS if m.name == "sustained_episode"]
    assert metric.header == "sustained success from episode" and not metric.differences
    for words in (
        "50 consecutive training episodes",
        "s >= e",
        "s + 49 <= the run's last",
        ">= 0.8",
        "at least 40 of its 50",
        "the run's last 50 episodes are below",
    ):
        assert words in metric.definition
    assert (metrics.SUSTAINED_WINDOW, metrics.SUSTAINED_LEVEL) == (50, 0.8)


def test_every_committed_report_carries_the_sustained_column_and_its_definition():
    reports = [p.parent for p in ROOT.glob("docs/results*/*/results.json")]
    assert len(reports) == 11  # the paper's, the 6deg world's, extensions, reward_check, levels
    definition = metrics.definitions()["sustained_episode"]
    for folder in reports:
        text = (folder / "results.md").read_text()
        assert "| sustained success from episode |" in text, folder
        assert f"- *sustained success from episode*: {definition}" in text, folder


# -- the docs' figures


def test_every_figure_the_docs_quote_is_the_one_the_results_give(capsys):
    assert check.main([]) == 0
    out = capsys.readouterr().out
    assert "FAIL" not in out and f"{len(check.CHECKS)} of {len(check.CHECKS)} checks pass" in out


# The items of issue 21, each with the checks that hold its figures.
ITEMS = {
    "maze 3: successes after the noise has annealed": "after it {7} of the 10 seeds",
    "maze 3: the bursts": "mdac in two phases, episodes 200-1800",
    "maze 3: the crawl, per seed": "crawl at {1}-{2} on average",
    "6deg: 4 of 5 seeds stable at v0 25": "at 25, which never reaches the target",
    "extensions: the not robust interval": "(not robust)",
    "extensions: the bold intervals are robust": "| **{0}** |",
    "extensions: 6 conditions with a switch on": "maze x variant conditions",
    "maze1_speeds: what happens at 37": "At 37, {0} of 10 seeds",
    "reward check: the dead run": "is a dead run",
    "reward check: the training times": "training time {0} s",
    "sustained: mdac's convergence in maze 1": "at v0 60 {0} of 10 seeds",
    "sustained: the table columns": "| {0} | {1} | {2} | {3} |",
}


@pytest.mark.parametrize("item", ITEMS)
def test_each_item_of_the_issue_is_checked(item):
    checks = [c for c in check.CHECKS if ITEMS[item] in c.text]
    assert checks, item
    assert check.run_checks(ROOT / "docs", checks) == []


MUTATIONS = [  # (doc, a figure as the doc gives it, the same figure changed)
    (
        "reproduction.md",
        "| 10 | 94 [54, 145] | 717 [262, 949] (3/10) |",
        "| 10 | 94 [54, 145] | 635 [262, 949] (6/10) |",
    ),
    ("reproduction.md", "mdac seed 4 167 times", "mdac seed 4 166 times"),
    ("reproduction.md", "training time 1102 s", "training time 1500 s"),
    ("reproduction.md", "double_ddpg seed 2: 31.0", "double_ddpg seed 2: 19.0"),
    ("extensions.md", "every one of the 6 maze x variant", "every one of the 8 maze x variant"),
    ("extensions.md", "| -0.29 [-0.54, -0.01] (not robust) |", "| **-0.29 [-0.54, -0.01]** |"),
    ("generalization.md", "**160 of the 200 have a turn", "**170 of the 200 have a turn"),
    ("generalization.md", "+0.28 [0.20, 0.36]", "+0.38 [0.20, 0.36]"),
]


@pytest.mark.parametrize(("doc", "before", "after"), MUTATIONS)
def test_a_doc_with_a_figure_changed_fails_the_check(tmp_path, capsys, doc, before, after):
    for name in ("reproduction.md", "extensions.md", "generalization.md"):
        shutil.copy(ROOT / "docs" / name, tmp_path / name)
    text = (tmp_path / doc).read_text()
    assert text.count(before) == 1
    (tmp_path / doc).write_text(text.replace(before, after))
    assert check.main(["--docs", str(tmp_path)]) == 1
    assert "FAIL" in capsys.readouterr().out


def test_a_bold_interval_that_is_not_robust_is_flagged():
    source = check.difference("extensions", "maze2", check.PAPER, "final_success", robust=True)
    assert "NOT ROBUST" in source.get()
    assert (
        "NOT ROBUST"
        not in check.difference("extensions", "maze2", check.PAPER, "mean_speed", robust=True).get()
    )
