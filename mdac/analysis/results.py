"""A sweep's results: its runs grouped by condition, the paper's figures, the results table
with the differences between methods (results.md, results.json), and the runs' test on
held-out levels (``mdac.analysis.generalization``); ``report`` writes them all, for the
command ``python -m mdac.report`` (its options and what it writes: ``mdac/report.py``).

This module writes the tables; the runs are read by ``mdac.analysis.runs``, measured by
``.metrics``, summarised over seeds by ``.statistics``, drawn by ``.plots``, and their
policies run (the test on held-out levels) by ``.rollouts``.
"""

from __future__ import annotations

import logging
from pathlib import Path

from mdac.analysis import metrics
from mdac.analysis.formatting import strict_json, table_cell
from mdac.analysis.generalization import generalization, tested_runs
from mdac.analysis.plots import (
    condition_label,
    condition_names,
    plot_curves,
    plot_routes,
    plot_speed_routes,
    plot_speeds,
    plot_success,
    spans_several_mazes,
)
from mdac.analysis.rollouts import TEST_LEVELS, seed_evaluations
from mdac.analysis.runs import find_runs, keep_runs
from mdac.analysis.statistics import mean_ci, mean_difference

log = logging.getLogger(__name__)


def _short(code: str) -> str:
    commit, dirty, _ = code.partition("+")
    return commit[:7] + (f"+{_}" if dirty else "")


def table(groups: dict) -> tuple[list[dict], str]:
    """One row per condition: each metric of ``metrics.METRICS`` over its seeds (mean and
    CI), with its per-seed values; and the markdown table, every metric's definition under
    it. Refuses a condition whose runs drove at different turn rates."""
    names = condition_names(groups)
    rows = []
    for condition, runs in groups.items():
        per_seed = [metrics.run_metrics(r) for r in sorted(runs, key=lambda r: r.seed)]
        stats = {m.name: mean_ci([p[m.name] for p in per_seed]) for m in metrics.METRICS}
        worlds = {r.layout.settings.max_turn_deg for r in runs}
        if len(worlds) > 1:
            raise ValueError(f"{names[condition]} mixes runs of turn rates {sorted(worlds)}")
        rows.append(
            {
                "maze": condition[0],
                "method": condition[1],
                "v0": condition[2],
                "variant": condition[3],
                "max_turn_deg": worlds.pop(),
                "seeds": sorted(r.seed for r in runs),
                "episodes": [int(r.episodes["episode"][-1]) for r in runs],
                "stats": stats,
                "per_seed": per_seed,
            }
        )
    header = "| condition | seeds | " + " | ".join(m.header for m in metrics.METRICS) + " |"
    lines = [header, "|" + "---|" * (len(metrics.METRICS) + 2)]
    for row in rows:
        cells = [table_cell(row["stats"][m.name], m.digits) for m in metrics.METRICS]
        name = names[(row["maze"], row["method"], row["v0"], row["variant"])]
        lines.append(f"| {name} | {len(row['seeds'])} | " + " | ".join(cells) + " |")
    notes = [
        "",
        "Mean over seeds [95% percentile-bootstrap CI over seeds]; (n/N): only n of the N "
        "seeds have a value (e.g. reached stable success).",
        "",
        *[f"- *{m.header}*: {m.definition}" for m in metrics.METRICS],
    ]
    return rows, "\n".join(lines + notes) + "\n"


