"""Generalization of level-trained runs: what a policy does on levels it has never seen.

For every finished seed of every run trained on a level set (``maze=corridor``; a seed
still training has no summary.json yet and is left out, named: ``tested_runs``), its
evaluation by ``mdac.analysis.rollouts`` (greedy episodes on ``TEST_LEVELS`` held-out
levels and on as many of its training levels, the same as ``python -m mdac.evaluate RUN
--levels train test``, and zero-shot on the paper's maze1 and maze2) is what this module
reads: it runs no policy. The report (``mdac.report``, which calls ``generalization``)
writes ``generalization.csv`` (one row per seed), ``generalization.md`` (mean over seeds
with 95% bootstrap CIs per method and N) and the figures: test success against the number
of training levels (Procgen's figure), the train - test gap, corner speeds on test levels,
and routes coloured by speed on unseen levels.
"""

from __future__ import annotations

import csv
import logging
import math
from pathlib import Path

import numpy as np

from envs.levels import INFINITE, LevelSet
from mdac.analysis.formatting import contrast_cell, levels_cell, p_value, strict_json
from mdac.analysis.plots import draw_maze, pyplot
from mdac.analysis.rollouts import ROUTES_KEPT, TEST_LEVELS, ZERO_SHOT, is_level_run
from mdac.analysis.runs import RunRecord
from mdac.analysis.statistics import holm, mean_ci, stratified_difference, welch_p

log = logging.getLogger(__name__)

CORNER = ("straight_speed", "corner_speed", "after_speed", "slows_at_corner")


def is_paper_run(run: RunRecord) -> bool:
    """A run on one of the paper's mazes of this report's experiment: its policy is tested on
    the family's held-out levels too (it has no training levels)."""
    return not is_level_run(run) and run.maze in ZERO_SHOT


def arm(run: RunRecord) -> str:
    """The contender: its method, with what sets it apart (conf/arm/: a speed, a reward)."""
    cfg = run.config
    name = run.method + (f" at {run.v0:g}" if run.method == "ddpg" else "")
    reward = cfg.get("reward", {}).get("name", "shared")
    return name + ("" if reward == "shared" else f" + {reward} reward")


def n_levels(run: RunRecord) -> int | str:
    """N, the run's training levels (``infinite``), or the paper maze it trained on."""
    return run.config["world"]["levels"]["count"] if is_level_run(run) else run.maze


def tested_runs(runs: list[RunRecord]) -> list[RunRecord]:
    """The runs this report tests on held-out levels: the finished level-trained runs and
    paper-maze runs (a seed still training has no summary.json yet and is left out, named);
    none where no run trained on levels."""
    if not any(is_level_run(r) for r in runs):
        return []
    runs = [r for r in runs if is_level_run(r) or is_paper_run(r)]
    unfinished = [r for r in runs if not r.files.summary.exists()]
    for r in unfinished:  # a policy still training is no result yet
        log.warning(
            "generalization: leaving out %s (still training: %d episodes so far)",
            r.path,
            len(r.episodes.get("episode", ())),
        )
    return [r for r in runs if r not in unfinished]


def _finite_mean(items: list[dict], key: str) -> float:
    """The mean of ``key`` over ``items`` where it has a value (NaN where none has)."""
    values = [x[key] for x in items if x[key] is not None and np.isfinite(x[key])]
    return float(np.mean(values)) if values else math.nan


def _cells(rows: list[dict]) -> dict[tuple, list[dict]]:
    """The seeds' rows by (arm, N): a cell of the tables."""
    cells: dict[tuple, list[dict]] = {}
    for row in rows:
        cells.setdefault((row["arm"], row["levels"]), []).append(row)
    return cells


def seed_rows(runs: list[RunRecord], evaluations: dict[Path, dict]) -> list[dict]:
    """One row per evaluated seed (its arm, N and every figure), from its evaluation
    (``mdac.analysis.rollouts.seed_evaluations``: by the seed's path)."""
    rows = []
    for run in runs:
        if run.path not in evaluations:  # one that could not be evaluated (named there)
            continue
        e = evaluations[run.path]
        test = e["test"]["per_level"]
        nan = {"success_rate": math.nan}
        row = {
            "arm": arm(run),
            "levels": n_levels(run),
            "seed": run.seed,
            "trained_episodes": e["trained_episodes"],
            "train_success": e.get("train", nan)["success_rate"],
            "test_success": e["test"]["success_rate"],
        }
        row["gap"] = row["train_success"] - row["test_success"]
        row["test_steps"] = _finite_mean([x for x in test if x["success"]], "steps")
        row["test_speed"] = e["test"]["mean_speed"]
        for key in CORNER:
            row[f"test_{key}"] = _finite_mean(test, key)
        for maze in ZERO_SHOT:  # a paper-maze run's own maze is its training success
            row[f"{maze}_success"] = e.get(maze, nan)["success_rate"]
        row["late_change"] = late_change(run.evals)
        rows.append(row)
    return rows


