"""Training jobs for tests, in this process: what ``python train.py <overrides>`` runs.

``train.py`` is ``run_job(typed(cfg), run_dir, hydra_files(cfg, hydra_cfg))`` around Hydra's
``main``; ``mdac.composition.compose`` composes the same config from conf/ without a command
line, so a test calls the command's own code path without starting an interpreter.
"""

from __future__ import annotations

import csv
from pathlib import Path

from mdac.composition import compose, hydra_files, typed
from mdac.training.job import run_job

# These runs are short: a compile (~10 s) would dominate. ``train_job(..., compiled=True)``
# runs the default, compiled path.
EAGER = ("train.compile_update=false", "train.compile_physics=false", "train.progress=false")


def train_job(run_dir: str | Path, *overrides: str, compiled: bool = False) -> dict:
    """``python train.py hydra.run.dir=<run_dir> <overrides>`` (compilation and the progress
    bar off unless ``compiled``; later overrides win); returns the run's summary. A refused
    config or resume raises, as train.py would report it."""
    cfg = compose(*(("train.progress=false",) if compiled else EAGER), *overrides)
    return run_job(typed(cfg), run_dir, hydra_files(cfg, cfg.hydra))


def recorded_overrides(run_dir: str | Path, *but: str) -> list[str]:
    """The command-line overrides a run was started with (its ``.hydra/overrides.yaml``),
    without those of the keys in ``but`` (e.g. ``train.episodes``, to give a new budget)."""
    lines = (Path(run_dir) / ".hydra" / "overrides.yaml").read_text().splitlines()
    overrides = [line.removeprefix("- ") for line in lines if line.startswith("- ")]
    return [o for o in overrides if o.split("=", 1)[0] not in but]


def rows(path: str | Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