def differences(rows: list[dict], maze: bool = False) -> tuple[list[dict], str]:
    """For every two methods run in the same condition (maze, v0, variant): the difference
    of their means, later method name minus earlier (mdac - double_ddpg), with its CI, so
    that "which method is ahead, and by more than the seeds' spread?" is read off one table
    rather than from two overlapping intervals; of the metrics declared to enter it
    (``Metric.differences``). ``maze``: name the maze in the labels."""
    compared = metrics.in_differences()
    by_condition: dict[tuple, dict[str, dict]] = {}
    for row in rows:
        key = (row["maze"], row["v0"], row["variant"])
        by_condition.setdefault(key, {})[row["method"]] = row
    out = []
    for (name, v0, variant), methods in by_condition.items():
        ordered = sorted(methods)
        for k, later in enumerate(ordered):
            for earlier in ordered[:k]:
                a, b = methods[later]["per_seed"], methods[earlier]["per_seed"]
                stats = {
                    m.name: mean_difference([p[m.name] for p in a], [p[m.name] for p in b])
                    for m in compared
                }
                label = condition_label((name, later, v0, variant), maze=maze, method=False)
                out.append(
                    {
                        "maze": name,
                        "v0": v0,
                        "variant": variant,
                        "label": label,
                        "methods": [later, earlier],
                        "stats": stats,
                    }
                )
    if not out:
        return out, ""
    lines = [
        "## Differences between methods",
        "",
        "| condition | difference | " + " | ".join(m.header for m in compared) + " |",
        "|" + "---|" * (len(compared) + 2),
    ]
    for row in out:
        cells = [table_cell(row["stats"][m.name], m.digits) for m in compared]
        pair = " - ".join(row["methods"])
        lines.append(f"| {row['label']} | {pair} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Difference of the two methods' means over seeds [95% percentile-bootstrap "
        "CI, each method's seeds resampled on their own]; an interval that excludes 0 "
        "puts one method ahead beyond the seeds' spread.",
    ]
    return out, "\n".join(lines) + "\n"


def report(
    root: str | Path,
    out: str | Path | None = None,
    smooth: int = 20,
    title: str | None = None,
    keep: bool = False,
    test_levels: int = TEST_LEVELS,
) -> dict:
    """Every figure and table of the runs under ``root`` into ``out`` (default
    ``<root>/report``); ``keep``: copy the runs' small files to ``<out>/runs``."""
    root = Path(root)
    out = Path(out) if out is not None else root / "report"
    out.mkdir(parents=True, exist_ok=True)
    runs = find_runs(root)
    groups: dict = {}
    for run in sorted(runs, key=lambda r: (r.maze, r.method, r.v0, r.variant, r.seed)):
        groups.setdefault(run.condition, []).append(run)
    experiments = {r.config.get("experiment") for r in runs}
    title = title or (
        experiments.pop() if len(experiments) == 1 and None not in experiments else root.name
    )
    plot_curves(groups, "return", "reward per episode", out / "reward.png", smooth, title)
    plot_curves(groups, "steps", "steps per episode", out / "steps.png", smooth, title)
    plot_success(groups, out / "success.png", title)
    plot_routes(groups, out / "routes.png", title)
    plot_speeds(groups, out / "speed.png", title)
    plot_speed_routes(groups, out / "routes_speed.png", title)
    rows, markdown = table(groups)
    contrasts, contrast_md = differences(rows, maze=spans_several_mazes(groups))
    if contrast_md:
        markdown += "\n" + contrast_md
    worlds = ", ".join(sorted({f"{r['max_turn_deg']:g}deg" for r in rows}))
    several = [r for r in runs if len(r.commits) > 1]  # a run's record names them all
    if several:
        markdown += "\nTrained over several commits:\n\n" + "".join(
            f"- {r.path.relative_to(root)}: {', '.join(_short(c) for c in r.commits)}\n"
            for r in several
        )
    (out / "results.md").write_text(f"# {title}\n\nWorld: turn per step {worlds}.\n\n" + markdown)
    tested = tested_runs(runs)  # level-set runs (and paper-maze runs): on held-out levels
    evaluations = seed_evaluations(tested, test_levels)  # runs their policies, or reads caches
    levels = generalization(tested, evaluations, out, title, test_levels)
    if keep:  # last: with each seed's evaluation on held-out levels
        keep_runs(runs, root, out / "runs")
    (out / "results.json").write_text(
        strict_json(
            {
                "source": str(root),
                "runs_read": sorted({str(r.job) for r in runs}),
                "commits": {str(r.path.relative_to(root)): list(r.commits) for r in runs},
                "metrics": metrics.definitions(),
                "conditions": rows,
                "differences": contrasts,
            }
        )
    )
    log.info(
        "report of %d runs in %d conditions written to %s; read the jobs %s",
        len(runs),
        len(groups),
        out,
        ", ".join(sorted({str(r.job) for r in runs})),
    )
    return {
        "out": out,
        "runs": len(runs),
        "conditions": rows,
        "markdown": markdown,
        "generalization": levels,
    }