COLUMNS = [  # (the row's key, the table's heading, digits)
    ("train_success", "success, training levels", 2),
    ("test_success", "success, test levels", 2),
    ("gap", "train - test", 2),
    ("test_steps", "steps to target, test", 0),
    ("test_speed", "mean speed, test", 1),
    ("test_straight_speed", "speed: straight", 1),
    ("test_corner_speed", "speed: corner", 1),
    ("test_slows_at_corner", "slows at corner", 2),
    ("maze1_success", "zero-shot maze1", 2),
    ("maze2_success", "zero-shot maze2", 2),
    ("late_change", "training: last fifth - fifth before", 2),
]


def late_change(evals: dict[str, np.ndarray]) -> float:
    """Whether training had levelled off: the greedy success of the run's own evaluations
    (eval.csv: seed s on training level s, or its paper maze) over the last fifth of its
    episodes minus over the fifth before; near 0 once learning has stopped improving, above
    0 while it still climbs. NaN with fewer than two evaluations in either fifth."""
    episode, success = evals.get("episode"), evals.get("success_rate")
    if episode is None or len(episode) == 0:
        return math.nan
    end = float(episode.max())
    last = success[episode > 0.8 * end]
    before = success[(episode > 0.6 * end) & (episode <= 0.8 * end)]
    if min(len(last), len(before)) < 2:
        return math.nan
    return float(last.mean() - before.mean())


def _order(levels) -> float:
    """N along the axis: infinite last, a paper maze before every N (its own rows)."""
    if levels == INFINITE:
        return math.inf
    return float(levels) if isinstance(levels, (int, float)) else -1.0


def _row_order(levels) -> tuple[float, str]:
    """The tables' order of N: ``_order``, the paper mazes by name (never by set order,
    which changes from process to process)."""
    return _order(levels), str(levels)


# The contrasts the benchmark asks about, each (first, second): first - second per N.
# The reward switch is a contender of its own too: against the two baselines.
CONTRASTS = (
    ("mdac", "double_ddpg"),
    ("mdac", "ddpg at 30"),
    ("mdac + per_module reward", "mdac"),
    ("mdac + per_module reward", "double_ddpg"),
    ("mdac + per_module reward", "ddpg at 30"),
)
BASELINES = ("double_ddpg", "ddpg at 30")  # mdac's, under any reward the arms share


def contrasts(arms: set[str]) -> list[tuple[str, str]]:
    """CONTRASTS, and mdac against each baseline under every other reward that all three
    train with (a recipe's arms, each ``+ per_module reward``): first - second pairs."""
    out = list(CONTRASTS)
    for reward in sorted({a.partition(" + ")[2] for a in arms} - {""}):
        for base in BASELINES:
            pair = (f"mdac + {reward}", f"{base} + {reward}")
            if pair not in out:
                out.append(pair)
    return out


CONTRASTED = (
    ("test_success", "success, test levels", 2),
    ("gap", "train - test", 2),
    ("test_speed", "mean speed, test", 1),
)


def pooled_levels(levels: list) -> str:
    """The ``levels`` of a contrast pooled over several N: ``pooled: 10, 100, ...``."""
    return "pooled: " + ", ".join(str(lv) for lv in levels)


