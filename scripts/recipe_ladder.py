"""One figure of a goal across the reports that trained the same condition in different ways:
each seed's value of a metric (a dot), the mean over seeds with its 95% bootstrap CI (a bar),
and the goal (a line), one column a report, in the order given (docs/recipe.md's maze-3
ladder: each run adds one change to the one before).

    python scripts/recipe_ladder.py docs/results/recipe_maze3 docs/results/recipe_maze3_arrival \
        docs/results/recipe_maze3_anneal docs/results/recipe_maze3_clock \
        docs/results/recipe_maze3_preactivation --method mdac --v0 40 --goal 0.8 \
        --out docs/results/recipe_maze3_ladder.png

Reads each report's results.json (``mdac.report``): the condition of ``--method`` at
``--v0`` (its ``per_seed`` values); the CI is the report's own (``mdac.analysis.statistics.
mean_ci``), so the figure and the tables agree.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's mdac

from mdac.analysis.metrics import METRICS  # noqa: E402
from mdac.analysis.plots import pyplot, save_figure  # noqa: E402
from mdac.analysis.statistics import mean_ci  # noqa: E402


def condition(report: Path, method: str, v0: float) -> dict:
    """The one condition of ``method`` at ``v0`` in ``report``'s results.json."""
    path = report / "results.json"
    try:
        conditions = json.loads(path.read_text())["conditions"]
    except (OSError, ValueError, KeyError) as err:
        raise SystemExit(f"{path}: not a report's results.json ({err})") from None
    found = [c for c in conditions if c["method"] == method and c["v0"] == v0]
    if len(found) != 1:
        raise SystemExit(f"{path}: {len(found)} conditions of {method} at v0 {v0:g}, expected 1")
    return found[0]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("reports", nargs="+", type=Path, help="report folders, in order")
    parser.add_argument("--method", default="mdac", help="the condition's method")
    parser.add_argument("--v0", type=float, required=True, help="the condition's speed")
    parser.add_argument("--metric", default="final_greedy", help="a per-seed metric")
    parser.add_argument("--goal", type=float, default=None, help="a line at this value")
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    args = parser.parse_args(argv)

    columns = []
    for report in args.reports:
        c = condition(report, args.method, args.v0)
        if args.metric not in c["stats"]:
            raise SystemExit(f"{report}/results.json: no metric {args.metric!r}")
        values = [s[args.metric] for s in c["per_seed"]]
        values = np.array([np.nan if v is None else v for v in values], dtype=float)
        columns.append((report.name, values, mean_ci(values)))

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(1.6 * len(columns) + 2, 4), dpi=120)
    rng = np.random.default_rng(0)  # the dots' jitter only
    for x, (_, values, ci) in enumerate(columns):
        ok = values[np.isfinite(values)]
        ax.scatter(x + rng.uniform(-0.15, 0.15, len(ok)), ok, s=14, color="C0", alpha=0.6)
        ax.errorbar(
            x + 0.3,
            ci["mean"],
            yerr=[[ci["mean"] - ci["low"]], [ci["high"] - ci["mean"]]],
            fmt="o",
            color="k",
            capsize=4,
        )
        if args.goal is not None:
            reached = int((ok >= args.goal).sum())
            ax.annotate(f"{reached} of {len(values)}", (x, 1.02), ha="center", fontsize=8)
    if args.goal is not None:
        ax.axhline(args.goal, color="C3", linestyle="--", linewidth=1)
    ax.set_xticks(range(len(columns)), [name for name, _, _ in columns], rotation=20, ha="right")
    ax.set_ylabel({m.name: m.header for m in METRICS}.get(args.metric, args.metric))
    ax.set_ylim(-0.05, 1.1)
    goal = f"; dashed: the goal {args.goal:g}, seeds at or above it on top" if args.goal else ""
    ax.set_title(
        f"{args.method} at v0 = {args.v0:g}: each seed (dots), mean and 95% bootstrap CI"
        f" over seeds (black){goal}",
        fontsize=8,
    )
    save_figure(plt, fig, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
