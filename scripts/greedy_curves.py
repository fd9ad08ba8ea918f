"""Greedy success against env steps, one panel a method: where in its budget a seed's greedy
policy began to reach the target, and whether it still rose where the budget ended.

    python scripts/greedy_curves.py docs/results/recipe_maze3_long/runs --v0 40 \
        --mark 100000 --out docs/results/recipe_maze3_long/greedy_curves.png

Reads every run below the folder given (a report's kept runs or a sweep directory,
``mdac.analysis.runs.find_runs``) at ``--v0``: each seed's greedy evaluations (eval.csv), as
the share of its last ``--window`` evaluations that reached the target (10 evaluations,
every 10 episodes: the report's "greedy success, last evals" taken at every evaluation
instead of only at the end), against the env steps it had trained. A thin line a seed, the
mean over seeds thick (a seed that stopped early, at its episode budget, counts with its
last value); ``--mark`` draws a vertical line at a step count (where a shorter budget
ended). Beside the PNG, a JSON of the same name holds each method's mean at every
``--every`` steps (what docs/recipe.md quotes: ``scripts/docs_figures.py``,
``greedy_curve``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's mdac

from mdac.analysis.plots import pyplot, save_figure  # noqa: E402
from mdac.analysis.runs import find_runs  # noqa: E402
from mdac.analysis.statistics import moving_average  # noqa: E402


def on_grid(frames: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """A seed's value at each grid step: its latest evaluation's (NaN before its first; a
    seed that stopped before the grid's end keeps its last, the policy it ended with)."""
    at = np.searchsorted(frames, grid, side="right") - 1
    return np.where(at >= 0, values[np.clip(at, 0, None)], np.nan)


def mean_curve(shares: list[tuple[np.ndarray, np.ndarray]], grid: np.ndarray) -> np.ndarray:
    """The mean over seeds (``(frames, share)`` each) at each grid step, over the seeds
    evaluated by then (NaN before any was)."""
    stack = np.vstack([on_grid(frames, share, grid) for frames, share in shares])
    seen = np.isfinite(stack).any(0)
    mean = np.full(len(grid), np.nan)
    mean[seen] = np.nanmean(stack[:, seen], 0)
    return mean


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("runs", type=Path, help="a folder of runs (a report's runs/)")
    parser.add_argument("--v0", type=float, required=True, help="the runs' speed")
    parser.add_argument("--window", type=int, default=10, help="evaluations a point averages")
    parser.add_argument("--mark", type=int, action="append", default=[], help="a step count")
    parser.add_argument("--every", type=int, default=10000, help="steps between JSON points")
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    args = parser.parse_args(argv)
    if args.window < 1 or args.every < 1:
        parser.error(f"--window={args.window}, --every={args.every}: expected >= 1")

    runs = [r for r in find_runs(args.runs) if r.v0 == args.v0]
    runs = [r for r in runs if len(r.evals.get("frames", ())) > 0]
    if not runs:
        raise SystemExit(f"{args.runs}: no run at v0 {args.v0:g} with evaluations")
    methods = sorted({r.method for r in runs})
    last = max(float(r.evals["frames"][-1]) for r in runs)
    grid = np.linspace(0, last, 400)
    points = np.arange(args.every, last + 1, args.every, dtype=float)
    means = {}

    plt = pyplot()
    fig, axes = plt.subplots(
        1, len(methods), figsize=(4.2 * len(methods), 3.4), dpi=120, squeeze=False
    )
    for ax, method in zip(axes[0], methods, strict=True):
        mine = sorted((r for r in runs if r.method == method), key=lambda r: r.seed)
        shares = []
        for r in mine:
            frames = np.asarray(r.evals["frames"], dtype=float)
            share = moving_average(np.asarray(r.evals["success_rate"], float), args.window)
            shares.append((frames, share))
            ax.plot(frames, share, color="C0", alpha=0.25, linewidth=0.8)
        ax.plot(grid, mean_curve(shares, grid), color="k", linewidth=2)
        means[method] = {
            "seeds": len(mine),
            "steps": points.astype(int).tolist(),
            "mean": [round(float(v), 4) for v in mean_curve(shares, points)],
        }
        for mark in args.mark:
            ax.axvline(mark, color="C3", linestyle="--", linewidth=1)
        ax.set(
            xlabel="env steps (a seed)",
            ylabel=f"greedy success, last {args.window} evals",
            ylim=(-0.05, 1.05),
            title=f"{method}, v0 = {args.v0:g}: {len(mine)} seeds (thin), mean (thick)",
        )
        ax.title.set_fontsize(8)
    save_figure(plt, fig, args.out)
    figures = {"window": args.window, "v0": args.v0, "methods": means}
    args.out.with_suffix(".json").write_text(json.dumps(figures, indent=1) + "\n")
    print(f"wrote {args.out} and {args.out.with_suffix('.json')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