def differences_table(rows: list[dict]) -> tuple[list[dict], str]:
    """first - second of each of ``contrasts`` at each N both ran, [95% bootstrap CI], each
    arm's seeds resampled on their own, with Welch's p; then, where both ran two or more N,
    over those N: the mean of the per-N differences (``stratified_difference``, ``welch_p``),
    each N weighed alike whatever its seeds. A per-N difference of 5 seeds against 5 is the
    noisiest figure of the report; the pooled one asks "better across the N" of the same
    runs. Each row also has Holm's adjusted p over every row of the table (``holm``): the
    table makes many comparisons, and one p below 0.05 among them is no finding."""
    cells = _cells(rows)
    out = []

    def contrast(first, second, strata, label):
        """first - second over ``strata`` (their N), one row of the table."""

        def sets(name, key):
            return [[x[key] for x in cells[name, lv]] for lv in strata]

        stats = {
            key: stratified_difference(sets(first, key), sets(second, key))
            for key, _, _ in CONTRASTED
        }
        welch = welch_p(sets(first, "test_success"), sets(second, "test_success"))
        out.append(
            {
                "first": first,
                "second": second,
                "levels": label,
                **stats,
                "welch_p_test_success": welch,
            }
        )

    levels = sorted({lv for _, lv in cells}, key=_row_order)
    for first, second in contrasts({name for name, _ in cells}):
        both = [lv for lv in levels if (first, lv) in cells and (second, lv) in cells]
        for lv in both:
            contrast(first, second, [lv], lv)
        trained = [lv for lv in both if _order(lv) > 0]  # level sets, not a paper maze
        if len(trained) > 1:
            contrast(first, second, trained, pooled_levels(trained))
    for d, adjusted in zip(out, holm([d["welch_p_test_success"] for d in out]), strict=True):
        d["holm_p_test_success"] = adjusted
    lines = [
        "| difference | training levels | "
        + " | ".join(c[1] for c in CONTRASTED)
        + " | Welch p, test success | Holm p (over the table) |",
        "|" + "---|" * (4 + len(CONTRASTED)),
    ]
    for d in out:
        figures = " | ".join(contrast_cell(d[k], digits) for k, _, digits in CONTRASTED)
        p_text = [p_value(d[k]) for k in ("welch_p_test_success", "holm_p_test_success")]
        lines.append(
            f"| {d['first']} - {d['second']} | {d['levels']} | {figures} | "
            f"{p_text[0]} | {p_text[1]} |"
        )
    return out, ("\n".join(lines) + "\n" if out else "")


def summary_table(rows: list[dict]) -> tuple[list[dict], str]:
    """Mean over seeds [95% CI] per arm and N."""
    cells = _cells(rows)
    out, lines = [], []
    header = "| method | training levels | seeds | " + " | ".join(c[1] for c in COLUMNS) + " |"
    lines += [header, "|" + "---|" * (3 + len(COLUMNS))]
    for (name, levels), seeds in sorted(
        cells.items(), key=lambda kv: (kv[0][0], *_row_order(kv[0][1]))
    ):
        stats = {key: mean_ci([s[key] for s in seeds]) for key, _, _ in COLUMNS}
        out.append({"arm": name, "levels": levels, "seeds": len(seeds), **stats})

        lines.append(
            f"| {name} | {levels} | {len(seeds)} | "
            + " | ".join(levels_cell(stats[k], d) for k, _, d in COLUMNS)
            + " |"
        )
    return out, "\n".join(lines) + "\n"


