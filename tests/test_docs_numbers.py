"""The docs say what their data show: the sustained-success metric on hand-made runs, and
scripts/render_docs.py, which renders every doc that quotes results from its template
(docs/templates/) and the committed results, and fails, naming the doc, its line and the
figure, where a doc and its rendering differ: a figure edited by hand in a doc, or a figure
changed in the results. Reads JSON and CSV only: no training."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from mdac.analysis import metrics
from mdac.analysis.metrics import METRICS, sustained_episode

ROOT = Path(__file__).resolve().parents[1]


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
    # the paper's, the 6deg world's, extensions, reward_check, levels, the recipes' runs
    assert len(reports) == 30
    definition = metrics.definitions()["sustained_episode"]
    for folder in reports:
        text = (folder / "results.md").read_text()
        assert "| sustained success from episode |" in text, folder
        assert f"- *sustained success from episode*: {definition}" in text, folder


# -- the docs' figures


@pytest.fixture(scope="module")
def render_docs():
    """scripts/render_docs.py as a module (it imports its sibling docs_figures.py)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import render_docs

    return render_docs


@pytest.fixture(scope="module")
def rendered(render_docs) -> dict[str, list]:
    """Every template rendered from the committed results, by doc name."""
    names = render_docs.docs_figures.context(ROOT / "docs")
    return {t.name: render_docs.render(t, names) for t in render_docs.templates()}


def test_every_doc_that_quotes_results_has_a_template(render_docs):
    names = {t.name for t in render_docs.templates()}
    assert {"reproduction.md", "extensions.md", "generalization.md", "world-notes.md"} <= names
    for name in names:
        assert (ROOT / "docs" / name).read_text().startswith("<!-- Generated from docs/templates/")


def test_the_committed_docs_are_their_templates_rendered_from_the_committed_results(
    render_docs, capsys
):
    assert render_docs.main(["--check"]) == 0
    assert "0 problems" in capsys.readouterr().out


def _results_copy(tmp_path: Path, changed: str) -> Path:
    """A folder like docs/ for ``--results``: results/ and results-turn6deg/ linked entry by
    entry to the committed ones, except ``changed`` (a file under docs/): a copy to edit."""
    docs, out = ROOT / "docs", tmp_path / "docs"
    out.mkdir()
    for name in ("results", "results-turn6deg"):
        (out / name).symlink_to(docs / name)
    for folder in [*reversed(Path(changed).parents[:-1]), Path(changed)]:  # top down
        (out / folder).unlink()
        if folder == Path(changed):
            shutil.copy(docs / folder, out / folder)
            continue
        (out / folder).mkdir()
        for entry in (docs / folder).iterdir():
            (out / folder / entry.name).symlink_to(entry)
    return out


def _condition(results: dict, method: str, v0: float) -> dict:
    (found,) = [c for c in results["conditions"] if (c["method"], c["v0"]) == (method, v0)]
    return found


def _levels_row(levels: dict, arm: str, n) -> dict:
    (found,) = [r for r in levels["table"] if (r["arm"], r["levels"]) == (arm, n)]
    return found


CHANGES = {  # a committed results file, one figure changed, and a doc that quotes it
    "results/maze1_methods/results.json": (
        lambda d: _condition(d, "mdac", 60)["stats"]["sustained_episode"].update(mean=600.0),
        "reproduction.md",
        'maze1_methods("mdac", 60).sustained_episode.ci',
    ),
    "results/generalization/generalization.json": (
        lambda d: _levels_row(d, "mdac", 100)["test_success"].update(mean=0.5),
        "generalization.md",
        'generalization.row("mdac", 100).test_success.ci',
    ),
}


@pytest.mark.parametrize("changed", CHANGES)
def test_a_figure_changed_in_the_committed_results_fails_the_check_naming_the_doc(
    render_docs, tmp_path, capsys, changed
):
    change, doc, placeholder = CHANGES[changed]
    results = _results_copy(tmp_path, changed)
    data = json.loads((results / changed).read_text())
    change(data)
    (results / changed).write_text(json.dumps(data))
    assert render_docs.main(["--check", "--results", str(results)]) == 1
    out = capsys.readouterr().out
    assert f"docs/{doc}:" in out and f"{{{{ {placeholder} }}}}" in out


EDITS = [  # (doc, a figure as the doc gives it, the same figure changed)
    (
        "reproduction.md",
        "| 10 | 94 [54, 145] | 717 [262, 949] (3/10) |",
        "| 10 | 94 [54, 145] | 635 [262, 949] (6/10) |",
    ),
    ("reproduction.md", "mdac seed 4 167 times", "mdac seed 4 166 times"),
    ("reproduction.md", "1100 of 1511", "1100 of 1512"),
    ("reproduction.md", "crawl at 16.0-18.9 on average", "crawl at 16.0-19.9 on average"),
    (
        "reproduction.md",
        "which never reaches the target: 4/5 there",
        "which never reaches the target: 5/5 there",
    ),
    ("reproduction.md", "At 37, 9 of 10 seeds", "At 37, 8 of 10 seeds"),
    ("reproduction.md", "seed 3, is a dead run", "seed 2, is a dead run"),
    ("reproduction.md", "time 1102 s (gamma 0.99)", "time 1500 s (gamma 0.99)"),
    ("reproduction.md", "double_ddpg seed 2: 31.0", "double_ddpg seed 2: 19.0"),
    ("reproduction.md", "at v0 60 9 of 10 seeds", "at v0 60 8 of 10 seeds"),
    ("extensions.md", "every one of the 6 maze x variant", "every one of the 8 maze x variant"),
    ("extensions.md", "| -0.29 [-0.54, -0.01] (not robust) |", "| **-0.29 [-0.54, -0.01]** |"),
    ("extensions.md", "| **+17.9 [7.2, 29.2]** |", "| +17.9 [7.2, 29.2] |"),
    ("generalization.md", "**160 of the 200 have a turn", "**170 of the 200 have a turn"),
    ("generalization.md", "+0.28 [0.20, 0.36]", "+0.38 [0.20, 0.36]"),
    ("world-notes.md", "0.93 / 0.87 / 0.83", "0.93 / 0.88 / 0.83"),
]


