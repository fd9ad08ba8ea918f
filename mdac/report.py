"""A sweep's output directory -> the paper's figures and a results table.

    python -m mdac.report multirun/maze1_speeds               # writes multirun/maze1_speeds/report/
    python -m mdac.report multirun/maze1_speeds --out docs/results/maze1_speeds --keep-runs

Every run under the directory (``episodes.csv`` beside or below a job's ``config.yaml``;
single-seed jobs and seed-batched ``seed<k>/`` folders alike) is grouped by condition (maze,
method, v0, and any other config value in which the jobs differ, e.g. ``learner.gamma=0.99``:
runs of different settings are never pooled). Written into ``--out``:

- ``reward.png``, ``steps.png``: per episode, every seed raw (light) and the mean over seeds
  of the ``--smooth``-episode moving average with its 95% bootstrap band;
- ``success.png``: greedy success rate at each evaluation, mean over seeds with its band;
- ``routes.png``, ``speed.png``: each seed's final greedy episode on the maze, and its speed
  per step; ``routes_speed.png``: the successful ones coloured by speed (the paper's route
  figures), with the tightest turn's corner region;
- ``results.md`` / ``results.json``: the table (its metrics, with their definitions,
  declared once in ``mdac.analysis.metrics.METRICS``), each figure the mean over seeds with
  a 95% percentile-bootstrap CI over seeds (scipy); and, where two methods ran in the same
  condition, their difference (e.g. mdac - double_ddpg) with its CI. Strict JSON: a figure
  with no value is null (``mdac.analysis.formatting.strict_json``).

A report of several mazes names the maze in every label and draws the curves one panel per
maze; where the jobs also differ in a setting (``worker=td3``, ...), one panel per maze and
method, each variant in the same colour in every panel.

``--keep-runs`` copies the runs' small files (CSVs, summaries, job config) to
``<out>/runs/``, so the report can be rebuilt from them without retraining
(``python -m mdac.report <out>/runs --out <out>``).

The report is written by ``mdac.analysis.results.report``; this module is the command.
"""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from mdac.analysis.results import report
from mdac.analysis.rollouts import TEST_LEVELS


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(
        prog="python -m mdac.report", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("sweep_dir", help="a sweep's output directory (or a kept runs/ copy)")
    parser.add_argument("--out", default=None, help="output folder (default <sweep>/report)")
    parser.add_argument("--smooth", type=int, default=20, help="moving-average window (episodes)")
    title_help = "title (default: the runs' experiment preset, else the folder name)"
    parser.add_argument("--title", default=None, help=title_help)
    keep_help = "copy the runs' CSVs to <out>/runs (rebuild without retraining)"
    parser.add_argument("--keep-runs", action="store_true", help=keep_help)
    parser.add_argument(
        "--test-levels",
        type=int,
        default=TEST_LEVELS,
        help="held-out levels each seed of a level-trained run is tested on",
    )
    args = parser.parse_args(argv)
    if args.smooth < 1:
        parser.error(f"--smooth must be >= 1, got {args.smooth}")
    if args.test_levels < 1:
        parser.error(f"--test-levels must be >= 1, got {args.test_levels}")
    if not Path(args.sweep_dir).is_dir():
        parser.error(f"{args.sweep_dir} is not a directory")
    try:
        result = report(
            args.sweep_dir, args.out, args.smooth, args.title, args.keep_runs, args.test_levels
        )
    except FileNotFoundError as err:
        parser.error(str(err))
    print(result["markdown"])
    print(f"{result['runs']} runs; figures and tables in {result['out']}")
    return result


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO)
    main()