def generalization(
    runs: list[RunRecord],
    evaluations: dict[Path, dict],
    out: Path,
    title: str,
    levels: int = TEST_LEVELS,
) -> dict | None:
    """The tables and figures of the ``tested_runs`` (the level-trained runs, and the
    paper-maze runs on the test levels) from their ``evaluations`` (on ``levels`` test
    levels each), into ``out``; None where there is none."""
    rows = seed_rows(runs, evaluations)
    if not rows:
        return None
    with open(out / "generalization.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    table, markdown = summary_table(rows)
    contrasts, contrast_md = differences_table(rows)
    if contrast_md:
        markdown += (
            "\nDifferences, mean over seeds [95% bootstrap CI, each arm's seeds "
            "resampled on their own]; pooled: the mean of the per-N differences, each N's "
            "seeds resampled on their own; bold: the interval excludes 0 (a percentile "
            "bootstrap over 5 seeds is lenient: read it with Welch's p). Holm p: Welch's p "
            "adjusted for every comparison in this table.\n\n" + contrast_md
        )
    (out / "generalization.md").write_text(
        f"# {title}: generalization to held-out levels\n\nEach seed: one greedy episode on "
        f"each of {levels} test levels (seeds from 1,000,000) and on as many training "
        "levels (all of them where fewer); zero-shot: one greedy episode on the paper's maze at "
        "the run's speed; a run trained on a paper maze (training levels: its maze): one "
        "greedy episode on its maze, the test levels, and zero-shot on the other paper maze. "
        "Mean over seeds [95% bootstrap CI over seeds].\n\n" + markdown
    )
    (out / "generalization.json").write_text(
        strict_json({"rows": rows, "table": table, "differences": contrasts})
    )
    plot_levels_curve(
        [r for r in table if _order(r["levels"]) > 0],
        out / "test_success_vs_levels.png",
        title,
        levels,
    )
    evaluated = {r.path: r for r in runs if is_level_run(r) and r.path in evaluations}
    plot_test_routes(list(evaluated.values()), evaluations, out / "routes_test_levels.png", title)
    return {"rows": rows, "table": table, "differences": contrasts, "markdown": markdown}


def plot_levels_curve(table: list[dict], path: Path, title: str, levels: int) -> None:
    """Test success and the train - test gap against N (log axis; infinite at the right)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), dpi=120)
    finite = sorted({_order(r["levels"]) for r in table if r["levels"] != INFINITE})
    x_inf = (max(finite) * 10) if finite else 1.0
    for name in sorted({r["arm"] for r in table}):
        mine = sorted((r for r in table if r["arm"] == name), key=lambda r: _order(r["levels"]))
        xs = [x_inf if r["levels"] == INFINITE else float(r["levels"]) for r in mine]
        for ax, key in zip(axes, ("test_success", "gap"), strict=True):
            means = [r[key]["mean"] for r in mine]
            lows = [r[key]["low"] for r in mine]
            highs = [r[key]["high"] for r in mine]
            line = ax.plot(xs, means, marker="o", label=name)[0]
            ax.fill_between(xs, lows, highs, color=line.get_color(), alpha=0.15)
    ticks = [*finite, x_inf]
    for ax, label in zip(
        axes, (f"greedy success on {levels} test levels", "train - test success"), strict=True
    ):
        ax.set_xscale("log")
        ax.set_xticks(ticks, [f"{t:g}" for t in finite] + ["infinite"])
        ax.set(xlabel="training levels N", ylabel=label)
        ax.grid(alpha=0.3)
    axes[0].set_ylim(-0.02, 1.02)
    axes[0].legend(fontsize=8)
    fig.suptitle(
        f"{title}: success on held-out levels and the train - test gap, against N "
        "(mean over seeds, 95% CI)"
    )
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_test_routes(runs: list[RunRecord], evaluations: dict, path: Path, title: str) -> None:
    """The first ROUTES_KEPT test levels, one row per arm (its largest N, its first seed),
    from their ``evaluations``: each greedy route coloured by speed, a cross where it ended
    without the target."""
    plt = pyplot()
    chosen: dict[str, RunRecord] = {}
    for run in sorted(runs, key=lambda r: (arm(r), -_order(n_levels(r)), r.seed)):
        chosen.setdefault(arm(run), run)
    if not chosen:
        return
    levels = ROUTES_KEPT
    fig, axes = plt.subplots(
        len(chosen), levels, figsize=(3 * levels, 3 * len(chosen)), dpi=110, squeeze=False
    )
    v0 = max(r.v0 for r in chosen.values())  # one colour scale for every arm
    for row, (name, run) in enumerate(chosen.items()):
        world = LevelSet.from_record(run.config["world"])  # its own family
        tests = evaluations[run.path]["test"]["per_level"][:levels]
        for col, episode in enumerate(tests):
            ax = axes[row][col]
            draw_maze(plt, ax, world.layout(episode["level"]))
            route = np.asarray(episode["route"])
            points = ax.scatter(
                route[:, 0],
                route[:, 1],
                c=route[:, 2],
                s=3,
                cmap="viridis",
                vmin=0.4 * v0,
                vmax=1.4 * v0,
            )
            if not episode["success"]:
                ax.plot(route[-1, 0], route[-1, 1], "rx", ms=8)
            ax.set_title(f"{name} (N={n_levels(run)})\nlevel {episode['level']}", fontsize=7)
            ax.set_axis_off()
    fig.colorbar(points, ax=axes, shrink=0.6, label="speed")
    fig.suptitle(f"{title}: greedy routes on unseen levels, coloured by speed")
    fig.savefig(path)
    plt.close(fig)