@pytest.mark.parametrize(("doc", "before", "after"), EDITS)
def test_a_figure_edited_by_hand_fails_the_check_naming_the_doc_line_and_figure(
    render_docs, rendered, doc, before, after
):
    text = (ROOT / "docs" / doc).read_text()
    assert text.count(before) == 1
    lines = text.replace(before, after).splitlines()
    (problem,) = render_docs.compare(f"docs/{doc}", rendered[doc], lines)
    line = next(k for k, x in enumerate(lines, 1) if after in x)
    assert problem.startswith(f"docs/{doc}:{line}: {{{{ ") and f"docs/templates/{doc}:" in problem


def test_a_line_added_or_taken_out_by_hand_fails_the_check(render_docs, rendered):
    lines = (ROOT / "docs" / "extensions.md").read_text().splitlines()
    added = lines[:10] + ["a line of my own"] + lines[10:]
    assert render_docs.compare("docs/extensions.md", rendered["extensions.md"], added) == [
        "docs/extensions.md:11: not in its template: a line of my own"
    ]
    (problem,) = render_docs.compare("docs/extensions.md", rendered["extensions.md"], lines[1:])
    assert problem.startswith("docs/extensions.md:1: lacks header")


@pytest.mark.parametrize(
    ("placeholder", "message"),
    [
        ('maze1_methods("mdac", 40).sustained_epsiode.n', "has no attribute 'sustained_epsiode'"),
        ('maze1_methods("mdac", 45).sustained_episode.n', "0 conditions mdac, v0 45"),
        ("no_such_report.x", "'no_such_report' is undefined"),
        ('corridor_family["no_such_key"]', "no_such_key"),
        ("corridor_family.lowest_bound", "not text: format it"),
    ],
)
def test_a_template_asking_for_a_figure_the_results_lack_fails_naming_template_and_key(
    render_docs, tmp_path, placeholder, message
):
    template = tmp_path / "broken.md"
    template.write_text(f"# A doc\n\nThe figure: {{{{ {placeholder} }}}}.\n")
    names = render_docs.docs_figures.context(ROOT / "docs")
    with pytest.raises(render_docs.TemplateError) as err:
        render_docs.render(template, names)
    (problem,) = err.value.messages
    assert problem.startswith(f"{template}:3: {{{{ {placeholder} }}}}") and message in problem


def test_a_bold_difference_is_robust_to_the_resampling_seed_and_one_that_is_not_says_so(
    render_docs,
):
    extensions = render_docs.docs_figures.context(ROOT / "docs")["extensions"]
    paper = extensions.difference("maze2", "paper")
    assert paper.mean_speed.robustly == "**+17.9 [7.2, 29.2]**"
    assert paper.final_success.robustly == "-0.29 [-0.54, -0.01] (not robust)"
    assert paper.successes.robustly == "-57 [-224, 119]"  # its interval holds 0: plain


def test_two_arms_of_a_levels_report_compare_as_the_report_contrasts_them(render_docs):
    """compare() over two arms' rows (their seeds' figures) gives the interval and Welch p
    the report's own contrast of them holds: one statistic, whichever report it spans."""
    corridor = render_docs.docs_figures.context(ROOT / "docs")["recipe_corridor"]
    mdac, double = "mdac + per_module reward", "double_ddpg + per_module reward"
    compared = render_docs.docs_figures.compare(
        corridor.row(mdac, "infinite"), corridor.row(double, "infinite"), "test_success"
    )
    contrast = corridor.contrast(mdac, double, "infinite")
    assert compared.signed == contrast.test_success.signed
    assert compared.welch_p == pytest.approx(contrast.welch_p)
    assert len(corridor.row(mdac, "infinite").test_success.values) == 10


def test_an_unfinished_test_level_is_a_time_out_only_at_the_world_s_step_limit(
    render_docs, tmp_path
):
    """A levels report's kept seed: a level it left unfinished at max_steps ran out of time,
    one it left earlier ended at a wall; the speeds are those of the failed and the finished."""
    docs_runs = sys.modules["docs_runs"]
    folder = tmp_path / "seed3"
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps({"world": {"settings": {"max_steps": 50}}}))
    levels = [
        {"level": 1, "success": True, "steps": 20, "mean_speed": 40.0},
        {"level": 2, "success": False, "steps": 50, "mean_speed": 16.0},  # the limit
        {"level": 3, "success": False, "steps": 49, "mean_speed": 30.0},  # a wall, one before
    ]
    (folder / "levels_eval.json").write_text(json.dumps({"test": {"per_level": levels}}))
    failed = docs_runs.Runs([docs_runs.Run(folder)]).test_failures()
    assert (failed.count, failed.timed_out, failed.collided) == (2, 1, 1)
    assert (failed.speed, failed.finished_speed, failed.worst) == (23.0, 40.0, 1.0)
